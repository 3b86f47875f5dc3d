#pragma once
// bigha::Client: plans through a bighad daemon over DDS and publishes maps to it.
//
// A Client joins one DDS domain and one pool (a DDS partition). It learns the pool's daemons from
// their bigha/daemon_status samples; plan() sends a request to one of them (the least loaded, or the
// one named in ClientOptions::daemon) and calls back every anytime solution as it arrives. Callbacks
// run on a DDS listener thread: keep them short and do not call the Client from them.
//
// The daemons know a client by its DDS participant (secure mode: its certificate subject), never by
// a field it writes; a client accepts answers only from the participant of the daemon it asked
// (docs/WIRE.md).
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bigha/core/grid_map.hpp"
#include "bigha/core/planner.hpp"

namespace bigha {

// The daemon did not answer, the domain could not be joined, or a map could not be sent.
struct ClientError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ClientOptions {
  int domain_id = -1;             // -1: $BIGHA_DOMAIN_ID, else 0
  std::string pool = "default";
  std::string daemon;             // a daemon name to send every request to; empty: pick one of the pool
  // A name for logs and discovery tools (the participant is "bigha-client/<client_id>"); not an
  // identity: the daemons know a client by its participant. Empty: "<host>-<pid>-<n>".
  std::string client_id;
  double discovery_timeout_s = 10.0;  // how long plan() and publish_map() wait for a daemon
  double answer_timeout_s = 10.0;     // how long a request may wait for its first status
  // A request without any status this long after it was written is written again (the same sample,
  // same id), then after twice as long, and so on until answer_timeout_s: a daemon's request reader
  // keeps the last samples of all peers together, so a flood from other processes can push a request
  // out before the daemon took it (docs/WIRE.md). A copy the daemon still holds is ignored as a
  // duplicate of an active request, but one that arrives after the first ended is planned again
  // (the daemon keeps no ended ids): a second terminal status, which this client ignores and other
  // observers see. So 0 (never) by default; set it where losing a request is worse.
  double resend_after_s = 0.0;
  // This client's DDS participant lease, seconds (1..3600): when it crashes, the daemons end its
  // requests this long after its last announcement. A host too loaded to deliver one announcement
  // within the lease makes the daemons drop a live client: keep it well above the announcement
  // period (lease / 8, at most 1 s).
  double lease_s = 2.0;
  // Secure mode (DDS Security) when not empty: the folder with this participant's identity_ca.pem,
  // permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem and key.pem (relative: from the
  // working directory; scripts/make_security_ca.sh makes a test set). Such a client sees only daemons
  // in secure mode under the same identity CA, and may plan or publish maps only as far as its
  // permissions grant: plan() and publish_map() throw ClientError for what they do not.
  std::string security_dir;
};

// Lifecycle of a request; kTimedOut is the client's own verdict when no daemon answered, or when the
// daemon that accepted the request fell silent (no daemon status for three of its periods) before
// the request ended: the daemon was killed or crashed, and the request should be sent again.
enum class RequestStatus : uint8_t { kAccepted, kExecuting, kSucceeded, kCanceled, kAborted, kRejected, kTimedOut };
std::string_view to_string(RequestStatus s);
inline bool is_terminal(RequestStatus s) { return s != RequestStatus::kAccepted && s != RequestStatus::kExecuting; }

// The wire's error codes (bigha.idl ErrorCode), in the same order. kInvalidState to kInvalidOption
// (issue 14) and kInvalidVehicle are the core's PlanErrorCode refusals the daemon reports one to one
// (validate_problem, planner.hpp); kInvalidRequest is what only the daemon checks (ids, budgets
// against its limits, enum values); kUnknownVehicle: the request names a vehicle profile the daemon
// does not hold; kInvalidVehicle: the profile is for another model than the request's.
enum class ErrorCode : uint8_t {
  kNone, kStartOutsideMap, kGoalOutsideMap, kStartInCollision, kGoalInCollision, kUnknownMap, kStaleMap,
  kUnknownModel, kInvalidRequest, kOverCapacity, kNoPathInBudget, kInternal,
  kInvalidState, kInvalidTolerance, kInvalidFootprint, kInvalidOption, kUnknownVehicle, kInvalidVehicle
};
std::string_view to_string(ErrorCode c);  // e.g. "START_OUTSIDE_MAP"

struct PlanRequest {
  std::string request_id;         // empty: 32 random hex digits (128 bits), unguessable by other peers
  std::string map_id;
  uint64_t min_map_version = 0;
  PlanProblem problem;
  // Every planner option travels (bigha.idl PlanRequestOptions): planner, schedule, variant,
  // fixed_level, num_levels, hysteresis, lcr, near_meet, goal_samples, seed, heuristic and the budgets, where 0
  // means "up to the daemon's limit" (limits.max_expansions, limits.max_deadline_ms). Not sent:
  // division_factor, level0_cell, replay_before_connect and the join tuning (defaults only: a value
  // other than the default makes plan() throw ClientError naming it), max_vertices (the daemon's
  // memory budget sets it), validate_solutions and record_tree.
  PlanOptions options;
  // true: let the daemon pick the schedule (SCHEDULE_DAEMON_CHOICE: threads), ignoring options.schedule.
  bool daemon_schedule = false;
  // A sample of both search trees with the terminal status (StatusUpdate::tree): at most this many
  // vertices; 0 = none. The daemon caps it at its limits.max_debug_tree_vertices (0: no trees).
  uint32_t debug_tree_max_vertices = 0;
  std::string replaces;           // this client's previous request that this one supersedes
  // A vehicle profile of the daemon's configuration (DaemonInfo::vehicles lists them): the daemon
  // plans with its model parameters and footprint. problem.model may then be empty (the profile's
  // model) or must be the profile's; problem.vehicle must be empty (parameters do not travel: the
  // daemon's profile holds them); problem.footprint is sent only with override_footprint and then
  // replaces the profile's. Empty: the model's defaults and problem.footprint, as before.
  std::string vehicle;
  bool override_footprint = false;
  // With `replaces`: the daemon starts from the replaced request's newest solution (it keeps each
  // identity's last 2, also after they ended), re-validated on its current map: solution 0 is that
  // path (SolutionSource::kPrevious) when it is still drivable. problem.previous does not travel.
  bool warm_start = false;
  // Watch the path: on every version of map_id the daemon applies, it re-validates this request's
  // newest solution and sends a PathValidity (PlanHandle::validities, plan()'s on_validity). The
  // watch lasts after SUCCEEDED, until cancel(request_id), a request that replaces this one (with
  // `watch` it takes the watch over), any other terminal status, or this Client's end. Beyond the
  // daemon's limits.max_watches (per process, and in all): REJECTED with kOverCapacity.
  bool watch = false;
};

struct Solution {
  std::string request_id;
  std::string daemon;
  uint32_t sequence = 0;
  double cost = 0;
  std::vector<std::vector<double>> path;
  std::vector<double> times_s;
  SolutionSource source = SolutionSource::kForwardGoal;
  int level_forward = 0, level_backward = 0;
  uint64_t expansions_forward = 0, expansions_backward = 0;
  double elapsed_ms = 0;
  uint64_t map_version = 0;
  // The planned path's states: more than path.size() when the daemon thinned the path to its
  // limits.max_path_states (evenly, keeping the first and last state).
  uint32_t path_states_planned = 0;
  bool executable = true;          // false when the path holds a paper-mode bridge
  std::vector<PathPiece> pieces;   // edges, connections, bridges (planned_path.hpp); empty when thinned
  // false only for a partial path (PlanOutcome::partial; the wire's SOURCE_PARTIAL): it ends at rest
  // short of the goal region and is no solution. Its source then reads kForwardGoal (its tree).
  bool reaches_goal = true;
};

// The solution as the core's event (path, times, pieces, source, counts), e.g. for
// validate_solution (bigha/core/planner.hpp).
PlanSolutionEvent as_plan_event(const Solution& s);
// A partial path (PlanOutcome::partial) as the core's, e.g. for validate_partial_path; braking_states
// and the heuristic values do not travel and stay 0.
PlanPartialPath as_partial_path(const Solution& s);

struct StatusUpdate {
  std::string request_id;
  std::string daemon;
  RequestStatus status = RequestStatus::kAccepted;
  ErrorCode code = ErrorCode::kNone;
  std::string message;
  uint64_t map_version = 0;
  // Final statistics (terminal statuses).
  uint32_t solutions = 0;          // found (sequence numbers 0 .. solutions-1)
  uint32_t solutions_dropped = 0;  // of those, never sent: superseded while this client's readers lagged
  double best_cost = 0;
  uint64_t expansions_forward = 0, expansions_backward = 0, vertices = 0;
  double planning_ms = 0, total_ms = 0;
  bool partial_sent = false;       // a partial path was sent (PlanOutcome::partial)
  // Terminal statuses of a request with debug_tree_max_vertices: the sampled vertices' edges from
  // their parents (metres, the map's frame), as PlanResult::tree offline.
  std::vector<TreeVertex> tree;
};

// A watched request's newest solution, re-validated on a map version the daemon applied.
struct PathValidity {
  std::string request_id;
  std::string daemon;
  uint64_t map_version = 0;       // the version checked
  bool valid = true;              // still drivable on it
  int32_t first_invalid_index = -1;  // the first state of the solution's path that fails; -1 when valid
  std::string reason;             // what failed there; empty when valid
  uint32_t sequence = 0;          // of the solution checked (Solution::sequence)
  double check_ms = 0;            // in the daemon: from the version's installation to the write
};

struct PlanOutcome {
  StatusUpdate final_status;
  std::vector<RequestStatus> statuses;     // every status received, in order
  std::vector<Solution> solutions;         // every solution received, in order of arrival
  uint32_t solutions_after_terminal = 0;   // solutions whose sequence the terminal status did not count (a daemon bug)
  // With options.partial_path and no solution: the daemon's partial path (reaches_goal false), never
  // in `solutions` and never passed to the on_solution callback.
  std::optional<Solution> partial;
  uint32_t resends = 0;                    // times the request was written again for want of a first status
  std::optional<Solution> best() const;
};

class PlanHandle {
 public:
  PlanHandle() = default;
  const std::string& request_id() const;
  bool done() const;
  // Waits for the terminal status (and every solution it counts). On no answer within
  // ClientOptions::answer_timeout_s, or when the daemon falls silent while the request runs, ends as
  // kTimedOut with a message naming the daemon.
  const PlanOutcome& wait() const&;
  // On a temporary handle (`client.plan(r).wait()`) a copy: the handle's outcome dies with it.
  PlanOutcome wait() const&&;
  // As wait(), but gives up after `timeout` and returns null.
  const PlanOutcome* wait_for(std::chrono::milliseconds timeout) const;
  // A watched request (PlanRequest::watch): the path validities received so far, oldest first (the
  // last 1,024), also after the terminal status.
  std::vector<PathValidity> validities() const;
  // Waits until more than `seen` validities arrived in all (or `timeout`); returns how many did.
  std::size_t wait_validities(std::size_t seen, std::chrono::milliseconds timeout) const;

  struct State;

 private:
  friend class Client;
  std::shared_ptr<State> state_;
};

struct DaemonInfo {
  std::string name;
  std::string pool;
  double uptime_s = 0;
  uint32_t slots = 0, active_requests = 0, queued_requests = 0;
  uint64_t requests_total = 0;
  struct Map {
    std::string id;
    uint32_t epoch = 0;
    uint64_t version = 0;
    uint32_t width = 0, height = 0;
    std::string owner;  // the identity that may update it; "builtin": read-only
  };
  std::vector<Map> maps;
  struct MapRejection {
    std::string map_id;
    uint32_t epoch = 0;
    uint64_t version = 0;
    std::string publisher;
    std::string reason;
  };
  std::vector<MapRejection> map_rejections;  // the last map updates this daemon dropped, oldest first
  struct Refusal {
    std::string peer, topic, reason;
  };
  std::vector<Refusal> refusals;  // the last other samples and claims it refused, oldest first
  double expansions_per_s = 0;
  uint64_t memory_budget_bytes = 0, memory_charged_bytes = 0, maps_charged_bytes = 0;
  uint64_t samples_refused = 0, solutions_dropped = 0;
  uint64_t max_map_cells = 0;  // the largest map it takes
  struct Vehicle {  // a vehicle profile requests may name (PlanRequest::vehicle)
    std::string name, model;
    Footprint footprint;
    double min_turning_radius_m = 0;  // 0: turns on the spot
    double max_speed_mps = 0;
  };
  std::vector<Vehicle> vehicles;
  double age_s = 0;  // since its last status arrived
};

class Client {
 public:
  explicit Client(ClientOptions options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  const std::string& client_id() const;
  int domain_id() const;
  // How the daemons know this client: "guid:<its participant>" (plain mode) or "subject:<its
  // certificate subject>" (secure mode). Map owners in DaemonInfo are named this way.
  const std::string& identity() const;
  // Secure mode: the subject of this client's certificate (RFC 2253, e.g. "CN=planner,O=bigha test");
  // empty otherwise.
  const std::string& security_subject() const;

  // The live daemons of the pool (seen within three of their status periods), waiting up to
  // `timeout_s` for at least one. Empty if none answered.
  std::vector<DaemonInfo> daemons(double timeout_s = 0) const;

  // Publishes a full map as `version` (0: the next version: one above the highest version a daemon
  // reports for this client's map, else 1) and returns the version. Versions only advance (within an
  // epoch a full map takes any later version, docs/WIRE.md); a map id another identity owns is refused by the daemons
  // (ClientError at once when a daemon already reports that owner). With wait_for_ack, first waits
  // for the pool's daemons (ClientError when none is found) and then until they acknowledged the
  // map. Late-joining daemons get it too (transient local), as long as this Client lives. In secure
  // mode, ClientError when the permissions do not let this participant publish bigha/map_update.
  uint64_t publish_map(const std::string& map_id, const GridMap& map, uint64_t version = 0, bool wait_for_ack = true);
  // The next publish_map of `map_id` starts a new epoch (its version numbering starts over, from 1
  // unless given): for a publisher that lost track of its versions.
  void start_new_map_epoch(const std::string& map_id);
  // Publishes a rectangular patch over the current version of a map this Client published; its
  // lower-left (south-west) cell is (col, row), rows counting from the south (grid_map.hpp). Its
  // cells are known unless its unknown layer says otherwise. Returns the new version.
  uint64_t publish_patch(const std::string& map_id, int col, int row, const GridMap& patch, bool wait_for_ack = false);
  // Waits until a daemon reports this client's map at `version` or a later version of its own in the
  // same epoch (one that superseded it); false on timeout, or
  // at once when a daemon reports that it dropped exactly this version of this client's (too big,
  // invalid, stale, a patch that does not fit, another identity's map): then `rejection`, if given,
  // receives "daemon 'NAME': REASON". For a map this client did not publish: any owner and epoch.
  bool wait_for_map_version(const std::string& map_id, uint64_t version, double timeout_s,
                            std::string* rejection = nullptr) const;

  // Sends a request and returns at once. on_solution, on_status and on_validity (a watched request's
  // path validities) run on a DDS thread.
  // Throws ClientError when no daemon of the pool is found within discovery_timeout_s, or in secure
  // mode when the permissions do not let this participant plan.
  PlanHandle plan(PlanRequest request, std::function<void(const Solution&)> on_solution = {},
                  std::function<void(const StatusUpdate&)> on_status = {},
                  std::function<void(const PathValidity&)> on_validity = {});
  // Asks the daemon to cancel; the handle then ends as kCanceled (unless it already ended). A
  // watched request's watch ends, also after it SUCCEEDED.
  void cancel(const std::string& request_id);

  // Answers ignored because they did not come from the participant of the daemon asked, and
  // daemon statuses ignored because a second participant claimed a live daemon's name.
  uint64_t ignored_answers() const;
  uint64_t contested_daemon_names() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bigha
