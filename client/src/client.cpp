#include "bigha/client/client.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <random>
#include <thread>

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
#include "bigha/wire/identity.hpp"
#include "bigha/wire/matched_peers.hpp"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/topics.hpp"
#include "bigha/wire/wire_topics.hpp"
#include "daemon_directory.hpp"
#include "plan_state.hpp"
#include "wire_messages.hpp"

namespace bigha {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using Info = dds::SampleInfo;
using namespace client_detail;

namespace {

std::string make_client_id() {
  static std::atomic<int> counter{0};
  char host[64] = {};
  gethostname(host, sizeof(host) - 1);
  return std::string(host) + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

// 128 random bits as 32 hex digits: other peers cannot guess this client's next request id.
std::string random_request_id() {
  static thread_local std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  for (int word = 0; word < 4; ++word) {
    uint32_t bits = device();
    for (int i = 0; i < 8; ++i, bits >>= 4) id += kHex[bits & 15];
  }
  return id;
}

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

// ---------------------------------------------------------------------------------------------
struct Client::Impl {
  ClientOptions options;
  int domain_id = 0;
  std::shared_ptr<wire::RefusalLog> refusals = std::make_shared<wire::RefusalLog>();
  std::shared_ptr<DaemonDirectory> daemons = std::make_shared<DaemonDirectory>();
  std::atomic<uint64_t> ignored{0};
  // Declared before the participant: destroyed after it, so no DDS thread calls a deleted listener.
  std::vector<std::unique_ptr<dds::DataReaderListener>> reader_listeners;
  wire::MatchingWriterListener request_listener;  // the daemons' request readers this client's writer matched
  std::unique_ptr<wire::MatchingWriterListener> map_listener;
  wire::TakeListener<wire::PlanStatus>* status_listener = nullptr;
  wire::TakeListener<wire::PlanSolution>* solution_listener = nullptr;

  wire::ParticipantPtr participant;
  std::string security_subject;  // secure mode: the subject of this participant's certificate
  std::string requester;         // "guid:<this participant>": what the daemons write into its answers
  std::string identity;          // how the daemons know it (plain: requester; secure: its subject)
  wire::WireTopics topics;
  dds::Publisher* publisher = nullptr;        // requests, cancels, maps (secure mode: this identity's partition)
  dds::Subscriber* subscriber = nullptr;      // answers (secure mode: this identity's partition)
  dds::Subscriber* pool_subscriber = nullptr; // daemon statuses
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

  mutable std::mutex mutex;
  std::map<std::string, std::shared_ptr<PlanHandle::State>> requests;

  // Maps this client published, kept to re-send the full map to late-joining daemons after patches.
  std::mutex maps_mutex;
  struct LocalMap {
    GridMap grid;
    uint32_t epoch = 1;
    uint64_t version = 0;
    bool last_was_patch = false;
    bool new_epoch = false;  // start_new_map_epoch() was called
  };
  std::map<std::string, LocalMap> local_maps;
  std::mutex republish_mutex;
  std::condition_variable republish_cv;
  bool republish_pending = false;
  bool stopping = false;
  std::thread republisher;

  // Why Fast DDS refused an endpoint; in secure mode almost always the permissions.
  std::string refusal(bool writer, dds::TopicDescription* topic) const {
    if (security_subject.empty()) {
      return std::string("cannot create a DDS ") + (writer ? "writer" : "reader") + " of " + topic->get_name();
    }
    return std::string("this participant is not permitted to ") + (writer ? "publish " : "subscribe to ") + topic->get_name() +
           " (DDS Security permissions of certificate '" + security_subject + "')";
  }

  template <class Sample>
  wire::TakeListener<Sample>* make_reader(dds::Subscriber* sub, dds::TopicDescription* topic, wire::TopicKind kind,
                                          std::function<void(Sample&&, const Info&)> fn, dds::DataReader** out = nullptr) {
    auto listener = std::make_unique<wire::TakeListener<Sample>>(std::move(fn), nullptr);
    dds::DataReader* r = sub->create_datareader(topic, wire::reader_qos(kind), listener.get());
    if (r == nullptr) throw ClientError(refusal(false, topic));
    if (out) *out = r;
    auto* raw = listener.get();
    reader_listeners.push_back(std::move(listener));
    return raw;
  }

  // `topic` restricted to the answers addressed to this participant (a DDS content filter).
  dds::ContentFilteredTopic* own_samples_of(dds::Topic* topic) {
    dds::ContentFilteredTopic* filtered = participant->create_contentfilteredtopic(
        topic->get_name() + "/mine", topic, wire::kClientFilterExpression, {requester}, wire::kClientFilterClass);
    if (filtered == nullptr) throw ClientError("cannot create a content filter on " + topic->get_name());
    return filtered;
  }

  dds::DataWriter* make_writer(dds::Topic* topic, wire::TopicKind kind, dds::DataWriterListener* listener = nullptr) {
    dds::DataWriter* w = publisher->create_datawriter(topic, wire::writer_qos(kind), listener,
                                                      listener ? dds::StatusMask::publication_matched() : dds::StatusMask::none());
    if (w == nullptr) throw ClientError(refusal(true, topic));
    return w;
  }

  // The request and cancel writers and the solution and status readers (secure mode: on the first
  // plan() or cancel()). Throws ClientError when they cannot be made, and on every later call.
  void ensure_planning_endpoints() {
    std::lock_guard lock(endpoints_mutex);
    if (request_writer.load() != nullptr) return;
    if (!planning_refused.empty()) throw ClientError(planning_refused);
    dds::DataWriter* requests_w = nullptr;
    try {
      // The request writer first: when the permissions do not let this participant plan, its
      // refusal is the one to report.
      requests_w = make_writer(topics.request, wire::TopicKind::kPlanRequest, &request_listener);
      cancel_writer = make_writer(topics.cancel, wire::TopicKind::kPlanCancel);
      solution_listener = make_reader<wire::PlanSolution>(
          subscriber, own_samples_of(topics.solution), wire::TopicKind::kPlanSolution,
          [this](wire::PlanSolution&& s, const Info& i) { on_solution(s, i); }, &solution_reader);
      status_listener = make_reader<wire::PlanStatus>(
          subscriber, own_samples_of(topics.status), wire::TopicKind::kPlanStatus,
          [this](wire::PlanStatus&& s, const Info& i) { on_status(s, i); }, &status_reader);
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
  dds::DataWriter* ensure_map_writer() {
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

  explicit Impl(ClientOptions opts) : options(std::move(opts)) {
    try {
      domain_id = options.domain_id >= 0 ? options.domain_id : wire::domain_id_from_env(0);
      wire::check_lease_s(options.lease_s, "ClientOptions::lease_s");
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
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(own.c_str());
    publisher = wire::create_publisher(participant, pub_qos);
    dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(own.c_str());
    subscriber = participant->create_subscriber(sub_qos);
    dds::SubscriberQos pool_qos = dds::SUBSCRIBER_QOS_DEFAULT;
    pool_qos.partition().push_back(wire::pool_partition(options.pool).c_str());
    pool_subscriber = security_subject.empty() ? subscriber : participant->create_subscriber(pool_qos);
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

  // The request an answer names, when it comes from the participant of the daemon asked.
  std::shared_ptr<PlanHandle::State> request_of(const std::string& id, const Info& info) {
    std::shared_ptr<PlanHandle::State> state;
    {
      std::lock_guard lock(mutex);
      auto it = requests.find(id);
      if (it != requests.end()) state = it->second;
    }
    if (state && state->daemon_participant == wire::participant_of(info.publication_handle)) return state;
    ignored.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }

  void on_solution(const wire::PlanSolution& s, const Info& info) {
    auto state = request_of(s.request_id().to_string(), info);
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

  void on_status(const wire::PlanStatus& s, const Info& info) {
    auto state = request_of(s.request_id().to_string(), info);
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

  void on_daemon_status(const wire::DaemonStatus& s, const Info& info) {
    daemons->heard(from_wire(s), wire::participant_of(info.publication_handle), s.status_period_s());
  }

  // A daemon is usable once its request reader matched this client's writer (what a request needs
  // to reach it) and this client's answer readers matched its writers. The daemon holds a request's
  // answers until its writers matched this client's readers; with both sides matched before the
  // request leaves, no answer is written before this client can take it (a reader not yet matched
  // drops it, and the writer's keep-last history may not keep it until the reader asks again).
  bool usable(const DaemonDirectory::Seen& d) const {
    return request_listener.peers.has(d.participant) && status_listener && status_listener->peers.has(d.participant) &&
           solution_listener && solution_listener->peers.has(d.participant);
  }

  std::vector<DaemonInfo> live_infos() const {
    std::vector<DaemonInfo> out;
    for (auto& d : daemons->live()) out.push_back(d.info);
    return out;
  }

  // Waits until a live daemon (the named one, if any) is there and, with `matched`, usable.
  std::vector<DaemonDirectory::Seen> wait_daemons(double timeout_s, const std::string& wanted, bool matched) const {
    const auto until = Clock::now() + seconds(timeout_s);
    while (true) {
      auto live = daemons->live();
      const bool ok = std::any_of(live.begin(), live.end(), [&](const DaemonDirectory::Seen& d) {
        return (wanted.empty() || d.info.name == wanted) && (!matched || usable(d));
      });
      if (ok || Clock::now() >= until) return live;
      daemons->wait_until(std::min(until, Clock::now() + std::chrono::milliseconds(20)));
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

  // The daemon to send a request to: the named one, or the least loaded of the pool, among those
  // whose request reader matched this client's writer.
  DaemonDirectory::Seen pick_daemon() {
    auto live = wait_daemons(options.discovery_timeout_s, options.daemon, true);
    std::vector<DaemonDirectory::Seen> candidates;
    for (auto& d : live) {
      if ((options.daemon.empty() || d.info.name == options.daemon) && usable(d)) candidates.push_back(std::move(d));
    }
    if (candidates.empty()) {
      const bool seen = std::any_of(live.begin(), live.end(), [&](const auto& d) { return options.daemon.empty() || d.info.name == options.daemon; });
      if (seen) {
        throw ClientError("daemon" + (options.daemon.empty() ? std::string("s of pool '") + options.pool + "'" : " '" + options.daemon + "'") +
                          " publish a status, but none has a request reader and answer writers that matched this client within " +
                          std::to_string(options.discovery_timeout_s) + " s (an impostor status, or a daemon still starting)");
      }
      throw ClientError(no_daemon_message(options.daemon));
    }
    auto load = [](const DaemonInfo& d) {
      return static_cast<double>(d.active_requests + d.queued_requests) / std::max<uint32_t>(d.slots, 1);
    };
    return *std::min_element(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) {
      return load(a.info) != load(b.info) ? load(a.info) < load(b.info) : a.info.name < b.info.name;
    });
  }

  // A reliable volatile writer delivers only to readers it matched when it writes: wait (bounded)
  // until `writer`'s peers include every live daemon, or the one given.
  void wait_for_writer_match(const wire::MatchedPeers& peers, const std::vector<wire::GuidPrefix>& participants) const {
    const auto until = Clock::now() + seconds(options.discovery_timeout_s);
    for (const auto& p : participants) peers.wait_for(p, until);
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
  // that version ignore it, one that holds none takes it).
  void republish_loop() {
    std::unique_lock lock(republish_mutex);
    while (true) {
      republish_cv.wait(lock, [&] { return stopping || republish_pending; });
      if (stopping) return;
      republish_pending = false;
      lock.unlock();
      {
        std::lock_guard maps_lock(maps_mutex);
        for (auto& [id, m] : local_maps) {
          if (!m.last_was_patch) continue;
          wire::MapUpdate u = to_wire_full_map(id, m.epoch, m.version, m.grid);
          write_sample(map_writer, &u);
          m.last_was_patch = false;
        }
      }
      lock.lock();
    }
  }

  // What the daemons report of `map_id`: the highest (epoch, version) a daemon holds for its owner.
  struct Reported {
    bool held = false;
    uint32_t epoch = 0;
    uint64_t version = 0;
    std::string owner;
  };
  Reported reported(const std::string& map_id) const {
    Reported r;
    for (const auto& d : daemons->live()) {
      for (const auto& m : d.info.maps) {
        if (m.id != map_id) continue;
        if (!r.held || m.epoch > r.epoch || (m.epoch == r.epoch && m.version > r.version)) r = {true, m.epoch, m.version, m.owner};
      }
    }
    return r;
  }

  void wait_acknowledged(const std::string& what) {
    const eprosima::fastrtps::Duration_t timeout(std::max(1.0, options.discovery_timeout_s));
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
const std::string& Client::identity() const { return impl_->identity; }
const std::string& Client::security_subject() const { return impl_->security_subject; }
uint64_t Client::ignored_answers() const { return impl_->ignored.load(); }
uint64_t Client::contested_daemon_names() const { return impl_->daemons->contested(); }

std::vector<DaemonInfo> Client::daemons(double timeout_s) const {
  impl_->wait_daemons(timeout_s, "", false);
  return impl_->live_infos();
}

void Client::start_new_map_epoch(const std::string& map_id) {
  std::lock_guard lock(impl_->maps_mutex);
  impl_->local_maps[map_id].new_epoch = true;
}

uint64_t Client::publish_map(const std::string& map_id, const GridMap& map, uint64_t version, bool wait_for_ack) {
  try {
    map.validate();
  } catch (const std::invalid_argument& e) {
    throw ClientError("map '" + map_id + "': " + e.what());
  }
  if (map_id.empty() || map_id.size() > BIGHA_MAX_ID_LENGTH) {
    throw ClientError("map id '" + map_id + "' must have 1 to " + std::to_string(BIGHA_MAX_ID_LENGTH) + " characters");
  }
  if (static_cast<uint64_t>(map.width) * static_cast<uint64_t>(map.height) > BIGHA_MAX_MAP_CELLS) {
    throw ClientError("map '" + map_id + "': " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                      " cells is more than a map update carries (" + std::to_string(BIGHA_MAX_MAP_CELLS) + ")");
  }
  dds::DataWriter* map_writer = impl_->ensure_map_writer();
  if (wait_for_ack) {
    auto live = impl_->wait_daemons(impl_->options.discovery_timeout_s, impl_->options.daemon, false);
    if (live.empty()) throw ClientError(impl_->no_daemon_message(impl_->options.daemon));
    std::vector<wire::GuidPrefix> participants;
    const uint64_t cells = static_cast<uint64_t>(map.width) * static_cast<uint64_t>(map.height);
    for (const auto& d : live) {
      participants.push_back(d.participant);
      if (d.info.max_map_cells != 0 && cells > d.info.max_map_cells) {
        throw ClientError("map '" + map_id + "': " + std::to_string(map.width) + " x " + std::to_string(map.height) + " = " +
                          std::to_string(cells) + " cells, more than daemon '" + d.info.name + "' takes (its limits.max_map_cells = " +
                          std::to_string(d.info.max_map_cells) + ")");
      }
    }
    impl_->wait_for_writer_match(impl_->map_listener->peers, participants);
  }
  const Impl::Reported held = impl_->reported(map_id);
  if (held.held && !held.owner.empty() && held.owner != impl_->identity) {
    throw ClientError("map '" + map_id + "' belongs to " + held.owner + (held.owner == "builtin" ? " (a built-in map, read-only)" : "") +
                      "; publish it under another id");
  }
  wire::MapUpdate sample;
  {
    std::lock_guard lock(impl_->maps_mutex);
    auto [it, fresh] = impl_->local_maps.try_emplace(map_id);
    Impl::LocalMap& local = it->second;
    if (fresh && held.held && held.owner == impl_->identity) {
      // A map this identity published before (secure mode: another process with its certificate).
      local.epoch = held.epoch;
      local.version = held.version;
    } else if (fresh || local.new_epoch) {
      // A new epoch numbers afresh; daemons holding an older epoch of it take it as such.
      local.epoch = std::max(held.held ? held.epoch + 1 : 1u, local.new_epoch ? local.epoch + 1 : 1u);
      local.version = 0;
    }
    local.new_epoch = false;
    if (version == 0) version = local.version + 1;
    if (local.version > 0 && version <= local.version) {
      throw ClientError("map '" + map_id + "': version " + std::to_string(version) + " is not after version " +
                        std::to_string(local.version) + " of epoch " + std::to_string(local.epoch) +
                        ": versions only advance (start_new_map_epoch() renumbers)");
    }
    sample = to_wire_full_map(map_id, local.epoch, version, map);
    if (!write_sample(map_writer, &sample)) throw ClientError("map '" + map_id + "' could not be written to DDS");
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
    if (it == impl_->local_maps.end() || it->second.version == 0) {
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
    wire::MapUpdate sample = to_wire_patch(map_id, it->second.epoch, version, base, col, row, patch);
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
  std::optional<uint32_t> epoch;
  {
    std::lock_guard lock(impl_->maps_mutex);
    auto it = impl_->local_maps.find(map_id);
    if (it != impl_->local_maps.end() && it->second.version > 0) epoch = it->second.epoch;
  }
  const auto until = Clock::now() + seconds(timeout_s);
  while (true) {
    for (const auto& d : impl_->daemons->live()) {
      for (const auto& m : d.info.maps) {
        // Versions of an epoch advance one by one: a later one means this one was applied.
        if (m.id == map_id && (!epoch || (m.owner == impl_->identity && m.epoch == *epoch)) && m.version >= version) return true;
      }
      for (const auto& r : d.info.map_rejections) {
        if (r.map_id == map_id && r.version == version && (!epoch || (r.publisher == impl_->identity && r.epoch == *epoch))) {
          if (rejection != nullptr) *rejection = "daemon '" + d.info.name + "': " + r.reason;
          return false;
        }
      }
    }
    if (Clock::now() >= until) return false;
    impl_->daemons->wait_until(std::min(until, Clock::now() + std::chrono::milliseconds(50)));
  }
}

PlanHandle Client::plan(PlanRequest request, std::function<void(const Solution&)> on_solution,
                        std::function<void(const StatusUpdate&)> on_status) {
  impl_->ensure_planning_endpoints();
  if (request.request_id.empty()) request.request_id = random_request_id();
  const std::string id = request.request_id;
  if (id.size() > BIGHA_MAX_ID_LENGTH || request.map_id.size() > BIGHA_MAX_ID_LENGTH ||
      request.replaces.size() > BIGHA_MAX_ID_LENGTH || request.problem.model.size() > BIGHA_MAX_MODEL_LENGTH) {
    throw ClientError("request id, map id and replaces must each have at most " + std::to_string(BIGHA_MAX_ID_LENGTH) +
                      " characters, the model at most " + std::to_string(BIGHA_MAX_MODEL_LENGTH));
  }
  if (const std::string field = option_the_wire_cannot_carry(request); !field.empty()) {
    throw ClientError("the daemon cannot take " + field + ": plan in-process (bigha::plan) for it");
  }
  const DaemonDirectory::Seen daemon = impl_->pick_daemon();
  auto state = std::make_shared<PlanHandle::State>();
  state->request_id = id;
  state->daemon = daemon.info.name;
  state->daemon_participant = daemon.participant;
  state->on_solution = std::move(on_solution);
  state->on_status = std::move(on_status);
  state->answer_timeout = seconds(impl_->options.answer_timeout_s);
  state->daemons = impl_->daemons;
  state->outcome.final_status.request_id = id;
  Impl* impl = impl_.get();
  state->on_done = [impl, id] {
    std::lock_guard lock(impl->mutex);
    impl->requests.erase(id);
  };
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->requests.count(id)) throw ClientError("request id '" + id + "' is still in use by this client");
    impl_->requests[id] = state;
  }
  // The daemon holds its answers until its writers matched this client's readers (docs/WIRE.md);
  // the request itself needs this client's writer to have matched the daemon's reader.
  impl_->wait_for_writer_match(impl_->request_listener.peers, {daemon.participant});
  state->sent = Clock::now();
  wire::PlanRequest sample = to_wire_request(request, daemon.info.name);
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
  if (!write_sample(impl_->cancel_writer, &sample)) throw ClientError("cancel of " + request_id + " could not be written to DDS");
}

}  // namespace bigha
