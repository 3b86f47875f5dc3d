#include "bigha/client/client.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/client_filter.hpp"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/topics.hpp"
#include "wire_messages.hpp"

namespace bigha {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using namespace client_detail;

namespace {

template <class Sample>
class TakeListener : public dds::DataReaderListener {
 public:
  explicit TakeListener(std::function<void(const Sample&)> on_sample) : on_sample_(std::move(on_sample)) {}
  void on_data_available(dds::DataReader* reader) override {
    Sample sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample);
    }
  }

 private:
  std::function<void(const Sample&)> on_sample_;
};

class MatchListener : public dds::DataWriterListener {
 public:
  explicit MatchListener(std::function<void()> on_new_match) : on_new_match_(std::move(on_new_match)) {}
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& info) override {
    if (info.current_count_change > 0) on_new_match_();
  }

 private:
  std::function<void()> on_new_match_;
};

std::string make_client_id() {
  static std::atomic<int> counter{0};
  char host[64] = {};
  gethostname(host, sizeof(host) - 1);
  return std::string(host) + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

// Keys are serialised into a fixed buffer sized from the IDL's default string bound (255).
constexpr std::size_t kMaxIdLength = 200;

// Fast CDR throws when a sample does not fit its buffers; report that as a failed write.
bool write_sample(dds::DataWriter* writer, void* sample) {
  try {
    return writer->write(sample);
  } catch (const std::exception&) {
    return false;
  }
}

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

}  // namespace

// When each daemon was last heard of, shared by the Client and its handles: a handle whose daemon
// falls silent (killed, crashed) ends as kTimedOut instead of waiting for ever.
struct DaemonLiveness {
  std::mutex mutex;
  struct Seen {
    Clock::time_point last;
    double period_s = 1.0;
  };
  std::map<std::string, Seen> seen;
  void heard(const std::string& name, double period_s) {
    std::lock_guard lock(mutex);
    seen[name] = {Clock::now(), period_s};
  }
  // Seconds since the daemon was last heard of when that is more than three of its status periods
  // (at least 1.5 s); 0 while it is alive or was never heard of.
  double silent_for(const std::string& name) {
    std::lock_guard lock(mutex);
    auto it = seen.find(name);
    if (it == seen.end()) return 0;
    const double age = std::chrono::duration<double>(Clock::now() - it->second.last).count();
    return age > std::max(3.0 * it->second.period_s, 1.5) ? age : 0;
  }
};

// ---------------------------------------------------------------------------------------------
struct PlanHandle::State {
  std::string request_id;
  std::string daemon;
  std::function<void(const Solution&)> on_solution;
  std::function<void(const StatusUpdate&)> on_status;
  Clock::time_point sent;
  Clock::duration answer_timeout{};

  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  PlanOutcome outcome;
  bool answered = false;
  bool terminal = false;
  bool done = false;
  Clock::time_point terminal_at;
  std::function<void()> on_done;  // lets the Client forget the request
  std::shared_ptr<DaemonLiveness> liveness;

  void end_locked(RequestStatus status, std::string message) {
    outcome.final_status.request_id = request_id;
    outcome.final_status.daemon = daemon;
    outcome.final_status.status = status;
    outcome.final_status.code = ErrorCode::kInternal;
    outcome.final_status.message = std::move(message);
    outcome.statuses.push_back(status);
    terminal = true;
    terminal_at = Clock::now();
    done = true;
    cv.notify_all();
  }

  // Solutions and statuses travel on different topics, so the terminal status may overtake the last
  // solutions; it says how many there are, and the handle completes once they all arrived (or 2 s on).
  void maybe_complete_locked() {
    if (done || !terminal) return;
    if (outcome.solutions.size() >= outcome.final_status.solutions || Clock::now() - terminal_at > std::chrono::seconds(2)) {
      outcome.solutions_after_terminal = 0;
      for (const auto& s : outcome.solutions) {
        if (s.sequence >= outcome.final_status.solutions) ++outcome.solutions_after_terminal;
      }
      done = true;
      cv.notify_all();
    }
  }

  // Time-outs are judged by whoever waits.
  void check_timeouts_locked() {
    if (done) return;
    if (!answered && Clock::now() - sent > answer_timeout) {
      end_locked(RequestStatus::kTimedOut,
                 "daemon '" + daemon + "' did not answer request " + request_id + " within " +
                     std::to_string(std::chrono::duration<double>(answer_timeout).count()) +
                     " s; is bighad running on this DDS domain and pool?");
      return;
    }
    if (answered && !terminal && liveness) {
      if (const double silent = liveness->silent_for(daemon); silent > 0) {
        char seconds_text[32];
        std::snprintf(seconds_text, sizeof(seconds_text), "%.1f", silent);
        end_locked(RequestStatus::kTimedOut, "daemon '" + daemon + "' fell silent (no status for " + seconds_text +
                                                 " s) while request " + request_id +
                                                 " was running; it may have crashed: resend the request");
        return;
      }
    }
    maybe_complete_locked();
  }
};

const std::string& PlanHandle::request_id() const {
  static const std::string empty;
  return state_ ? state_->request_id : empty;
}

bool PlanHandle::done() const {
  if (!state_) return true;
  std::lock_guard lock(state_->mutex);
  state_->check_timeouts_locked();
  return state_->done;
}

const PlanOutcome* PlanHandle::wait_for(std::chrono::milliseconds timeout) const {
  if (!state_) throw ClientError("wait on an empty PlanHandle");
  const auto until = Clock::now() + timeout;
  std::unique_lock lock(state_->mutex);
  while (true) {
    state_->check_timeouts_locked();
    if (state_->done) break;
    if (Clock::now() >= until) return nullptr;
    state_->cv.wait_until(lock, std::min(until, Clock::now() + std::chrono::milliseconds(50)));
  }
  std::function<void()> on_done = std::move(state_->on_done);
  state_->on_done = nullptr;
  lock.unlock();
  if (on_done) on_done();
  return &state_->outcome;
}

const PlanOutcome& PlanHandle::wait() const& { return *wait_for(std::chrono::hours(24 * 365)); }
PlanOutcome PlanHandle::wait() const&& { return *wait_for(std::chrono::hours(24 * 365)); }

// ---------------------------------------------------------------------------------------------
struct Client::Impl {
  ClientOptions options;
  int domain_id = 0;
  wire::ParticipantPtr participant;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::string security_subject;  // secure mode: the subject of this participant's certificate
  dds::Topic* request_topic = nullptr;
  dds::Topic* cancel_topic = nullptr;
  dds::Topic* map_topic = nullptr;
  dds::Topic* solution_topic = nullptr;
  dds::Topic* status_topic = nullptr;
  // Every client reads daemon statuses. In secure mode the endpoints of planning and of publishing
  // maps are made on first use: the permissions may grant a participant only one of the two (a mapper
  // cannot plan, a planner cannot publish maps), and Fast DDS refuses (and logs) the endpoints they
  // do not grant. Set once under endpoints_mutex and never changed until the Client goes.
  std::mutex endpoints_mutex;
  std::atomic<dds::DataWriter*> request_writer{nullptr};
  dds::DataWriter* cancel_writer = nullptr;
  dds::DataReader* solution_reader = nullptr;
  dds::DataReader* status_reader = nullptr;
  std::string planning_refused;  // why the planning endpoints could not be made (then not tried again)
  dds::DataWriter* map_writer = nullptr;
  std::string maps_refused;
  dds::DataReader* daemon_reader = nullptr;
  std::vector<std::unique_ptr<dds::DataReaderListener>> reader_listeners;
  std::unique_ptr<MatchListener> map_match_listener;

  mutable std::mutex mutex;
  mutable std::condition_variable daemons_cv;
  struct SeenDaemon {
    DaemonInfo info;
    Clock::time_point last_seen;
    double period_s = 1.0;
  };
  std::map<std::string, SeenDaemon> daemons;
  std::shared_ptr<DaemonLiveness> liveness = std::make_shared<DaemonLiveness>();
  std::map<std::string, std::shared_ptr<PlanHandle::State>> requests;
  uint64_t next_request = 0;

  // Maps this client published, kept to re-send the full map to late-joining daemons after patches.
  std::mutex maps_mutex;
  struct LocalMap {
    GridMap grid;
    uint64_t version = 0;
    bool last_was_patch = false;
  };
  std::map<std::string, LocalMap> local_maps;
  std::mutex republish_mutex;
  std::condition_variable republish_cv;
  bool republish_pending = false;
  bool stopping = false;
  std::thread republisher;

  template <class PubSubType>
  dds::Topic* make_topic(const char* name) {
    dds::TypeSupport type(new PubSubType());
    type.register_type(participant.get());
    dds::Topic* topic = participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw ClientError(std::string("cannot create DDS topic ") + name);
    return topic;
  }

  // Why Fast DDS refused an endpoint; in secure mode almost always the permissions.
  std::string refusal(bool writer, dds::TopicDescription* topic) const {
    if (security_subject.empty()) {
      return std::string("cannot create a DDS ") + (writer ? "writer" : "reader") + " of " + topic->get_name();
    }
    return std::string("this participant is not permitted to ") + (writer ? "publish " : "subscribe to ") + topic->get_name() +
           " (DDS Security permissions of certificate '" + security_subject + "')";
  }

  template <class Sample>
  dds::DataReader* make_reader(dds::TopicDescription* topic, wire::TopicKind kind, std::function<void(const Sample&)> fn) {
    auto listener = std::make_unique<TakeListener<Sample>>(std::move(fn));
    dds::DataReader* r = subscriber->create_datareader(topic, wire::reader_qos(kind), listener.get());
    if (r == nullptr) throw ClientError(refusal(false, topic));
    reader_listeners.push_back(std::move(listener));
    return r;
  }

  // `topic` restricted to samples whose client_id is this client's (a DDS content filter).
  dds::ContentFilteredTopic* own_samples_of(dds::Topic* topic) {
    dds::ContentFilteredTopic* filtered = participant->create_contentfilteredtopic(
        topic->get_name() + "/client", topic, wire::kClientFilterExpression, {options.client_id}, wire::kClientFilterClass);
    if (filtered == nullptr) throw ClientError("cannot create a content filter on " + topic->get_name());
    return filtered;
  }

  dds::DataWriter* make_writer(dds::Topic* topic, wire::TopicKind kind, dds::DataWriterListener* listener = nullptr) {
    dds::DataWriter* w = publisher->create_datawriter(topic, wire::writer_qos(kind), listener);
    if (w == nullptr) throw ClientError(refusal(true, topic));
    return w;
  }

  // The request and cancel writers and the solution and status readers (secure mode: on the first
  // plan() or cancel()). Throws ClientError when they cannot be made, and on every later call.
  void ensure_planning_endpoints() {
    std::lock_guard lock(endpoints_mutex);
    if (request_writer.load() != nullptr) return;
    if (!planning_refused.empty()) throw ClientError(planning_refused);
    dds::DataWriter* requests = nullptr;
    try {
      // The request writer first: when the permissions do not let this participant plan, its
      // refusal is the one to report.
      requests = make_writer(request_topic, wire::TopicKind::kPlanRequest);
      cancel_writer = make_writer(cancel_topic, wire::TopicKind::kPlanCancel);
      // Only this client's solutions and statuses (a content filter on client_id): a client never
      // spends its receive thread on the traffic of the others.
      solution_reader = make_reader<wire::PlanSolution>(own_samples_of(solution_topic), wire::TopicKind::kPlanSolution,
                                                       [this](const wire::PlanSolution& s) { on_solution(s); });
      status_reader = make_reader<wire::PlanStatus>(own_samples_of(status_topic), wire::TopicKind::kPlanStatus,
                                                   [this](const wire::PlanStatus& s) { on_status(s); });
    } catch (const ClientError& e) {
      planning_refused = e.what();
      if (requests) publisher->delete_datawriter(requests);
      if (cancel_writer) publisher->delete_datawriter(cancel_writer);
      if (solution_reader) subscriber->delete_datareader(solution_reader);
      cancel_writer = nullptr;
      solution_reader = nullptr;
      throw;
    }
    request_writer = requests;  // last: once set, all four exist
  }

  // The map writer (secure mode: on the first publish_map()). Throws ClientError when it cannot be made.
  dds::DataWriter* ensure_map_writer() {
    std::lock_guard lock(endpoints_mutex);
    if (map_writer != nullptr) return map_writer;
    if (!maps_refused.empty()) throw ClientError(maps_refused);
    try {
      map_writer = make_writer(map_topic, wire::TopicKind::kMapUpdate, map_match_listener.get());
    } catch (const ClientError& e) {
      maps_refused = e.what();
      throw;
    }
    return map_writer;
  }

  explicit Impl(ClientOptions opts) : options(std::move(opts)) {
    try {
      domain_id = options.domain_id >= 0 ? options.domain_id : wire::domain_id_from_env(0);
    } catch (const std::invalid_argument& e) {
      throw ClientError(e.what());
    }
    if (options.client_id.empty()) options.client_id = make_client_id();
    wire::ParticipantConfig pc;
    pc.domain_id = domain_id;
    pc.name = "bigha-client/" + options.client_id;
    pc.security_dir = options.security_dir;
    try {
      participant = wire::create_participant(pc);
      if (!options.security_dir.empty()) security_subject = wire::security_subject(options.security_dir);
    } catch (const std::exception& e) {
      throw ClientError(e.what());
    }
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(wire::pool_partition(options.pool).c_str());
    publisher = participant->create_publisher(pub_qos);
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(wire::pool_partition(options.pool).c_str());
    subscriber = participant->create_subscriber(sub_qos);
    if (publisher == nullptr || subscriber == nullptr) throw ClientError("cannot create a DDS publisher or subscriber");

    request_topic = make_topic<wire::PlanRequestPubSubType>(wire::kPlanRequestTopic);
    cancel_topic = make_topic<wire::PlanCancelPubSubType>(wire::kPlanCancelTopic);
    map_topic = make_topic<wire::MapUpdatePubSubType>(wire::kMapUpdateTopic);
    solution_topic = make_topic<wire::PlanSolutionPubSubType>(wire::kPlanSolutionTopic);
    status_topic = make_topic<wire::PlanStatusPubSubType>(wire::kPlanStatusTopic);
    dds::Topic* daemon_topic = make_topic<wire::DaemonStatusPubSubType>(wire::kDaemonStatusTopic);

    map_match_listener = std::make_unique<MatchListener>([this] { schedule_republish(); });
    daemon_reader = make_reader<wire::DaemonStatus>(daemon_topic, wire::TopicKind::kDaemonStatus,
                                                   [this](const wire::DaemonStatus& s) { on_daemon_status(s); });
    // Without security nothing is refused: make every endpoint now, so that they have long matched
    // the daemons when the first request or map is sent.
    if (security_subject.empty()) {
      ensure_planning_endpoints();
      ensure_map_writer();
    }
    republisher = std::thread([this] { republish_loop(); });
  }

  ~Impl() {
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

  std::shared_ptr<PlanHandle::State> find_request(const std::string& id, const std::string& client_id) {
    if (client_id != options.client_id) return nullptr;
    std::lock_guard lock(mutex);
    auto it = requests.find(id);
    return it == requests.end() ? nullptr : it->second;
  }

  void on_solution(const wire::PlanSolution& s) {
    auto state = find_request(s.request_id(), s.client_id());
    if (!state) return;
    Solution solution = from_wire(s);
    {
      std::lock_guard lock(state->mutex);
      if (state->done) return;
      state->answered = true;
      state->outcome.solutions.push_back(solution);
    }
    if (state->on_solution) state->on_solution(solution);
    std::lock_guard lock(state->mutex);
    state->maybe_complete_locked();
  }

  void on_status(const wire::PlanStatus& s) {
    auto state = find_request(s.request_id(), s.client_id());
    if (!state) return;
    StatusUpdate update = from_wire(s);
    {
      std::lock_guard lock(state->mutex);
      if (state->terminal) return;
      state->answered = true;
      state->outcome.statuses.push_back(update.status);
      if (is_terminal(update.status)) {
        state->terminal = true;
        state->terminal_at = Clock::now();
        state->outcome.final_status = update;
      }
    }
    if (state->on_status) state->on_status(update);
    std::lock_guard lock(state->mutex);
    state->maybe_complete_locked();
  }

  void on_daemon_status(const wire::DaemonStatus& s) {
    {
      std::lock_guard lock(mutex);
      SeenDaemon& d = daemons[s.daemon()];
      d.info = from_wire(s);
      d.last_seen = Clock::now();
      d.period_s = s.status_period_s() > 0 ? s.status_period_s() : 1.0;
      liveness->heard(s.daemon(), d.period_s);
    }
    daemons_cv.notify_all();
  }

  std::vector<DaemonInfo> live_daemons_locked() const {
    std::vector<DaemonInfo> out;
    const auto now = Clock::now();
    for (const auto& [name, d] : daemons) {
      const auto age = now - d.last_seen;
      if (age > seconds(std::max(3.0 * d.period_s, 1.5))) continue;
      out.push_back(d.info);
      out.back().age_s = std::chrono::duration<double>(age).count();
    }
    return out;
  }

  std::vector<DaemonInfo> wait_daemons(double timeout_s, const std::string& wanted = "") const {
    std::unique_lock lock(mutex);
    const auto until = Clock::now() + seconds(timeout_s);
    while (true) {
      auto live = live_daemons_locked();
      const bool ok = wanted.empty() ? !live.empty()
                                     : std::any_of(live.begin(), live.end(), [&](const DaemonInfo& d) { return d.name == wanted; });
      if (ok || Clock::now() >= until) return live;
      daemons_cv.wait_until(lock, std::min(until, Clock::now() + std::chrono::milliseconds(100)));
    }
  }

  std::string no_daemon_message(const std::string& wanted) const {
    return "no bighad" + (wanted.empty() ? std::string() : " named '" + wanted + "'") + " answered on DDS domain " +
           std::to_string(domain_id) + ", pool '" + options.pool + "' within " +
           std::to_string(options.discovery_timeout_s) + " s; start one (`bighad --domain-id " + std::to_string(domain_id) +
           "`) or check --domain-id / BIGHA_DOMAIN_ID" +
           (security_subject.empty()
                ? "; a daemon in secure mode (bighad --security) only talks to clients with a certificate (--security)"
                : "; in secure mode only daemons whose certificates this identity CA signed are seen");
  }

  // The daemon to send a request to: the named one, or the least loaded of the pool.
  std::string pick_daemon() {
    auto live = wait_daemons(options.discovery_timeout_s, options.daemon);
    if (!options.daemon.empty()) {
      for (const auto& d : live) {
        if (d.name == options.daemon) return d.name;
      }
      throw ClientError(no_daemon_message(options.daemon));
    }
    if (live.empty()) throw ClientError(no_daemon_message(""));
    auto load = [](const DaemonInfo& d) {
      return static_cast<double>(d.active_requests + d.queued_requests) / std::max<uint32_t>(d.slots, 1);
    };
    return std::min_element(live.begin(), live.end(), [&](const DaemonInfo& a, const DaemonInfo& b) {
             return load(a) != load(b) ? load(a) < load(b) : a.name < b.name;
           })->name;
  }

  // Reliable volatile endpoints only deliver to peers matched at write time: wait until the request
  // writer and the reply readers matched `count` daemons (or the deadline passes).
  void wait_for_matches(dds::DataWriter* writer, std::size_t count, bool readers_too) const {
    const auto until = Clock::now() + seconds(options.discovery_timeout_s);
    while (Clock::now() < until) {
      dds::PublicationMatchedStatus pub;
      writer->get_publication_matched_status(pub);
      bool ok = static_cast<std::size_t>(pub.current_count) >= count;
      if (readers_too) {
        dds::SubscriptionMatchedStatus sol, st;
        solution_reader->get_subscription_matched_status(sol);
        status_reader->get_subscription_matched_status(st);
        ok = ok && static_cast<std::size_t>(sol.current_count) >= count && static_cast<std::size_t>(st.current_count) >= count;
      }
      if (ok) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  void schedule_republish() {
    {
      std::lock_guard lock(republish_mutex);
      republish_pending = true;
    }
    republish_cv.notify_all();
  }

  // A late-joining daemon gets the last sample of each map id from the writer's history; if that is
  // a patch it cannot apply it, so the full map is re-sent at its current version (daemons that hold
  // that version already ignore it).
  //
  // The same thread asserts the request writer's liveliness (MANUAL_BY_TOPIC, see wire/topics.hpp):
  // the daemons end the requests of a client whose liveliness lapses.
  void republish_loop() {
    const auto assert_period = seconds(wire::kRequestLivelinessAssertS);
    auto next_assert = Clock::now();
    std::unique_lock lock(republish_mutex);
    while (true) {
      republish_cv.wait_until(lock, next_assert, [&] { return stopping || republish_pending; });
      if (stopping) return;
      if (Clock::now() >= next_assert) {
        lock.unlock();
        if (dds::DataWriter* w = request_writer.load()) w->assert_liveliness();
        lock.lock();
        next_assert = Clock::now() + assert_period;
      }
      if (!republish_pending) continue;
      republish_pending = false;
      lock.unlock();
      std::lock_guard maps_lock(maps_mutex);
      for (auto& [id, m] : local_maps) {
        if (!m.last_was_patch) continue;
        wire::MapUpdate u = to_wire_full_map(id, m.version, m.grid);
        map_writer->write(&u);
        m.last_was_patch = false;
      }
      lock.lock();
    }
  }

  uint64_t highest_known_version(const std::string& map_id) {
    uint64_t v = 0;
    {
      std::lock_guard lock(mutex);
      for (const auto& [name, d] : daemons) {
        for (const auto& m : d.info.maps) {
          if (m.id == map_id) v = std::max(v, m.version);
        }
      }
    }
    std::lock_guard lock(maps_mutex);
    auto it = local_maps.find(map_id);
    if (it != local_maps.end()) v = std::max(v, it->second.version);
    return v;
  }

  void wait_acknowledged(const std::string& what) {
    const eprosima::fastrtps::Duration_t timeout(static_cast<int32_t>(std::max(1.0, options.discovery_timeout_s)), 0);
    if (map_writer->wait_for_acknowledgments(timeout) != ReturnCode_t::RETCODE_OK) {
      throw ClientError(what + " was not acknowledged by the daemons within " + std::to_string(options.discovery_timeout_s) + " s");
    }
  }
};

// ---------------------------------------------------------------------------------------------
Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Client::~Client() = default;

const std::string& Client::client_id() const { return impl_->options.client_id; }
int Client::domain_id() const { return impl_->domain_id; }
const std::string& Client::security_subject() const { return impl_->security_subject; }

std::vector<DaemonInfo> Client::daemons(double timeout_s) const { return impl_->wait_daemons(timeout_s); }

uint64_t Client::publish_map(const std::string& map_id, const GridMap& map, uint64_t version, bool wait_for_ack) {
  try {
    map.validate();
  } catch (const std::invalid_argument& e) {
    throw ClientError("map '" + map_id + "': " + e.what());
  }
  dds::DataWriter* map_writer = impl_->ensure_map_writer();
  if (wait_for_ack) {
    auto live = impl_->wait_daemons(impl_->options.discovery_timeout_s, impl_->options.daemon);
    if (live.empty()) throw ClientError(impl_->no_daemon_message(impl_->options.daemon));
    impl_->wait_for_matches(map_writer, live.size(), false);
  }
  if (version == 0) version = impl_->highest_known_version(map_id) + 1;
  wire::MapUpdate sample = to_wire_full_map(map_id, version, map);
  {
    std::lock_guard lock(impl_->maps_mutex);
    if (map_id.size() > kMaxIdLength) throw ClientError("map id '" + map_id + "' is longer than " + std::to_string(kMaxIdLength) + " characters");
    if (!write_sample(map_writer, &sample)) throw ClientError("map '" + map_id + "' could not be written to DDS");
    auto& local = impl_->local_maps[map_id];
    local.grid = map;
    local.version = version;
    local.last_was_patch = false;
  }
  if (wait_for_ack) impl_->wait_acknowledged("map '" + map_id + "' version " + std::to_string(version));
  return version;
}

uint64_t Client::publish_patch(const std::string& map_id, int col, int row, const GridMap& patch, bool wait_for_ack) {
  dds::DataWriter* map_writer = impl_->ensure_map_writer();
  uint64_t version = 0;
  {
    std::lock_guard lock(impl_->maps_mutex);
    auto it = impl_->local_maps.find(map_id);
    if (it == impl_->local_maps.end()) {
      throw ClientError("map '" + map_id + "': publish the full map with publish_map() before patches");
    }
    GridMap& grid = it->second.grid;
    if (col < 0 || row < 0 || col + patch.width > grid.width || row + patch.height > grid.height ||
        patch.traversability.size() != static_cast<std::size_t>(patch.width) * patch.height) {
      throw ClientError("map '" + map_id + "': the patch leaves the map or its layer size is wrong");
    }
    if (!patch.elevation_m.empty() && (!grid.has_elevation() || patch.elevation_m.size() != patch.traversability.size())) {
      throw ClientError("map '" + map_id + "': the patch carries elevation the map does not have, or of the wrong size");
    }
    if (patch.has_unknown() && patch.unknown.size() != patch.traversability.size()) {
      throw ClientError("map '" + map_id + "': the patch's unknown-cell layer has the wrong size");
    }
    const uint64_t base = it->second.version;
    version = base + 1;
    wire::MapUpdate sample = to_wire_patch(map_id, version, base, col, row, patch);
    if (!write_sample(map_writer, &sample)) throw ClientError("map '" + map_id + "' patch could not be written to DDS");
    write_patch(grid, col, row, patch);
    it->second.version = version;
    it->second.last_was_patch = true;
  }
  if (wait_for_ack) impl_->wait_acknowledged("map '" + map_id + "' patch version " + std::to_string(version));
  return version;
}

bool Client::wait_for_map_version(const std::string& map_id, uint64_t version, double timeout_s,
                                  std::string* rejection) const {
  std::unique_lock lock(impl_->mutex);
  const auto until = Clock::now() + seconds(timeout_s);
  while (true) {
    for (const auto& d : impl_->live_daemons_locked()) {
      for (const auto& m : d.maps) {
        if (m.id == map_id && m.version >= version) return true;
      }
      for (const auto& r : d.map_rejections) {
        if (r.map_id == map_id && r.version == version) {
          if (rejection != nullptr) *rejection = "daemon '" + d.name + "': " + r.reason;
          return false;
        }
      }
    }
    if (Clock::now() >= until) return false;
    impl_->daemons_cv.wait_until(lock, std::min(until, Clock::now() + std::chrono::milliseconds(50)));
  }
}

PlanHandle Client::plan(PlanRequest request, std::function<void(const Solution&)> on_solution,
                        std::function<void(const StatusUpdate&)> on_status) {
  impl_->ensure_planning_endpoints();
  const std::string daemon = impl_->pick_daemon();
  std::size_t live = 0;
  {
    std::lock_guard lock(impl_->mutex);
    live = impl_->live_daemons_locked().size();
    if (request.request_id.empty()) request.request_id = impl_->options.client_id + "-" + std::to_string(impl_->next_request++);
  }
  impl_->wait_for_matches(impl_->request_writer.load(), live, true);

  auto state = std::make_shared<PlanHandle::State>();
  state->request_id = request.request_id;
  state->daemon = daemon;
  state->on_solution = std::move(on_solution);
  state->on_status = std::move(on_status);
  state->answer_timeout = seconds(impl_->options.answer_timeout_s);
  state->liveness = impl_->liveness;
  state->outcome.final_status.request_id = request.request_id;
  Impl* impl = impl_.get();
  const std::string id = request.request_id;
  state->on_done = [impl, id] {
    std::lock_guard lock(impl->mutex);
    impl->requests.erase(id);
  };
  if (id.size() > kMaxIdLength || request.map_id.size() > kMaxIdLength || request.replaces.size() > kMaxIdLength) {
    throw ClientError("request id, map id and replaces must each have at most " + std::to_string(kMaxIdLength) + " characters");
  }
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->requests.count(id)) throw ClientError("request id '" + id + "' is still in use by this client");
    impl_->requests[id] = state;
  }
  state->sent = Clock::now();
  wire::PlanRequest sample = to_wire_request(request, impl_->options.client_id, daemon);
  if (!write_sample(impl_->request_writer.load(), &sample)) {
    std::lock_guard lock(impl_->mutex);
    impl_->requests.erase(id);
    throw ClientError("request " + id + " could not be written to DDS");
  }
  PlanHandle handle;
  handle.state_ = std::move(state);
  return handle;
}

void Client::cancel(const std::string& request_id) {
  impl_->ensure_planning_endpoints();
  wire::PlanCancel sample;
  sample.request_id(request_id);
  sample.client_id(impl_->options.client_id);
  if (!write_sample(impl_->cancel_writer, &sample)) throw ClientError("cancel of " + request_id + " could not be written to DDS");
}

}  // namespace bigha
