#pragma once
// The model-independent front door of the core: plan one request on one map snapshot.
// The CLI and the daemon both call plan(); it dispatches to BiIgha<Model> for the named model.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/models/vehicle_params.hpp"
#include "bigha/core/obstacle_heuristic.hpp"
#include "bigha/core/obstacle_heuristic_cache.hpp"
#include "bigha/core/search/join_types.hpp"
#include "bigha/core/search/levels.hpp"
#include "bigha/core/search/planned_path.hpp"
#include "bigha/core/search/search_kinds.hpp"

namespace bigha {

// How a search variant re-uses vertices across resolution levels.
enum class SearchVariant : uint8_t {
  kIgha,           // IGHA*: freeze and re-activate across levels (the default)
  kHybridAStar,    // Hybrid A* at one fixed level (fixed_level), dominated vertices pruned
  kRestartPerLevel // HA*M: Hybrid A* restarted from scratch at every level
};

// PlannerKind, Schedule and SolutionSource (with their names) are the search's own: search_kinds.hpp.
// Names of the variants: "igha", "hastar", "hastar-m".
std::string_view to_string(SearchVariant v);
std::optional<SearchVariant> parse_search_variant(std::string_view s);

// The models known by name, in the registry's order (models/registry.hpp; model_info.hpp has their
// facts without the model headers).
std::vector<std::string> model_names();
// Dimension of a model's state, or 0 for an unknown name.
int model_state_dim(std::string_view model);

// The largest angle a state may hold (any dimension in rad, e.g. theta), |value| in rad. Headings
// are taken modulo 2 pi, but far beyond a few turns a value is a broken sender's, not a heading
// (at 1e300 rad the remainder is rounding). Positions are bounded by the map, speeds by the model.
inline constexpr double kMaxStateAngleRad = 1e3;

// A warm start's previous path: the states and time stamps of an earlier solution (a
// PlanSolutionEvent's path and times_s, the --path-out document's states), in the model's state units
// and the map's frame. No pieces are needed: plan() recovers every motion from the states themselves
// (each step one of the model's edges or one step of an exact connection, reproduced to 1e-6), so a
// path that lost its pieces (the wire's PathState form) warm-starts too.
struct PreviousPath {
  std::vector<std::vector<double>> states;
  std::vector<double> times_s;  // seconds, one per state, non-decreasing (any origin: only differences count)
};

// How close the start must be to a state of the previous path to join it there without a
// connection, per dimension (m, rad, m/s, rad/s): a bitwise-equal state up to rounding of a
// conversion. The joined path begins at the exact start either way.
inline constexpr double kWarmStartOnPathTolerance = 1e-9;
// A start off the previous path tries the model's exact connection to this many of its states,
// the nearest by the model's cost lower bound first, and keeps the cheapest drivable result.
inline constexpr int kWarmStartJoinCandidates = 8;

struct PlanProblem {
  std::string model = "kinematic_car";
  std::vector<double> start;  // model state: point2d (x, y); cars (x, y, theta[, v]); hovercraft (x, y, theta, vx, vy, omega)
  std::vector<double> goal;
  GoalTolerance tolerance;
  // Where the Backward search may stop (default: the start state itself). Every path begins at the
  // exact start state whatever this says: the Backward branch is joined to the start.
  StartTolerance start_tolerance;
  Footprint footprint;
  // The vehicle's model parameters (a vehicle profile's, vehicle_profile.hpp); empty = the model's
  // defaults. When set, its alternative must be `model`'s (point2d has none).
  std::optional<VehicleParams> vehicle;
  // A warm start (DESIGN.md, "Warm start"): the path the vehicle is driving. plan() joins the start
  // to it (the start is one of its states, or an exact connection of the model reaches one), keeps
  // the rest, validates the whole on this map (validate_path) and, if it is drivable and ends in the
  // goal region, emits it as solution 0 (SolutionSource::kPrevious) before any expansion; else it is
  // ignored and PlanResult::warm_start says why.
  std::optional<PreviousPath> previous;
};

struct PlanOptions {
  PlannerKind planner = PlannerKind::kBidirectional;
  Schedule schedule = Schedule::kLockstep;
  SearchVariant variant = SearchVariant::kIgha;
  int fixed_level = 2;                       // for kHybridAStar
  uint64_t max_expansions_per_direction = 50000;  // 0 = unlimited
  uint64_t max_expansions_total = 0;         // both directions together; 0 = unlimited
  double deadline_ms = 0;                    // wall-clock budget of the search; 0 = none
  // Vertices both directions may store together (0 = unlimited): the plan's memory cap. Reaching it
  // ends the search with kVertexCap, or kSolved with a message when it had found a solution.
  uint64_t max_vertices = 0;
  int hysteresis = -1;                       // pops before dropping a level; -1 = infinity (never drop)
  int num_levels = 5;                        // 1..kMaxLevels (search/levels.hpp)
  double division_factor = 2.0;
  std::vector<double> level0_cell;           // empty = the model's default
  std::vector<double> lcr;                   // local controllability radius per dimension; empty = model default
  NearMeetMode near_meet = NearMeetMode::kExact;  // kPaper: the paper's straight bridges (not executable)
  // Exact mode: try the Backward branch's controls from u before connect; empty = the model's choice
  // (the hovercraft replays first, the others connect first).
  std::optional<bool> replay_before_connect;
  int max_join_attempts_per_vertex = 4;      // near-meet joins tried per generated vertex
  int max_join_ancestors = 3;                // exact joins also try this many of v's Backward ancestors
  double join_work_share = 0.5;              // joins may integrate this share of the expansions' states (bi_igha.hpp)
  double join_work_base_expansions = 1000;   // plus this many expansions' worth
  bool validate_solutions = false;           // check every emitted path (PlanResult::validations), after the search
  int goal_samples = 0;                      // extra Backward roots sampled in the goal region
  uint64_t seed = 1;
  // The replacement rule of a warm start: a search solution replaces the previous path only when it
  // costs less than (1 - warm_start_margin) times the previous path's cost, so a vehicle does not
  // switch routes for a small gain. The searches prune with that bound from the start, so every
  // solution after solution 0 is a replacement; in [0, 1), 0 = any cheaper path replaces it.
  double warm_start_margin = 0.05;
  // kModel: the model's own heuristic (the paper's). kObstacle: its max with the obstacle-aware bound
  // (obstacle_heuristic.hpp), built for this plan per direction (a footprint whose origin is not inside
  // it gets none). Admissible for executable paths; paper-mode bridges may cross obstacles, so with
  // kPaper a bridge solution may cost less than the bound said.
  HeuristicKind heuristic = HeuristicKind::kModel;
  // With kObstacle: where the bounds come from across plans (obstacle_heuristic_cache.hpp; the daemon
  // keeps one); null = built for this plan.
  std::shared_ptr<ObstacleHeuristicCache> obstacle_heuristic_cache;
  bool record_tree = false;                  // keep vertices for rendering (PlanResult::tree)
  // Partial paths: when the plan ends with no solution at all because its budget ran out
  // (kNoPathInBudget: expansions or deadline; kVertexCap: memory) or its space is exhausted
  // (kExhausted: e.g. a walled-off goal), PlanResult::partial is the drivable path from the exact
  // start to the vertex of the Forward tree (forward IGHA*, Bi-IGHA*) nearest the goal region by the
  // heuristic among those the vehicle can stop at in the free space, with the model's braking motion
  // to rest appended (stop_motion, connection.hpp). Never a solution: solutions, best, status and
  // on_solution are unchanged. Not for a stopped plan (kStopped: the caller no longer wants an
  // answer), nor for the backward planner (no tree from the start): partial_reason says why.
  bool partial_path = false;
  uint64_t record_tree_max_vertices = 0;     // with record_tree: at most this many, evenly spread; 0 = all
};

struct PlanSolutionEvent {
  uint32_t sequence = 0;                     // 0, 1, 2... per request
  double cost = 0;                           // model units: metres (cars, point2d) or seconds (kinodynamic car, hovercraft)
  SolutionSource source = SolutionSource::kForwardGoal;
  std::vector<std::vector<double>> path;     // states from start to goal, every integration step
  std::vector<double> times_s;               // time stamp of each path state from the start, seconds
  std::vector<PathPiece> pieces;             // edges, connections and (paper mode) bridges: planned_path.hpp
  bool executable = true;                    // false when the path holds a paper-mode bridge
  PathDepth depth;                           // vertices of the Forward and Backward branches and the connection
  int level_forward = 0, level_backward = 0;
  uint64_t expansions_forward = 0, expansions_backward = 0;
  uint64_t vertices_forward = 0, vertices_backward = 0;  // generated so far, per direction
  JoinCounts joins;                          // so far
  double elapsed_ms = 0;                     // since the search started
};

// A partial path (PlanOptions::partial_path): the path fields as a solution has them, from the
// exact start to a state at rest short of the goal region. Reaches the goal region: never.
struct PlanPartialPath {
  double cost = 0;                           // model units, the braking included
  std::vector<std::vector<double>> path;     // start .. the tree's vertex .. braking .. at rest
  std::vector<double> times_s;               // seconds from the start, one per state
  std::vector<PathPiece> pieces;             // the branch's edges, then (if moving) one braking connection
  bool executable = true;                    // always: built from edges and connections only
  PathDepth depth;                           // forward: vertices of the branch; connection: braking states
  uint32_t braking_states = 0;               // states of the braking motion (0: the vertex was at rest)
  double heuristic_start = 0;                // the heuristic to the goal region at the start, cost units
  double heuristic_to_goal = 0;              // ... at the path's last state (below heuristic_start)
  uint32_t candidates_tried = 0;             // vertices tried, nearest the goal region first
  uint64_t expansions_forward = 0, expansions_backward = 0;
};

// Why validate_problem (or plan) refused a problem. The daemon maps each one to one wire::ErrorCode
// (service/error_codes.cpp); append new codes at the end, before kLast.
enum class PlanErrorCode : uint8_t {
  kNone,
  kNoMap,              // plan() without a map
  kUnknownModel,       // PlanProblem::model names no model
  kInvalidState,       // start or goal: wrong size, a non-finite number, or outside the model's limits
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInCollision,   // the footprint (point2d: the cell) touches an obstacle
  kGoalInCollision,
  kInvalidTolerance,   // goal or start tolerance out of range
  kInvalidFootprint,   // footprint out of range
  kInvalidOption,      // a PlanOptions field out of range, or a combination the planner does not run
  kInvalidVehicle,     // PlanProblem::vehicle out of range or for another model than PlanProblem::model
  kLast = kInvalidVehicle
};
std::string_view to_string(PlanErrorCode c);  // e.g. "start_outside_map"

// The outcome of validate_problem: kNone and an empty message when the problem may be planned, else
// the reason and a message naming the field, with its units.
struct PlanError {
  PlanErrorCode code = PlanErrorCode::kNone;
  std::string message;
  bool ok() const { return code == PlanErrorCode::kNone; }
};

enum class PlanStatus : uint8_t { kSolved, kNoPathInBudget, kExhausted, kStopped, kInvalidInput, kVertexCap };
std::string_view to_string(PlanStatus s);

struct TreeVertex {
  float x, y;          // metres
  float parent_x, parent_y;
  uint8_t direction;   // Direction
  bool expanded;       // expanded (true) or left frozen/active (false)
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPathInBudget;
  std::string message;                       // why, for kInvalidInput and failures
  PlanErrorCode error = PlanErrorCode::kNone; // for kInvalidInput: which check refused the problem
  std::optional<PlanSolutionEvent> best;
  uint32_t solutions = 0;
  uint64_t expansions_forward = 0, expansions_backward = 0;
  uint64_t vertices = 0;
  double elapsed_ms = 0;
  std::vector<uint64_t> expansions_per_level_forward, expansions_per_level_backward;
  std::vector<TreeVertex> tree;              // when PlanOptions::record_tree
  std::vector<std::vector<double>> near_meet; // the forward and backward meeting states of the best solution
  JoinCounts joins;                          // near-meet and start joins of the whole plan
  // With PlanOptions::validate_solutions: one per emitted solution, in order (validate_solution).
  struct Validation {
    bool ok = false;
    std::string message;
  };
  std::vector<Validation> validations;
  // Warm start (PlanProblem::previous): empty without a previous path; else what became of it, e.g.
  // "emitted as solution 0 (cost 61.2, the start is its state 40); kept: nothing found below 58.1
  // (margin 0.05)" or "not used: blocked at state 28 (the edge to state 33 collides or breaks a
  // limit on this map)". `best` is the path to drive: the previous one (source kPrevious) until a
  // search solution replaced it.
  std::string warm_start;
  bool warm_start_emitted = false;           // the previous path was solution 0
  double warm_start_ms = 0;                  // joining and validating it, before the search (not in elapsed_ms)
  // With PlanOptions::partial_path and no solution: the partial path when one passes validate_path
  // without the goal test, else partial_reason says why there is none (also for a plan that needs
  // none: "solved", "stopped").
  std::optional<PlanPartialPath> partial;
  std::string partial_reason;
};

// Checks a problem before planning: known model, state sizes, finite numbers, start and goal inside
// the map and collision free, sane options. Returns PlanError::ok() when fine, else the reason.
PlanError validate_problem(const MapSnapshot& map, const PlanProblem& problem, const PlanOptions& options);

// Is this emitted path drivable? validate_path (search/path_validator.hpp) for the problem's model on
// this map: exact start, goal region, every step reproduced, exact collision checks, limits, cost.
// Paper-mode bridges are refused unless allow_bridges. Returns an empty string when it passes.
std::string validate_solution(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanSolutionEvent& solution,
                              bool allow_bridges = false);
// The same check, typed: where the path first fails. first_invalid_index is -1 when it passes, and
// also when what fails is not one state of the path (no map, the problem itself, a state of the
// wrong size: message says). A start in collision is state 0.
struct SolutionCheck {
  bool ok = false;
  int64_t first_invalid_index = -1;
  std::string message;  // empty when ok
};
SolutionCheck check_solution(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanSolutionEvent& solution,
                             bool allow_bridges = false);

// Is this partial path drivable (validate_solution's checks but the goal region) and does it end
// at rest (the model's stop_motion from its last state is no motion)? Empty string when it passes.
std::string validate_partial_path(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanPartialPath& partial);

// Plans; calls on_solution (from a search thread) for every improved solution, in increasing
// sequence and decreasing cost. `stop` (may be null) is polled often; setting it ends the search
// within about a millisecond with status kStopped (or kSolved if a solution exists).
PlanResult plan(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanOptions& options,
                const std::function<void(const PlanSolutionEvent&)>& on_solution = {},
                const std::atomic<bool>* stop = nullptr);

}  // namespace bigha
