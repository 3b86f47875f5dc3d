#include "daemon.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/topics.hpp"
#include "builtin_maps.hpp"
#include "client_rate_limiter.hpp"
#include "config_loader.hpp"
#include "map_store.hpp"
#include "pool_membership.hpp"
#include "request_validation.hpp"
#include "session_pool.hpp"
#include "wire_convert.hpp"

namespace bigha::service {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

// Calls `on_sample` for every valid sample a reader holds, on the DDS listener thread.
template <class Sample>
class TakeListener : public dds::DataReaderListener {
 public:
  explicit TakeListener(std::function<void(Sample&&)> on_sample) : on_sample_(std::move(on_sample)) {}
  void on_data_available(dds::DataReader* reader) override {
    Sample sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      try {
        on_sample_(std::move(sample));
      } catch (const std::exception& e) {
        spdlog::error("{}: {}", reader->get_topicdescription()->get_name(), e.what());
      }
      sample = Sample();
    }
  }

 private:
  std::function<void(Sample&&)> on_sample_;
};

// The request reader's listener: every request with the writer it came from, and the writers that
// went away (liveliness lapsed: the client died; unmatched: the client left).
class RequestListener : public dds::DataReaderListener {
 public:
  RequestListener(std::function<void(wire::PlanRequest&&, const dds::InstanceHandle_t&)> on_request,
                  std::function<void(const dds::InstanceHandle_t&, const char*)> on_writer_gone)
      : on_request_(std::move(on_request)), on_writer_gone_(std::move(on_writer_gone)) {}
  void on_data_available(dds::DataReader* reader) override {
    wire::PlanRequest sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      try {
        on_request_(std::move(sample), info.publication_handle);
      } catch (const std::exception& e) {
        spdlog::error("{}: {}", reader->get_topicdescription()->get_name(), e.what());
      }
      sample = wire::PlanRequest();
    }
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& status) override {
    spdlog::debug("request writers: {} alive ({:+}), {} not alive ({:+})", status.alive_count, status.alive_count_change,
                  status.not_alive_count, status.not_alive_count_change);
    if (status.not_alive_count_change > 0) on_writer_gone_(status.last_publication_handle, "its DDS liveliness lapsed");
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
    spdlog::debug("request writers matched: {} ({:+})", status.current_count, status.current_count_change);
    if (status.current_count_change < 0) on_writer_gone_(status.last_publication_handle, "it left the DDS domain");
  }

 private:
  std::function<void(wire::PlanRequest&&, const dds::InstanceHandle_t&)> on_request_;
  std::function<void(const dds::InstanceHandle_t&, const char*)> on_writer_gone_;
};

// Fast CDR throws when a sample does not fit its buffers; report that as a failed write.
bool write_sample(dds::DataWriter* writer, void* sample) {
  try {
    return writer->write(sample);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", writer->get_topic()->get_name(), e.what());
    return false;
  }
}

}  // namespace

struct Daemon::Impl : SessionSink {
  DaemonOptions options;
  const std::string name;
  const Clock::time_point started = Clock::now();

  MapStore maps;
  PoolMembership membership;
  ClientRateLimiter rate_limiter;
  std::unique_ptr<SessionPool> pool;

  wire::ParticipantPtr participant;
  std::string security_subject;  // secure mode: the subject of the daemon's certificate
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::DataWriter* solution_writer = nullptr;
  dds::DataWriter* status_writer = nullptr;
  dds::DataWriter* daemon_status_writer = nullptr;
  std::vector<dds::DataReader*> readers;
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners;

  // Requests not yet ended, by the request writer (one per client) they came from, so that the
  // requests of a client that died or left are ended at once instead of running to their budget.
  std::mutex writers_mutex;
  std::map<dds::InstanceHandle_t, std::set<std::string>> requests_by_writer;
  std::map<std::string, dds::InstanceHandle_t> writer_of_request;

  std::mutex rate_log_mutex;
  std::map<std::string, uint64_t> rate_limited;  // refused by the rate limit since the last summary, per client

  std::mutex status_mutex;
  std::condition_variable status_cv;
  bool status_now = false;
  bool stopping = false;
  std::thread status_thread;
  std::once_flag shutdown_once;

  static DaemonOptions with_default_limits(DaemonOptions o) {
    apply_default_limits(o.config);
    return o;
  }

  explicit Impl(DaemonOptions opts)
      : options(with_default_limits(std::move(opts))),
        name(options.config.name()),
        maps(options.config.limits().max_maps(), options.config.limits().max_map_cells()),
        membership(options.config.name(), options.config.status_period_s()),
        rate_limiter(options.config.limits().max_requests_per_s_per_client(),
                     options.config.limits().max_request_burst_per_client()) {
    for (auto& snapshot : load_builtin_maps(options.config, options.config_dir)) maps.install(std::move(snapshot));
    pool = std::make_unique<SessionPool>(options.config.slots(), options.config.queue_bound(), *this, PlanFunction{},
                                         options.config.limits().max_queued_per_client(),
                                         options.config.limits().max_running_per_client());
    pool->set_map_version_lookup([this](const std::string& map_id) -> uint64_t {
      const MapSnapshotPtr current = maps.get(map_id);
      return current ? current->version : 0;
    });
    join_domain();
    maps.set_on_installed([this](const MapInfo&) { request_status_now(); });
    maps.set_on_rejected([this](const MapRejection&) { request_status_now(); });
    status_thread = std::thread([this] { status_loop(); });
    spdlog::info("bighad '{}' serving pool '{}' on DDS domain {}: {} slot(s), queue bound {}, {} map(s)", name,
                 options.config.pool(), options.domain_id, options.config.slots(), options.config.queue_bound(),
                 maps.list().size());
  }

  ~Impl() override { shutdown("the daemon is shutting down"); }

  template <class PubSubType>
  dds::Topic* make_topic(const char* topic_name) {
    dds::TypeSupport type(new PubSubType());
    if (type.register_type(participant.get()) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error(std::string("cannot register the type of ") + topic_name);
    }
    dds::Topic* topic = participant->create_topic(topic_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error(std::string("cannot create topic ") + topic_name);
    return topic;
  }

  // In secure mode Fast DDS refuses the endpoints the permissions do not grant.
  std::runtime_error refused(const char* what, dds::Topic* topic) const {
    std::string message = std::string("cannot create a ") + what + " of " + topic->get_name();
    if (!security_subject.empty()) {
      message += ": the DDS Security permissions of certificate '" + security_subject + "' do not grant it (" +
                 options.security_dir + "/permissions.p7s must hold the daemon's grant)";
    }
    return std::runtime_error(message);
  }

  dds::DataWriter* make_writer(dds::Topic* topic, wire::TopicKind kind) {
    dds::DataWriter* w = publisher->create_datawriter(topic, wire::writer_qos(kind));
    if (w == nullptr) throw refused("writer", topic);
    return w;
  }

  void add_reader(dds::Topic* topic, wire::TopicKind kind, std::unique_ptr<dds::DataReaderListener> listener,
                  const dds::StatusMask& mask) {
    dds::DataReader* r = subscriber->create_datareader(topic, wire::reader_qos(kind), listener.get(), mask);
    if (r == nullptr) throw refused("reader", topic);
    readers.push_back(r);
    listeners.push_back(std::move(listener));
  }

  template <class Sample>
  void make_reader(dds::Topic* topic, wire::TopicKind kind, std::function<void(Sample&&)> on_sample) {
    add_reader(topic, kind, std::make_unique<TakeListener<Sample>>(std::move(on_sample)), dds::StatusMask::all());
  }

  void join_domain() {
    wire::ParticipantConfig pc;
    pc.domain_id = options.domain_id;
    pc.name = "bighad/" + name;
    if (!options.udp_interface.empty()) pc.udp_interface = options.udp_interface;
    pc.security_dir = options.security_dir;
    participant = wire::create_participant(pc);
    if (!options.security_dir.empty()) {
      security_subject = wire::security_subject(options.security_dir);
      spdlog::info("secure mode (DDS Security: authenticated, access-controlled, encrypted) as '{}', files in {}",
                   security_subject, options.security_dir);
    }

    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(wire::pool_partition(options.config.pool()).c_str());
    publisher = participant->create_publisher(pub_qos);
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(wire::pool_partition(options.config.pool()).c_str());
    subscriber = participant->create_subscriber(sub_qos);
    if (publisher == nullptr || subscriber == nullptr) throw std::runtime_error("cannot create a DDS publisher or subscriber");

    dds::Topic* request_topic = make_topic<wire::PlanRequestPubSubType>(wire::kPlanRequestTopic);
    dds::Topic* cancel_topic = make_topic<wire::PlanCancelPubSubType>(wire::kPlanCancelTopic);
    dds::Topic* map_topic = make_topic<wire::MapUpdatePubSubType>(wire::kMapUpdateTopic);
    dds::Topic* solution_topic = make_topic<wire::PlanSolutionPubSubType>(wire::kPlanSolutionTopic);
    dds::Topic* status_topic = make_topic<wire::PlanStatusPubSubType>(wire::kPlanStatusTopic);
    dds::Topic* daemon_topic = make_topic<wire::DaemonStatusPubSubType>(wire::kDaemonStatusTopic);

    solution_writer = make_writer(solution_topic, wire::TopicKind::kPlanSolution);
    status_writer = make_writer(status_topic, wire::TopicKind::kPlanStatus);
    daemon_status_writer = make_writer(daemon_topic, wire::TopicKind::kDaemonStatus);

    add_reader(request_topic, wire::TopicKind::kPlanRequest,
               std::make_unique<RequestListener>(
                   [this](wire::PlanRequest&& r, const dds::InstanceHandle_t& writer) { on_request(r, writer); },
                   [this](const dds::InstanceHandle_t& writer, const char* why) { on_writer_gone(writer, why); }),
               dds::StatusMask::all());
    make_reader<wire::PlanCancel>(cancel_topic, wire::TopicKind::kPlanCancel, [this](wire::PlanCancel&& c) {
      if (!pool->cancel(c.request_id(), c.client_id())) {
        spdlog::debug("cancel of request {}: not active here", c.request_id());
      }
    });
    make_reader<wire::MapUpdate>(map_topic, wire::TopicKind::kMapUpdate, [this](wire::MapUpdate&& m) {
      spdlog::debug("map '{}' version {} received ({})", m.map_id(), m.version(), m.kind() == wire::MAP_PATCH ? "patch" : "full");
      maps.submit(to_map_update(std::move(m)));
    });
    make_reader<wire::DaemonStatus>(daemon_topic, wire::TopicKind::kDaemonStatus,
                                    [this](wire::DaemonStatus&& s) { membership.heard_from(s.daemon()); });
  }

  void on_request(const wire::PlanRequest& r, const dds::InstanceHandle_t& writer) {
    if (!membership.should_take(r.target_daemon())) return;
    const auto received = Clock::now();
    // First, before any other work: a flooding client costs one table lookup per request.
    if (!rate_limiter.admit(r.client_id(), received)) {
      std::ostringstream why;
      why << "client '" << r.client_id() << "' sends more than limits.max_requests_per_s_per_client = "
          << rate_limiter.rate_per_s() << " requests/s (burst " << rate_limiter.burst()
          << "); slow down, or supersede requests with `replaces`";
      // Logged as a summary by the status thread: a flood must not flood the log too.
      pool->reject(r.request_id(), r.client_id(), wire::OVER_CAPACITY, why.str(), /*log=*/false);
      {
        std::lock_guard lock(rate_log_mutex);
        // Bounded: ids beyond the first 64 of a period are counted together.
        ++rate_limited[rate_limited.size() < 64 || rate_limited.count(r.client_id()) ? r.client_id() : "<other clients>"];
      }
      return;
    }
    auto checked = validate_request(r, maps, options.config);
    if (auto* rejection = std::get_if<Rejection>(&checked)) {
      pool->reject(r.request_id(), r.client_id(), rejection->code, rejection->message);
      return;
    }
    PoolJob job;
    job.request_id = r.request_id();
    job.client_id = r.client_id();
    job.replaces = r.replaces();
    job.request = std::move(std::get<ValidatedRequest>(checked));
    job.received = received;
    {
      std::lock_guard lock(writers_mutex);
      if (!writer_of_request.count(r.request_id())) {
        writer_of_request[r.request_id()] = writer;
        requests_by_writer[writer].insert(r.request_id());
      }
    }
    pool->submit(std::move(job));
  }

  // A client's request writer is gone: end its requests (CANCELED), freeing their slots.
  void on_writer_gone(const dds::InstanceHandle_t& writer, const char* why) {
    std::set<std::string> ids;
    {
      std::lock_guard lock(writers_mutex);
      auto it = requests_by_writer.find(writer);
      if (it == requests_by_writer.end()) return;
      ids = std::move(it->second);
      requests_by_writer.erase(it);
      for (const auto& id : ids) writer_of_request.erase(id);
    }
    for (const auto& id : ids) {
      if (pool->cancel(id, "", std::string("the client that sent it is gone (") + why + "); ended by the daemon")) {
        spdlog::warn("request {}: canceled, its client is gone ({})", id, why);
      }
    }
  }

  void forget_request(const std::string& id) {
    std::lock_guard lock(writers_mutex);
    auto it = writer_of_request.find(id);
    if (it == writer_of_request.end()) return;
    auto w = requests_by_writer.find(it->second);
    if (w != requests_by_writer.end()) {
      w->second.erase(id);
      if (w->second.empty()) requests_by_writer.erase(w);
    }
    writer_of_request.erase(it);
  }

  // SessionSink: called from listener, pool and search threads.
  void on_status(const StatusEvent& event) override {
    wire::PlanStatus sample = to_wire_status(name, event);
    if (!write_sample(status_writer, &sample)) spdlog::error("request {}: the status could not be written", event.request_id);
    // A REJECTED for a duplicate id must not forget the running request of that id.
    const bool terminal = event.status != wire::ACCEPTED && event.status != wire::EXECUTING;
    if (terminal && !(event.status == wire::REJECTED && event.code == wire::INVALID_REQUEST)) forget_request(event.request_id);
  }

  void on_solution(const std::string& request_id, const std::string& client_id, uint32_t sequence, uint64_t map_version,
                   const PlanSolutionEvent& solution) override {
    wire::PlanSolution sample = to_wire_solution(name, request_id, client_id, sequence, map_version, solution,
                                                 options.config.limits().max_path_states());
    if (!write_sample(solution_writer, &sample)) spdlog::error("request {}: solution {} could not be written", request_id, sequence);
  }

  void request_status_now() {
    {
      std::lock_guard lock(status_mutex);
      status_now = true;
    }
    status_cv.notify_all();
  }

  void publish_daemon_status(double expansions_per_s) {
    const PoolStats stats = pool->stats();
    wire::DaemonStatus s;
    s.daemon(name);
    s.pool(options.config.pool());
    s.uptime_s(std::chrono::duration<double>(Clock::now() - started).count());
    s.slots(stats.slots);
    s.active_requests(stats.active);
    s.queued_requests(stats.queued);
    s.requests_total(stats.requests_total);
    for (const auto& m : maps.list()) {
      wire::MapVersion v;
      v.map_id(m.id);
      v.version(m.version);
      v.width(static_cast<uint32_t>(m.width));
      v.height(static_cast<uint32_t>(m.height));
      s.maps().push_back(std::move(v));
    }
    s.expansions_per_s(expansions_per_s);
    s.status_period_s(options.config.status_period_s());
    for (const auto& r : maps.recent_rejections()) {
      wire::MapRejection w;
      w.map_id(r.map_id);
      w.version(r.version);
      w.reason(r.reason.substr(0, 400));
      s.map_rejections().push_back(std::move(w));
    }
    write_sample(daemon_status_writer, &s);
  }

  // Publishes the daemon's status every period and at once after a map was installed.
  void log_rate_limited() {
    std::map<std::string, uint64_t> counts;
    {
      std::lock_guard lock(rate_log_mutex);
      counts.swap(rate_limited);
    }
    for (const auto& [client, n] : counts) {
      spdlog::warn("client '{}': {} request(s) REJECTED (OVER_CAPACITY) by limits.max_requests_per_s_per_client = {}/s",
                   client, n, rate_limiter.rate_per_s());
    }
  }

  void status_loop() {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.config.status_period_s()));
    const auto tick = std::min<Clock::duration>(period, std::chrono::milliseconds(250));
    uint64_t last_expansions = 0;
    Clock::time_point last_time = Clock::now() - period;  // publish at once
    double expansions_per_s = 0;
    std::unique_lock lock(status_mutex);
    while (!stopping) {
      const bool now_requested = status_now;
      status_now = false;
      lock.unlock();
      const auto now = Clock::now();
      if (now_requested || now - last_time >= period) {
        const double dt = std::chrono::duration<double>(now - last_time).count();
        if (now - last_time >= period) {
          const uint64_t total = pool->stats().expansions_total;
          expansions_per_s = static_cast<double>(total - last_expansions) / dt;
          last_expansions = total;
          last_time = now;
        }
        publish_daemon_status(expansions_per_s);
      }
      log_rate_limited();
      lock.lock();
      status_cv.wait_for(lock, tick, [&] { return stopping || status_now; });
    }
  }

  void shutdown(const std::string& message) {
    std::call_once(shutdown_once, [&] {
      spdlog::info("bighad '{}' shutting down: {}", name, message);
      // Stop taking input first, so nothing new starts while running requests are aborted.
      for (auto* r : readers) r->set_listener(nullptr);
      maps.stop();
      pool->shutdown(message);
      {
        std::lock_guard lock(status_mutex);
        stopping = true;
      }
      status_cv.notify_all();
      if (status_thread.joinable()) status_thread.join();
      // Let the final statuses reach the clients before the writers go away.
      const eprosima::fastrtps::Duration_t ack_timeout(1, 0);
      status_writer->wait_for_acknowledgments(ack_timeout);
      solution_writer->wait_for_acknowledgments(ack_timeout);
      participant.reset();
      spdlog::info("bighad '{}' stopped", name);
    });
  }
};

Daemon::Daemon(DaemonOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Daemon::~Daemon() = default;
void Daemon::shutdown(const std::string& message) { impl_->shutdown(message); }

}  // namespace bigha::service
