#include "monitor.hpp"

#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

#include "bigha/client/client.hpp"
#include "bigha/wire/endpoints.hpp"
#include "bigha/wire/topics.hpp"
#include "soak_options.hpp"
#include "../../client/src/wire_messages.hpp"

namespace bigha::soak {

namespace dds = eprosima::fastdds::dds;
using Info = dds::SampleInfo;

Monitor::Monitor(int domain, Tracker& tracker, PathChecker& checker) : tracker_(tracker), checker_(checker) {
  status_listener_ = std::make_unique<wire::TakeListener<wire::PlanStatus>>(
      [this](wire::PlanStatus&& s, const Info&) { tracker_.on_status(s, Clock::now()); }, nullptr);
  solution_listener_ = std::make_unique<wire::TakeListener<wire::PlanSolution>>(
      [this](wire::PlanSolution&& s, const Info&) {
        tracker_.on_solution(s, Clock::now());
        if (auto problem = tracker_.problem_of(s.request_id().to_string())) {
          checker_.submit(s.map_version(), as_plan_event(client_detail::from_wire(s)), std::move(*problem),
                          s.request_id().to_string());
        }
      },
      nullptr);
  daemon_listener_ = std::make_unique<wire::TakeListener<wire::DaemonStatus>>(
      [this](wire::DaemonStatus&& s, const Info&) {
        std::lock_guard lock(daemon_mutex_);
        // expansions_per_s covers the last status period: the sum over periods is the daemon's total.
        if (counting_) expansions_ += s.expansions_per_s() * s.status_period_s();
      },
      nullptr);
  wire::ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = "bigha-soak/monitor";
  pc.lease_s = kSoakLeaseS;
  participant_ = wire::create_participant(pc);
  const wire::WireTopics topics = wire::make_wire_topics(participant_.get(), std::make_shared<wire::RefusalLog>());
  dds::Subscriber* subscriber =
      participant_->create_subscriber(wire::with_partition(dds::SUBSCRIBER_QOS_DEFAULT, wire::pool_partition(wire::kDefaultPool)));
  if (subscriber == nullptr) throw std::runtime_error("cannot create a DDS subscriber");
  daemon_reader_ =
      wire::create_reader({}, subscriber, topics.daemon_status, wire::TopicKind::kDaemonStatus, daemon_listener_.get());
  status_reader_ = wire::create_reader({}, subscriber, topics.status, wire::TopicKind::kPlanStatus, status_listener_.get());
  solution_reader_ =
      wire::create_reader({}, subscriber, topics.solution, wire::TopicKind::kPlanSolution, solution_listener_.get());
}

void Monitor::stop() {
  if (!participant_) return;
  status_reader_->set_listener(nullptr);
  solution_reader_->set_listener(nullptr);
  daemon_reader_->set_listener(nullptr);
  participant_.reset();
}

void Monitor::start_counting() {
  std::lock_guard lock(daemon_mutex_);
  counting_ = true;
  expansions_ = 0;
}

double Monitor::stop_counting() {
  std::lock_guard lock(daemon_mutex_);
  counting_ = false;
  return expansions_;
}

bool Monitor::wait_matched(double timeout_s) const {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (Clock::now() < until) {
    dds::SubscriptionMatchedStatus a, b;
    status_reader_->get_subscription_matched_status(a);
    solution_reader_->get_subscription_matched_status(b);
    if (a.current_count > 0 && b.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace bigha::soak
