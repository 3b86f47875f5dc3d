// bigha-soak: one bighad, N replanning clients, a map publisher with moving obstacles, random
// cancels and invalid requests of every kind the validator knows; checks the request lifecycle end
// to end and the daemon's memory, and prints the figures. See --help.
//
// Ground truth comes from a monitor participant of its own that reads every bigha/plan_status and
// bigha/plan_solution sample of the pool, independently of the client library's bookkeeping.
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "bigha/cli_support/app.hpp"
#include "bigha/client/client.hpp"
#include "bigha/core/collision.hpp"
#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/topics.hpp"
#include "child_daemon.hpp"
#include "../../client/src/wire_messages.hpp"

#ifndef BIGHA_BIGHAD_PATH
#define BIGHA_BIGHAD_PATH "bighad"
#endif

namespace {

namespace dds = eprosima::fastdds::dds;
using namespace bigha;
using Clock = std::chrono::steady_clock;

const char* kFooter =
    "Prints the figures and a last line\n"
    "  soak: requests=N terminal=N lost=0 duplicated=0 late_solutions=0 crashes=0 rss_growth_pct=X "
    "p99_first_solution_ms=Y\n"
    "Exit status: 0 every check passed, 1 a check failed, 2 usage.";
const char* kZeroLine =
    "soak: requests=0 terminal=0 lost=0 duplicated=0 late_solutions=0 crashes=0 rss_growth_pct=0 p99_first_solution_ms=0\n";

struct Options {
  double duration_s = 30;
  int clients = 8;
  std::string bighad = BIGHA_BIGHAD_PATH;
  int domain_id = -1;
  uint64_t seed = 1;
  double warmup_s = -1;
  int slots = 2;
  int queue_bound = 16;
  bool keep_log = false;
  double max_rss_growth_pct = 5.0;
};

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// ---------------------------------------------------------------------------------------------
// The daemon under test: a child process (tests/support/child_daemon.hpp) on this configuration.
std::string daemon_config(const Options& o) {
  std::ostringstream c;
  c << "name: \"soak\" pool: \"default\" slots: " << o.slots << " queue_bound: " << o.queue_bound << "\n"
    << "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 1000000 "
       "max_deadline_ms: 10000 max_id_length: 128 }\n"
    << "defaults { max_expansions_per_direction: 20000 deadline_ms: 500 }\n"
    << "status_period_s: 0.5 log_level: \"info\"\n";
  return c.str();
}

// ---------------------------------------------------------------------------------------------
// The map: the generated city plus one moving obstacle (a 1 m block) that slides along a street.
// Version v of the map is the base with the block at the position recorded for v.
struct MovingMap {
  GridMap base;
  CityLayout layout;
  int strip_col0 = 0, strip_row0 = 0, strip_w = 0, strip_h = 0;  // the patched window
  int block = 10;                                                 // cells

  explicit MovingMap(uint64_t seed) : base(generate_city_map(seed)), layout(city_layout(seed)) {
    // A horizontal street in the east half; the strip spans 16 m of it.
    const CellSpan street = layout.street_rows[layout.street_rows.size() / 2];
    strip_row0 = street.begin;
    strip_h = street.size();
    strip_col0 = std::min(base.width - 1, layout.wall_cols.end + 20);
    strip_w = std::min(160, base.width - strip_col0);
    block = std::min(block, strip_h);
  }
  int positions() const { return std::max(1, 2 * (strip_w - block)); }
  int block_col(int pos) const {  // back and forth
    const int span = strip_w - block;
    const int p = pos % positions();
    return strip_col0 + (p <= span ? p : 2 * span - p);
  }
  int block_row() const { return strip_row0 + (strip_h - block) / 2; }
  GridMap full(int pos) const {
    GridMap g = base;
    const int c0 = block_col(pos), r0 = block_row();
    for (int r = r0; r < r0 + block; ++r) {
      for (int c = c0; c < c0 + block; ++c) g.traversability[g.index(c, r)] = 0;
    }
    return g;
  }
  GridMap patch(int pos) const {
    const GridMap g = full(pos);
    GridMap p;
    p.width = strip_w;
    p.height = strip_h;
    p.resolution_m = g.resolution_m;
    p.traversability.resize(static_cast<std::size_t>(strip_w) * strip_h);
    for (int r = 0; r < strip_h; ++r) {
      for (int c = 0; c < strip_w; ++c) p.traversability[static_cast<std::size_t>(r) * strip_w + c] = g.traversability[g.index(strip_col0 + c, strip_row0 + r)];
    }
    return p;
  }
  // Is the cell (col, row) within `margin` cells of the strip?
  bool near_strip(int col, int row, int margin) const {
    return col >= strip_col0 - margin && col < strip_col0 + strip_w + margin && row >= strip_row0 - margin &&
           row < strip_row0 + strip_h + margin;
  }
};

// Map versions the publisher sent (version -> obstacle position), and snapshots built on demand.
class VersionStore {
 public:
  explicit VersionStore(const MovingMap& m) : map_(m) {}
  void record(uint64_t version, int pos) {
    std::lock_guard lock(mutex_);
    positions_[version] = pos;
    while (positions_.size() > 4096) positions_.erase(positions_.begin());
  }
  // Null if the version was never published (or is too old to be remembered).
  MapSnapshotPtr snapshot(uint64_t version) {
    int pos = 0;
    {
      std::lock_guard lock(mutex_);
      auto it = positions_.find(version);
      if (it == positions_.end()) return nullptr;
      pos = it->second;
      auto c = cache_.find(pos);
      if (c != cache_.end()) return c->second;
    }
    MapSnapshotPtr s = MapSnapshot::build(map_.full(pos), "soak", version);
    std::lock_guard lock(mutex_);
    if (cache_.size() > 64) cache_.clear();
    cache_[pos] = s;
    return s;
  }
  std::size_t count() const {
    std::lock_guard lock(mutex_);
    return positions_.size();
  }

 private:
  const MovingMap& map_;
  mutable std::mutex mutex_;
  std::map<uint64_t, int> positions_;
  std::map<int, MapSnapshotPtr> cache_;  // by obstacle position: the grid only depends on it
};

// ---------------------------------------------------------------------------------------------
// What the soak knows about every request it sent.
struct Track {
  std::string client;
  Clock::time_point sent;
  bool invalid = false;
  wire::ErrorCode expected_code = wire::ERROR_NONE;  // invalid requests: the code the validator must give
  std::string kind;                                  // invalid requests: which check
  int terminal_count = 0;
  wire::StatusKind terminal = wire::ACCEPTED;
  wire::ErrorCode code = wire::ERROR_NONE;
  std::string message;
  uint32_t final_solutions = 0;
  uint64_t expansions = 0;
  double accepted_ms = -1, first_solution_ms = -1;
  std::vector<uint32_t> solution_sequences;
  bool status_after_terminal = false;
  bool client_timed_out = false;
  PlanProblem problem;  // what was asked: the validator checks every solution against it
};

class Tracker {
 public:
  void sent(const std::string& id, Track t) {
    std::lock_guard lock(mutex_);
    tracks_[id] = std::move(t);
  }
  void unsent(const std::string& id) {
    std::lock_guard lock(mutex_);
    tracks_.erase(id);
  }
  void on_status(const wire::PlanStatus& s, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    auto it = tracks_.find(s.request_id().to_string());
    if (it == tracks_.end()) {
      ++unknown_;
      return;
    }
    Track& t = it->second;
    const bool terminal = s.status() != wire::ACCEPTED && s.status() != wire::EXECUTING;
    if (t.terminal_count > 0) t.status_after_terminal = true;
    if (s.status() == wire::ACCEPTED && t.accepted_ms < 0) t.accepted_ms = ms_between(t.sent, now);
    if (terminal) {
      if (++t.terminal_count == 1) {
        t.terminal = s.status();
        t.code = s.error_code();
        t.message = s.message();
        t.final_solutions = s.statistics().solutions();
        t.expansions = s.statistics().expansions_forward() + s.statistics().expansions_backward();
        if (s.status() == wire::REJECTED && t.accepted_ms < 0) t.accepted_ms = ms_between(t.sent, now);
      }
    }
  }
  void on_solution(const wire::PlanSolution& s, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    auto it = tracks_.find(s.request_id().to_string());
    if (it == tracks_.end()) {
      ++unknown_;
      return;
    }
    Track& t = it->second;
    if (t.first_solution_ms < 0) t.first_solution_ms = ms_between(t.sent, now);
    t.solution_sequences.push_back(s.sequence_number());
  }
  void client_timed_out(const std::string& id) {
    std::lock_guard lock(mutex_);
    auto it = tracks_.find(id);
    if (it != tracks_.end()) it->second.client_timed_out = true;
  }
  std::optional<PlanProblem> problem_of(const std::string& id) const {
    std::lock_guard lock(mutex_);
    const auto it = tracks_.find(id);
    if (it == tracks_.end()) return std::nullopt;
    return it->second.problem;
  }
  std::size_t pending() const {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const auto& [id, t] : tracks_) n += t.terminal_count == 0;
    return n;
  }
  std::map<std::string, Track> snapshot() const {
    std::lock_guard lock(mutex_);
    return tracks_;
  }
  uint64_t unknown() const {
    std::lock_guard lock(mutex_);
    return unknown_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Track> tracks_;
  uint64_t unknown_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Checks every solution's path against the map version it reports, off the DDS threads: the whole
// validator (validate_solution: exact start, goal region, every step reproduced, exact collision
// checks, limits, cost) on what the wire carried.
class PathChecker {
 public:
  explicit PathChecker(VersionStore& versions) : versions_(versions), thread_([this] { loop(); }) {}
  ~PathChecker() { stop(); }
  void submit(uint64_t version, PlanSolutionEvent path, PlanProblem problem, std::string request_id) {
    {
      std::lock_guard lock(mutex_);
      if (queue_.size() > 20000) {
        ++skipped_;
        return;
      }
      queue_.push_back({version, std::move(path), std::move(problem), std::move(request_id), Clock::now()});
    }
    cv_.notify_one();
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  uint64_t checked() const { return checked_; }
  uint64_t invalid() const { return invalid_; }
  uint64_t unknown_version() const { return unknown_version_; }
  uint64_t skipped() const { return skipped_; }
  std::vector<std::string> examples() const {
    std::lock_guard lock(mutex_);
    return examples_;
  }

 private:
  struct Job {
    uint64_t version;
    PlanSolutionEvent path;
    PlanProblem problem;
    std::string request_id;
    Clock::time_point queued;
  };
  void loop() {
    std::unique_lock lock(mutex_);
    while (true) {
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      Job job = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      check(job);
      lock.lock();
    }
  }
  void check(Job& job) {
    MapSnapshotPtr map = versions_.snapshot(job.version);
    for (int retry = 0; !map && retry < 50; ++retry) {  // the publisher records a version just after sending it
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      map = versions_.snapshot(job.version);
    }
    if (!map) {
      ++unknown_version_;
      note("request " + job.request_id + ": solution on map version " + std::to_string(job.version) + " never published");
      return;
    }
    if (const std::string err = validate_solution(map, job.problem, job.path); !err.empty()) {
      ++invalid_;
      note("request " + job.request_id + " on map version " + std::to_string(job.version) + ": " + err);
      return;
    }
    ++checked_;
  }
  void note(std::string text) {
    std::lock_guard lock(mutex_);
    if (examples_.size() < 5) examples_.push_back(std::move(text));
  }

  VersionStore& versions_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::atomic<uint64_t> checked_{0}, invalid_{0}, unknown_version_{0}, skipped_{0};
  std::vector<std::string> examples_;
  std::thread thread_;
};

// ---------------------------------------------------------------------------------------------
// The monitor: a participant of its own reading every status and solution of the pool.
template <class Sample>
class TakeAll : public dds::DataReaderListener {
 public:
  explicit TakeAll(std::function<void(const Sample&)> fn) : fn_(std::move(fn)) {}
  void on_data_available(dds::DataReader* reader) override {
    Sample sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) fn_(sample);
    }
  }

 private:
  std::function<void(const Sample&)> fn_;
};

class Monitor {
 public:
  Monitor(int domain, Tracker& tracker, PathChecker& checker) : tracker_(tracker), checker_(checker) {
    wire::ParticipantConfig pc;
    pc.domain_id = domain;
    pc.name = "bigha-soak/monitor";
    participant_ = wire::create_participant(pc);
    dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
    sq.partition().push_back(wire::pool_partition(wire::kDefaultPool).c_str());
    subscriber_ = participant_->create_subscriber(sq);
    status_listener_ = std::make_unique<TakeAll<wire::PlanStatus>>(
        [this](const wire::PlanStatus& s) { tracker_.on_status(s, Clock::now()); });
    solution_listener_ = std::make_unique<TakeAll<wire::PlanSolution>>([this](const wire::PlanSolution& s) {
      tracker_.on_solution(s, Clock::now());
      if (auto problem = tracker_.problem_of(s.request_id().to_string())) {
        checker_.submit(s.map_version(), as_plan_event(client_detail::from_wire(s)), std::move(*problem),
                        s.request_id().to_string());
      }
    });
    daemon_listener_ = std::make_unique<TakeAll<wire::DaemonStatus>>([this](const wire::DaemonStatus& s) {
      std::lock_guard lock(daemon_mutex_);
      // expansions_per_s covers the last status period: the sum over periods is the daemon's total.
      if (counting_) expansions_ += s.expansions_per_s() * s.status_period_s();
    });
    daemon_reader_ =
        make<wire::DaemonStatusPubSubType>(wire::kDaemonStatusTopic, wire::TopicKind::kDaemonStatus, daemon_listener_.get());
    status_reader_ = make<wire::PlanStatusPubSubType>(wire::kPlanStatusTopic, wire::TopicKind::kPlanStatus, status_listener_.get());
    solution_reader_ =
        make<wire::PlanSolutionPubSubType>(wire::kPlanSolutionTopic, wire::TopicKind::kPlanSolution, solution_listener_.get());
  }
  ~Monitor() { stop(); }
  void stop() {
    if (!participant_) return;
    status_reader_->set_listener(nullptr);
    solution_reader_->set_listener(nullptr);
    daemon_reader_->set_listener(nullptr);
    participant_.reset();
  }
  // Counts the daemon's expansions between start_counting() and stop_counting().
  void start_counting() {
    std::lock_guard lock(daemon_mutex_);
    counting_ = true;
    expansions_ = 0;
  }
  double stop_counting() {
    std::lock_guard lock(daemon_mutex_);
    counting_ = false;
    return expansions_;
  }
  // Waits until the monitor's readers matched the daemon's writers.
  bool wait_matched(double timeout_s) const {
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

 private:
  template <class PubSubType>
  dds::DataReader* make(const char* name, wire::TopicKind kind, dds::DataReaderListener* listener) {
    dds::TypeSupport type(new PubSubType());
    type.register_type(participant_.get());
    dds::Topic* topic = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error(std::string("cannot create topic ") + name);
    dds::DataReader* r = subscriber_->create_datareader(topic, wire::reader_qos(kind), listener);
    if (r == nullptr) throw std::runtime_error(std::string("cannot create a reader of ") + name);
    return r;
  }

  Tracker& tracker_;
  PathChecker& checker_;
  wire::ParticipantPtr participant_;
  dds::Subscriber* subscriber_ = nullptr;
  std::unique_ptr<TakeAll<wire::PlanStatus>> status_listener_;
  std::unique_ptr<TakeAll<wire::PlanSolution>> solution_listener_;
  std::unique_ptr<TakeAll<wire::DaemonStatus>> daemon_listener_;
  std::mutex daemon_mutex_;
  bool counting_ = false;
  double expansions_ = 0;
  dds::DataReader* daemon_reader_ = nullptr;
  dds::DataReader* status_reader_ = nullptr;
  dds::DataReader* solution_reader_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// Requests.
struct Pose {
  double x, y, theta;
};

// Street intersections free for the default car on the base map and away from the moving obstacle.
std::vector<Pose> sample_poses(const MovingMap& m) {
  const MapSnapshotPtr snap = MapSnapshot::build(m.base, "base", 0);
  const FastCollisionChecker checker(snap, Footprint{});
  std::vector<Pose> out;
  for (const auto& c : m.layout.street_cols) {
    for (const auto& r : m.layout.street_rows) {
      const int col = (c.begin + c.end) / 2, row = (r.begin + r.end) / 2;
      if (m.near_strip(col, row, 40)) continue;
      for (double theta : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
        const double x = m.base.x_of(col), y = m.base.y_of(row);
        if (checker.is_free(x, y, theta)) out.push_back({x, y, theta});
      }
    }
  }
  return out;
}

// A cell inside a building, for start/goal-in-collision requests.
Pose building_pose(const MovingMap& m) {
  const CellRect& b = m.layout.buildings.front();
  return {m.base.x_of((b.col0 + b.col1) / 2), m.base.y_of((b.row0 + b.row1) / 2), 0.0};
}

// The invalid requests, one per check of the validator, with the code it must answer.
struct InvalidKind {
  const char* name;
  wire::ErrorCode code;
  std::function<void(PlanRequest&)> spoil;
};

std::vector<InvalidKind> invalid_kinds(const MovingMap& m) {
  const Pose inside = building_pose(m);
  const double nan = std::nan("");
  return {
      {"start_outside_map", wire::START_OUTSIDE_MAP, [](PlanRequest& r) { r.problem.start[0] = -1000; }},
      {"goal_outside_map", wire::GOAL_OUTSIDE_MAP, [](PlanRequest& r) { r.problem.goal[1] = 1e6; }},
      {"start_in_collision", wire::START_IN_COLLISION,
       [inside](PlanRequest& r) { r.problem.start = {inside.x, inside.y, inside.theta}; }},
      {"goal_in_collision", wire::GOAL_IN_COLLISION,
       [inside](PlanRequest& r) { r.problem.goal = {inside.x, inside.y, inside.theta}; }},
      {"unknown_map", wire::UNKNOWN_MAP, [](PlanRequest& r) { r.map_id = "no-such-map"; }},
      {"stale_map", wire::STALE_MAP, [](PlanRequest& r) { r.min_map_version = 1000000000000ull; }},
      {"unknown_model", wire::UNKNOWN_MODEL, [](PlanRequest& r) { r.problem.model = "unicycle"; }},
      {"nan_start", wire::INVALID_STATE, [nan](PlanRequest& r) { r.problem.start[2] = nan; }},
      {"infinite_goal", wire::INVALID_STATE, [](PlanRequest& r) { r.problem.goal[0] = INFINITY; }},
      {"state_size", wire::INVALID_STATE, [](PlanRequest& r) { r.problem.start.push_back(1.0); }},
      {"tolerance", wire::INVALID_TOLERANCE, [](PlanRequest& r) { r.problem.tolerance.along_track_m = -1; }},
      {"footprint", wire::INVALID_FOOTPRINT, [](PlanRequest& r) { r.problem.footprint = Footprint{500, 2}; }},
      {"hysteresis", wire::INVALID_OPTION, [](PlanRequest& r) { r.options.hysteresis = -7; }},
      {"lcr_size", wire::INVALID_OPTION, [](PlanRequest& r) { r.options.lcr = {0.1, 0.1}; }},
      {"lcr_value", wire::INVALID_OPTION, [](PlanRequest& r) { r.options.lcr = {0.1, -0.1, 0.1}; }},
      {"expansions_over_limit", wire::INVALID_REQUEST,
       [](PlanRequest& r) { r.options.max_expansions_per_direction = 2000000; }},
      {"deadline_over_limit", wire::INVALID_REQUEST, [](PlanRequest& r) { r.options.deadline_ms = 1e9; }},
      {"negative_deadline", wire::INVALID_REQUEST, [](PlanRequest& r) { r.options.deadline_ms = -5; }},
      {"replaces_itself", wire::INVALID_REQUEST, [](PlanRequest& r) { r.replaces = r.request_id; }},
      {"empty_map_id", wire::INVALID_REQUEST, [](PlanRequest& r) { r.map_id.clear(); }},
  };
}

struct Shared {
  const Options& options;
  const MovingMap& map;
  const std::vector<Pose>& poses;
  const std::vector<InvalidKind>& invalid;
  Tracker& tracker;
  int domain;
  Clock::time_point end;
  std::atomic<uint64_t> sent{0}, cancels{0}, invalid_sent{0}, client_errors{0};
  std::atomic<int> clients_ready{0};
};

void client_loop(Shared& sh, int index) {
  std::mt19937_64 rng(sh.options.seed * 7919 + static_cast<uint64_t>(index));
  std::uniform_real_distribution<double> unit(0, 1);
  ClientOptions o;
  o.domain_id = sh.domain;
  o.client_id = "soak-c" + std::to_string(index);
  o.discovery_timeout_s = 20;
  o.answer_timeout_s = 10;
  Client client(o);
  if (client.daemons(20).empty()) {
    std::fprintf(stderr, "client %d: no daemon\n", index);
    ++sh.client_errors;
    return;
  }
  ++sh.clients_ready;
  std::deque<PlanHandle> open;
  std::string previous;  // the last valid request, replaced by the next one
  uint64_t n = 0;
  auto next = Clock::now();
  auto reap = [&](std::chrono::milliseconds wait) {
    for (auto it = open.begin(); it != open.end();) {
      const PlanOutcome* out = it->wait_for(wait);
      if (out == nullptr) {
        ++it;
        continue;
      }
      if (out->final_status.status == RequestStatus::kTimedOut) sh.tracker.client_timed_out(it->request_id());
      if (it->request_id() == previous) previous.clear();
      it = open.erase(it);
    }
  };
  while (Clock::now() < sh.end) {
    next += std::chrono::microseconds(static_cast<int64_t>(1e6 / (10 + 15 * unit(rng))));  // 10-25 Hz
    reap(std::chrono::milliseconds(0));
    const double roll = unit(rng);
    if (roll < 0.05 && !previous.empty()) {
      client.cancel(previous);
      ++sh.cancels;
    } else {
      const std::size_t a = static_cast<std::size_t>(unit(rng) * static_cast<double>(sh.poses.size())) % sh.poses.size();
      std::size_t b = static_cast<std::size_t>(unit(rng) * static_cast<double>(sh.poses.size())) % sh.poses.size();
      if (b == a) b = (a + 1) % sh.poses.size();
      PlanRequest r;
      r.request_id = o.client_id + "-" + std::to_string(n++);
      r.map_id = "soak";
      r.problem.model = "kinematic_car";
      r.problem.start = {sh.poses[a].x, sh.poses[a].y, sh.poses[a].theta};
      r.problem.goal = {sh.poses[b].x, sh.poses[b].y, sh.poses[b].theta};
      r.options.max_expansions_per_direction = 20000;
      r.options.deadline_ms = 300;
      Track t;
      t.client = o.client_id;
      const bool invalid = roll >= 0.05 && roll < 0.15;
      if (invalid) {
        const InvalidKind& k = sh.invalid[(static_cast<std::size_t>(index) + n) % sh.invalid.size()];
        k.spoil(r);
        t.invalid = true;
        t.expected_code = k.code;
        t.kind = k.name;
        ++sh.invalid_sent;
      } else {
        r.replaces = previous;
      }
      t.sent = Clock::now();
      t.problem = r.problem;
      const std::string id = r.request_id;
      sh.tracker.sent(id, t);
      try {
        open.push_back(client.plan(std::move(r)));
        ++sh.sent;
        if (!invalid) previous = id;
      } catch (const ClientError& e) {
        sh.tracker.unsent(id);
        ++sh.client_errors;
        std::fprintf(stderr, "client %d: %s\n", index, e.what());
      }
    }
    std::this_thread::sleep_until(next);
  }
  // Drain: every request must end (the client's own time-out is answer_timeout_s).
  const auto until = Clock::now() + std::chrono::seconds(15);
  while (!open.empty() && Clock::now() < until) reap(std::chrono::milliseconds(20));
}

void publisher_loop(Shared& sh, VersionStore& versions, std::atomic<bool>& stop, std::atomic<uint64_t>& published,
                    std::atomic<uint64_t>& publish_errors) {
  ClientOptions o;
  o.domain_id = sh.domain;
  o.client_id = "soak-map-publisher";
  Client publisher(o);
  int pos = 0;
  uint64_t v = 0;
  try {
    v = publisher.publish_map("soak", sh.map.full(pos), 1, /*wait_for_ack=*/true);
    versions.record(v, pos);
    ++published;
  } catch (const ClientError& e) {
    std::fprintf(stderr, "map publisher: %s\n", e.what());
    ++publish_errors;
    return;
  }
  auto next = Clock::now();
  int tick = 0;
  while (!stop) {
    next += std::chrono::milliseconds(100);  // patches at 10 Hz, a full map every 10th tick (1 Hz)
    ++pos;
    try {
      if (++tick % 10 == 0) {
        // Record first: a solution on this version may come back before publish_map returns.
        versions.record(v + 1, pos);
        v = publisher.publish_map("soak", sh.map.full(pos), v + 1, /*wait_for_ack=*/false);
      } else {
        versions.record(v + 1, pos);
        v = publisher.publish_patch("soak", sh.map.strip_col0, sh.map.strip_row0, sh.map.patch(pos));
      }
      ++published;
    } catch (const ClientError& e) {
      ++publish_errors;
      std::fprintf(stderr, "map publisher: %s\n", e.what());
    }
    std::this_thread::sleep_until(next);
  }
}

const char* status_text(wire::StatusKind s) {
  switch (s) {
    case wire::ACCEPTED: return "ACCEPTED";
    case wire::EXECUTING: return "EXECUTING";
    case wire::SUCCEEDED: return "SUCCEEDED";
    case wire::CANCELED: return "CANCELED";
    case wire::ABORTED: return "ABORTED";
    case wire::REJECTED: return "REJECTED";
  }
  return "?";
}

int run(const Options& o) {
  const int domain = o.domain_id >= 0 ? o.domain_id : wire::domain_id_from_env(190);
  if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
  }
  const MovingMap map(o.seed);
  const std::vector<Pose> poses = sample_poses(map);
  if (poses.size() < 4) throw std::runtime_error("too few free poses on the soak map");
  const std::vector<InvalidKind> invalid = invalid_kinds(map);

  Tracker tracker;
  VersionStore versions(map);
  PathChecker checker(versions);
  support::ChildDaemon daemon(o.bighad, daemon_config(o), domain, "bigha_soak");
  std::printf("soak: bighad pid %d on DDS domain %d, %d clients, %.0f s, %zu start/goal poses, %zu invalid kinds\n",
              daemon.pid(), domain, o.clients, o.duration_s, poses.size(), invalid.size());
  Monitor monitor(domain, tracker, checker);

  Shared sh{o, map, poses, invalid, tracker, domain, {}, {}, {}, {}, {}, {}};
  std::atomic<bool> stop_publisher{false};
  std::atomic<uint64_t> published{0}, publish_errors{0};
  // The publisher first: the clients' requests name its map.
  std::thread publisher([&] { publisher_loop(sh, versions, stop_publisher, published, publish_errors); });
  {
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (published == 0 && publish_errors == 0 && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  bool setup_ok = published > 0 && monitor.wait_matched(20);
  if (!setup_ok) std::fprintf(stderr, "soak: the daemon did not take the map or the monitor found no daemon\n");

  monitor.start_counting();
  const auto t0 = Clock::now();
  sh.end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  const double warmup_s = o.warmup_s >= 0 ? o.warmup_s : std::min(120.0, o.duration_s / 3);
  std::vector<std::thread> clients;
  if (setup_ok) {
    for (int i = 0; i < o.clients; ++i) clients.emplace_back([&sh, i] { client_loop(sh, i); });
  }

  // Sample the daemon's memory once a second while the load runs.
  long rss_warm = -1, rss_last = -1, rss_max = -1;
  std::vector<long> rss_after_warmup;
  bool crashed = false;
  std::vector<std::pair<double, long>> rss_series;
  while (setup_ok && Clock::now() < sh.end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    if (!daemon.alive()) {
      crashed = true;
      break;
    }
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    const long rss = rss_kib(daemon.pid());
    if (rss_series.empty() || t - rss_series.back().first >= 1.0) rss_series.emplace_back(t, rss);
    if (t >= warmup_s) {
      rss_after_warmup.push_back(rss);
      if (rss_warm < 0) rss_warm = rss;
      rss_last = rss;
      rss_max = std::max(rss_max, rss);
    }
  }
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto& t : clients) t.join();
  // Once more than a status period after the load, so the last period is counted.
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const double daemon_expansions = monitor.stop_counting();
  stop_publisher = true;
  publisher.join();
  // Let the last statuses and solutions reach the monitor.
  for (int i = 0; i < 100 && tracker.pending() > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  if (!crashed && !daemon.alive()) crashed = true;
  const int exit_code = crashed ? -1 : daemon.terminate(std::chrono::seconds(10));
  monitor.stop();
  checker.stop();
  if (exit_code != 0) crashed = true;

  // ---- verdicts
  const auto tracks = tracker.snapshot();
  uint64_t terminal = 0, lost = 0, duplicated = 0, late = 0, after_terminal = 0, wrong_code = 0, timed_out = 0;
  uint64_t expansions = 0;
  std::map<std::string, uint64_t> by_status;
  std::vector<double> accepted_ms, first_ms;
  std::vector<std::string> problems;
  auto problem = [&](const std::string& text) {
    if (problems.size() < 12) problems.push_back(text);
  };
  for (const auto& [id, t] : tracks) {
    if (t.client_timed_out) ++timed_out;
    if (t.terminal_count == 0) {
      ++lost;
      problem("request " + id + ": no terminal status" + (t.client_timed_out ? " (the client timed out)" : ""));
      continue;
    }
    ++terminal;
    if (t.terminal_count > 1) {
      ++duplicated;
      problem("request " + id + ": " + std::to_string(t.terminal_count) + " terminal statuses");
    }
    if (t.status_after_terminal) ++after_terminal;
    for (uint32_t seq : t.solution_sequences) {
      if (seq >= t.final_solutions) {
        ++late;
        problem("request " + id + ": solution " + std::to_string(seq) + " after a terminal status that counted " +
                std::to_string(t.final_solutions));
      }
    }
    ++by_status[status_text(t.terminal)];
    expansions += t.expansions;
    if (t.invalid && !(t.terminal == wire::REJECTED && t.code == t.expected_code)) {
      ++wrong_code;
      problem("request " + id + " (" + t.kind + "): expected REJECTED with code " + std::to_string(t.expected_code) +
              ", got " + status_text(t.terminal) + " code " + std::to_string(t.code) + ": " + t.message);
    }
    if (t.accepted_ms >= 0) accepted_ms.push_back(t.accepted_ms);
    if (t.first_solution_ms >= 0) first_ms.push_back(t.first_solution_ms);
  }
  // Growth after warm-up: the median of the last quarter of the samples against the median of the
  // first quarter (single samples swing by a few percent as map snapshots come and go).
  double rss_growth_pct = 0;
  if (rss_after_warmup.size() >= 4) {
    const std::size_t q = rss_after_warmup.size() / 4;
    auto median = [](std::vector<long> v) {
      std::sort(v.begin(), v.end());
      return static_cast<double>(v[v.size() / 2]);
    };
    const double first = median({rss_after_warmup.begin(), rss_after_warmup.begin() + static_cast<std::ptrdiff_t>(q)});
    const double last = median({rss_after_warmup.end() - static_cast<std::ptrdiff_t>(q), rss_after_warmup.end()});
    rss_growth_pct = 100.0 * (last - first) / first;
  }
  const std::string log = daemon.log();
  uint64_t sanitizer_reports = 0;
  for (const char* marker : {"WARNING: ThreadSanitizer", "ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer"}) {
    for (std::size_t p = log.find(marker); p != std::string::npos; p = log.find(marker, p + 1)) ++sanitizer_reports;
  }

  std::printf("soak: %.1f s of load, %llu requests sent (%.1f/s), %llu invalid, %llu cancels, %llu map updates published\n",
              load_s, static_cast<unsigned long long>(sh.sent.load()), static_cast<double>(sh.sent.load()) / load_s,
              static_cast<unsigned long long>(sh.invalid_sent.load()), static_cast<unsigned long long>(sh.cancels.load()),
              static_cast<unsigned long long>(published.load()));
  std::printf("soak: terminal statuses:");
  for (const auto& [name, n] : by_status) std::printf(" %s=%llu", name.c_str(), static_cast<unsigned long long>(n));
  std::printf("\n");
  std::printf("soak: latency to ACCEPTED (or REJECTED)  p50 %.2f ms  p99 %.2f ms  (%zu requests)\n",
              percentile(accepted_ms, 0.5), percentile(accepted_ms, 0.99), accepted_ms.size());
  std::printf("soak: latency to first solution          p50 %.2f ms  p99 %.2f ms  (%zu requests)\n",
              percentile(first_ms, 0.5), percentile(first_ms, 0.99), first_ms.size());
  std::printf("soak: %.0f expansions/s (daemon), %.0f expansions/s in requests that ran to their end; %llu paths checked, "
              "%llu invalid, %llu on unknown versions\n",
              daemon_expansions / load_s, static_cast<double>(expansions) / load_s, static_cast<unsigned long long>(checker.checked()),
              static_cast<unsigned long long>(checker.invalid()), static_cast<unsigned long long>(checker.unknown_version()));
  std::printf("soak: daemon RSS %ld KiB after %.0f s warm-up, %ld KiB at the end, %ld KiB at most; growth %.2f%% "
              "(median of the last quarter against the first quarter after warm-up)\n",
              rss_warm, warmup_s, rss_last, rss_max, rss_growth_pct);
  std::printf("soak: RSS series (s:KiB):");
  const std::size_t step = std::max<std::size_t>(1, rss_series.size() / 15);
  for (std::size_t i = 0; i < rss_series.size(); i += step) std::printf(" %.0f:%ld", rss_series[i].first, rss_series[i].second);
  std::printf("\n");
  std::printf("soak: client errors %llu, client time-outs %llu, statuses after a terminal one %llu, wrong rejection codes %llu, "
              "samples of unknown requests %llu, daemon exit code %d, sanitizer reports %llu\n",
              static_cast<unsigned long long>(sh.client_errors.load()), static_cast<unsigned long long>(timed_out),
              static_cast<unsigned long long>(after_terminal), static_cast<unsigned long long>(wrong_code),
              static_cast<unsigned long long>(tracker.unknown()), exit_code, static_cast<unsigned long long>(sanitizer_reports));
  for (const auto& p : problems) std::printf("soak: problem: %s\n", p.c_str());
  for (const auto& p : checker.examples()) std::printf("soak: problem: %s\n", p.c_str());

  const uint64_t crashes = (crashed ? 1 : 0) + sanitizer_reports;
  const bool ok = setup_ok && sh.sent > 0 && lost == 0 && duplicated == 0 && late == 0 && crashes == 0 &&
                  after_terminal == 0 && wrong_code == 0 && checker.invalid() == 0 && checker.unknown_version() == 0 &&
                  sh.client_errors == 0 && publish_errors == 0 && rss_growth_pct < o.max_rss_growth_pct && first_ms.size() > 0;
  if (!ok || o.keep_log) {
    std::printf("soak: daemon log kept in %s/bighad.log\n", daemon.dir().c_str());
    if (!ok) {
      // The end of the log says most about a failure.
      const std::size_t from = log.size() > 4000 ? log.size() - 4000 : 0;
      std::printf("---- end of the bighad log ----\n%s\n---- end ----\n", log.substr(from).c_str());
    }
  } else {
    daemon.remove_files();
  }
  std::printf("soak: requests=%llu terminal=%llu lost=%llu duplicated=%llu late_solutions=%llu crashes=%llu "
              "rss_growth_pct=%.2f p99_first_solution_ms=%.1f\n",
              static_cast<unsigned long long>(tracks.size()), static_cast<unsigned long long>(terminal),
              static_cast<unsigned long long>(lost), static_cast<unsigned long long>(duplicated),
              static_cast<unsigned long long>(late), static_cast<unsigned long long>(crashes), rss_growth_pct,
              percentile(first_ms, 0.99));
  if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
  }
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Options o;
  if (const char* env = std::getenv("BIGHA_SOAK_BIGHAD"); env != nullptr && *env != '\0') o.bighad = env;
  namespace cs = bigha::cli_support;
  CLI::App app{"bigha-soak: one bighad under replanning clients, map updates, cancels and invalid requests", "bigha-soak"};
  cs::set_common_options(app);
  app.footer(kFooter);
  app.add_option("--duration", o.duration_s, "length of the load phase, seconds (hours by hand)")
      ->check(cs::positive("seconds"))->capture_default_str();
  app.add_option("--clients", o.clients, "replanning clients, each at 10-25 Hz")->check(cs::count("clients", 1))
      ->capture_default_str();
  app.add_option("--bighad", o.bighad, "the daemon binary (default: the one built with this soak; $BIGHA_SOAK_BIGHAD)");
  app.add_option("--domain-id", o.domain_id, "DDS domain (default $BIGHA_DOMAIN_ID, else 190)")->check(cs::domain_id());
  app.add_option("--seed", o.seed, "seed of the clients' problems")->check(cs::count("(seed)"))->capture_default_str();
  app.add_option("--warmup", o.warmup_s, "memory is compared from this time on, seconds (default: 1/3 of the duration, at most 120)")
      ->check(cs::non_negative("seconds"));
  app.add_option("--slots", o.slots, "the daemon's planning slots")->check(cs::count("slots", 1))->capture_default_str();
  app.add_option("--queue-bound", o.queue_bound, "the daemon's queue bound")->check(cs::count("requests"))->capture_default_str();
  app.add_option("--max-rss-growth", o.max_rss_growth_pct,
                 "allowed growth of the daemon's RSS after warm-up, percent (sanitizer builds grow by design)")
      ->check(cs::non_negative("percent"))->capture_default_str();
  app.add_flag("--keep-log", o.keep_log, "keep the daemon's log even when every check passes");
  if (auto status = cs::parse(app, argc, argv, 2, [](const std::string& m) {
        std::fprintf(stderr, "bigha-soak: %s\n", m.c_str());
        std::printf("%s", kZeroLine);
      })) {
    return *status;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bigha-soak: %s\n", e.what());
    std::printf("%s", kZeroLine);
    return 2;
  }
}
