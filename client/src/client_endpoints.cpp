#include <unistd.h>

#include <atomic>
#include <cmath>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "bigha/wire/client_filter.hpp"
#include "bigha/wire/endpoints.hpp"
#include "bigha/wire/identity.hpp"
#include "client_impl.hpp"

// The client's endpoints: its participant, publisher and subscribers, the readers and writers of
// planning and of maps (secure mode: made on first use), and the Impl's life cycle.
namespace bigha {

namespace dds = eprosima::fastdds::dds;
using namespace client_detail;

namespace {

std::string make_client_id() {
  static std::atomic<int> counter{0};
  char host[64] = {};
  gethostname(host, sizeof(host) - 1);
  return std::string(host) + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

dds::DataReader* Client::Impl::create_reader(dds::Subscriber* sub, dds::TopicDescription* topic, wire::TopicKind kind,
                                           dds::DataReaderListener* listener) {
  try {
    return wire::create_reader({security_subject, {}}, sub, topic, kind, listener);
  } catch (const wire::EndpointRefused& e) {
    throw ClientError(e.what());
  }
}

// `topic` restricted to the answers addressed to this participant (a DDS content filter).
dds::ContentFilteredTopic* Client::Impl::own_samples_of(dds::Topic* topic) {
  dds::ContentFilteredTopic* filtered = participant->create_contentfilteredtopic(
      topic->get_name() + "/mine", topic, wire::kClientFilterExpression, {requester}, wire::kClientFilterClass);
  if (filtered == nullptr) throw ClientError("cannot create a content filter on " + topic->get_name());
  return filtered;
}

dds::DataWriter* Client::Impl::make_writer(dds::Topic* topic, wire::TopicKind kind, dds::DataWriterListener* listener,
                                           std::string_view user_data) {
  try {
    return wire::create_writer({security_subject, {}}, publisher, topic, kind, listener, false, user_data);
  } catch (const wire::EndpointRefused& e) {
    throw ClientError(e.what());
  }
}

// The request and cancel writers and the solution and status readers (secure mode: on the first
// plan() or cancel()). Throws ClientError when they cannot be made, and on every later call.
void Client::Impl::ensure_planning_endpoints() {
  std::lock_guard lock(endpoints_mutex);
  if (request_writer.load() != nullptr) return;
  if (!planning_refused.empty()) throw ClientError(planning_refused);
  dds::DataWriter* requests_w = nullptr;
  try {
    // The request writer first: when the permissions do not let this participant plan, its
    // refusal is the one to report.
    // plan() sends only to a usable daemon: one whose answer writers this client's readers matched.
    requests_w = make_writer(topics.request, wire::TopicKind::kPlanRequest, &request_listener, wire::kReadersFirstUserData);
    cancel_writer = make_writer(topics.cancel, wire::TopicKind::kPlanCancel);
    solution_listener = make_reader<wire::PlanSolution>(
        subscriber, own_samples_of(topics.solution), wire::TopicKind::kPlanSolution,
        [this](wire::PlanSolution&& s, const Info& i) { on_solution(s, i); }, &solution_reader);
    status_listener = make_reader<wire::PlanStatus>(
        subscriber, own_samples_of(topics.status), wire::TopicKind::kPlanStatus,
        [this](wire::PlanStatus&& s, const Info& i) { on_status(s, i); }, &status_reader);
    // Optional: permissions written before issue 24 may not grant it; planning works without.
    try {
      make_reader<wire::PathValidity>(
          subscriber, own_samples_of(topics.validity), wire::TopicKind::kPathValidity,
          [this](wire::PathValidity&& v, const Info& i) { on_validity(v, i); }, &validity_reader);
    } catch (const ClientError&) {
      validity_reader = nullptr;
    }
  } catch (const ClientError& e) {
    planning_refused = e.what();
    if (requests_w) publisher->delete_datawriter(requests_w);
    if (cancel_writer) publisher->delete_datawriter(cancel_writer);
    if (solution_reader) subscriber->delete_datareader(solution_reader);
    cancel_writer = nullptr;
    solution_reader = nullptr;
    throw;
  }
  request_writer = requests_w;  // last: once set, all four exist
}

// The map writer (secure mode: on the first publish_map()). Throws ClientError when it cannot be made.
dds::DataWriter* Client::Impl::ensure_map_writer() {
  std::lock_guard lock(endpoints_mutex);
  if (map_writer != nullptr) return map_writer;
  if (!maps_refused.empty()) throw ClientError(maps_refused);
  try {
    map_writer = make_writer(topics.map, wire::TopicKind::kMapUpdate, map_listener.get());
  } catch (const ClientError& e) {
    maps_refused = e.what();
    throw;
  }
  return map_writer;
}

Client::Impl::Impl(ClientOptions opts) : options(std::move(opts)) {
  try {
    domain_id = options.domain_id >= 0 ? options.domain_id : wire::domain_id_from_env(0);
    wire::check_lease_s(options.lease_s, "ClientOptions::lease_s");
    if (!(options.resend_after_s >= 0) || !std::isfinite(options.resend_after_s)) {
      throw ClientError("ClientOptions::resend_after_s must be a finite number of seconds >= 0 (0 = never resend)");
    }
  } catch (const std::invalid_argument& e) {
    throw ClientError(e.what());
  }
  if (options.client_id.empty()) options.client_id = make_client_id();
  wire::ParticipantConfig pc;
  pc.domain_id = domain_id;
  pc.name = "bigha-client/" + options.client_id;
  pc.security_dir = options.security_dir;
  pc.lease_s = options.lease_s;
  try {
    participant = wire::create_participant(pc);
    if (!options.security_dir.empty()) security_subject = wire::security_subject(options.security_dir);
    topics = wire::make_wire_topics(participant.get(), refusals);
  } catch (const std::exception& e) {
    throw ClientError(e.what());
  }
  requester = wire::participant_identity(participant->guid().guidPrefix);
  identity = security_subject.empty() ? requester : wire::subject_identity(security_subject);
  if (!security_subject.empty() && !wire::subject_fits_partition(security_subject)) {
    throw ClientError("the certificate subject '" + security_subject + "' cannot name a DDS partition (no * ? [ ] \\)");
  }
  const std::string own = security_subject.empty() ? wire::pool_partition(options.pool)
                                                   : wire::identity_partition(options.pool, security_subject);
  publisher = wire::create_publisher(participant, wire::with_partition(dds::PUBLISHER_QOS_DEFAULT, own));
  subscriber = participant->create_subscriber(wire::with_partition(dds::SUBSCRIBER_QOS_DEFAULT, own));
  pool_subscriber = security_subject.empty() ? subscriber
                                             : participant->create_subscriber(wire::with_partition(
                                                   dds::SUBSCRIBER_QOS_DEFAULT, wire::pool_partition(options.pool)));
  if (publisher == nullptr || subscriber == nullptr || pool_subscriber == nullptr) {
    throw ClientError("cannot create a DDS publisher or subscriber");
  }

  map_listener = std::make_unique<wire::MatchingWriterListener>([this] { schedule_republish(); });
  make_reader<wire::DaemonStatus>(pool_subscriber, topics.daemon_status, wire::TopicKind::kDaemonStatus,
                                  [this](wire::DaemonStatus&& s, const Info& i) { on_daemon_status(s, i); });
  // Without security nothing is refused: make every endpoint now, so that they have long matched
  // the daemons when the first request or map is sent.
  if (security_subject.empty()) {
    ensure_planning_endpoints();
    ensure_map_writer();
  }
  republisher = std::thread([this] { republish_loop(); });
}

Client::Impl::~Impl() {
  {
    std::lock_guard lock(republish_mutex);
    stopping = true;
  }
  republish_cv.notify_all();
  if (republisher.joinable()) republisher.join();
  // Let the last requests, cancels and maps reach the daemons before leaving.
  const eprosima::fastrtps::Duration_t ack_timeout(0, 500000000);
  if (dds::DataWriter* w = request_writer.load()) w->wait_for_acknowledgments(ack_timeout);
  if (cancel_writer) cancel_writer->wait_for_acknowledgments(ack_timeout);
  participant.reset();
}

}  // namespace bigha
