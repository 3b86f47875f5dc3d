#pragma once
// One mission of bigha-closed-loop, driven through a bighad in simulated time.
//
// Every tick (tick_s, 40 ms = 25 Hz) the loop
//   1. publishes the robot-centred window (window.hpp) as a full map, one version above the last;
//      waits until the daemon reports that version;
//   2. sends a plan request from the vehicle's current state to the current goal (the waypoint, or
//      its projection into the window) with `replaces` = the previous request and `min_map_version`
//      = the window just published;
//   3. waits for the request to end: its expansion budget limits it, and whatever its budget, a plan
//      costs one tick of simulated time (the fixed replanning rate of a vehicle; lower budgets get no
//      extra replans). Planning latency is not simulated: the vehicle is where the plan starts;
//   4. drives the best solution for one tick (vehicle.hpp; near-meet bridges as options.bridges
//      says: with kDrivable the cheapest solution without an undrivable bridge in its first tick);
//      without one it keeps driving the previous plan's remaining states, then brakes.
// A mission succeeds when every waypoint's goal region has been entered in order; it fails at the
// first collision or limit violation on the full map, when the distance to the current waypoint has
// not fallen by stall_progress_m for stall_s, or at max_mission_s.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "bigha/client/client.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "mission.hpp"
#include "vehicle.hpp"

namespace bigha::closed_loop {

struct PlannerConfig {
  PlannerKind planner = PlannerKind::kBidirectional;  // kForward: IGHA*; kBidirectional: Bi-IGHA*
  uint64_t expansions_per_plan = 5000;                // both directions together (max_expansions_total)
  std::string name() const;                           // "IGHA*" / "Bi-IGHA*"
  std::string slug() const;                           // "igha_5000" / "bi-igha_1250"
};

struct SimOptions {
  double tick_s = 0.04;
  double window_m = 30.0;
  double goal_margin_m = 2.5;        // projected goals stay this far inside the window
  double min_goal_distance_m = 3.0;  // and at least this far from the vehicle
  double stall_s = 5.0;
  double stall_progress_m = 0.5;
  double max_mission_s = 60.0;
  BridgePolicy bridges = BridgePolicy::kInterpolate;
  NearMeetMode near_meet = NearMeetMode::kExact;  // how Bi-IGHA* joins (paper: straight bridges)
  std::vector<double> lcr;           // near-meet radius per dimension; empty = the planner's default
  int hysteresis = -1;               // IGHA*'s H; -1 = infinity
  // Issue 24's switches (all off: the study as before). warm_start: each request replaces the last
  // with PlanRequest::warm_start (the daemon re-validates the path being driven and sends it as
  // solution 0). heuristic: the planners' heuristic. partial_path: ask for a partial path and drive it
  // when a plan has no solution (it ends at rest) rather than braking on the old plan's end.
  bool warm_start = false;
  HeuristicKind heuristic = HeuristicKind::kModel;
  bool partial_path = false;
  double plan_deadline_ms = 2000;    // a safety net; the expansion budget is what limits a plan
  double map_wait_s = 10.0;          // for the daemon to report a published window
  std::string map_id = "closed-loop-window";
  GoalTolerance tolerance;
  Footprint footprint;
};

// The map side of the loop: the full map (ground truth) and the model on it.
struct World {
  MapSnapshotPtr full;
  const KinodynamicCar* car = nullptr;
};

// Publishes windows under one map id with increasing versions (the first one above any version a
// daemon already holds).
class WindowPublisher {
 public:
  WindowPublisher(Client& client, std::string map_id, double wait_s)
      : client_(client), map_id_(std::move(map_id)), wait_s_(wait_s) {}
  // Returns the version once the daemon reports it; throws ClientError on time-out.
  uint64_t publish(const GridMap& window);
  const std::string& map_id() const { return map_id_; }

 private:
  Client& client_;
  std::string map_id_;
  double wait_s_;
  uint64_t version_ = 0;
};

enum class MissionEnd { kSuccess, kCollision, kLimits, kStall, kTimeLimit };
std::string_view to_string(MissionEnd e);

struct MissionResult {
  int mission = 0;
  PlannerConfig config;
  MissionEnd end = MissionEnd::kTimeLimit;
  double time_s = 0;            // simulated: to the last waypoint, or to the failure
  int waypoints_reached = 0;
  int ticks = 0;
  int plans = 0;                // requests sent (one per tick with a goal)
  int plans_without_solution = 0;
  int plans_rejected = 0;       // of those: refused by the daemon (e.g. start state invalid in the window)
  int plan_retries = 0;         // plans sent again after the daemon or the client lost the other, or the daemon
                                // refused one for capacity (not counted as plans)
  int capacity_retries = 0;     // of those: refused for capacity (OVER_CAPACITY); 0 with the tool's own daemon
  int ticks_without_goal = 0;   // no goal the car can stand on in the window: no request
  int projected_goals = 0;
  uint64_t expansions = 0;      // both directions, all plans
  double planning_ms = 0;       // the daemon's search time, all plans
  double round_trip_ms = 0;     // publish + plan as the simulator waited for them, all ticks
  double distance_m = 0;
  double bridge_time_s = 0;     // driven on near-meet bridges
  double braking_time_s = 0;    // ticks in which the plan had run out
  double max_speed_mps = 0;
  int limit_breaks_between_states = 0;  // see vehicle.hpp: counted, not a failure
  int bridges = 0, undrivable_bridges = 0, start_bridges = 0;  // see vehicle.hpp's TickMotion
  double max_bridge_heading_change_rad = 0, max_bridge_speed_change_mps = 0;
  int solutions_skipped = 0;    // kDrivable: better solutions not taken for an undrivable bridge in their first tick
  int plans_invalid = 0;        // plans taken whose path fails validate_solution on the window it was planned on
  int warm_solutions = 0;       // plans whose solution 0 was the previous path (SOURCE_PREVIOUS), with warm_start
  int partials_driven = 0;      // plans without a solution whose partial path the car took, with partial_path
  std::string first_invalid;    // why the first one failed
  std::vector<CarState> trajectory;  // the vehicle at the end of every tick (start first)
  CarState end_state{};
  std::string message;          // why it ended, for humans
  std::string first_rejection;  // the daemon's code and message of the first rejected plan
};

// `trace` (may be null) gets one CSV line per tick (header first): the vehicle, the goal, the plan.
MissionResult drive_mission(Client& client, WindowPublisher& windows, const World& world, const Mission& mission,
                            const PlannerConfig& config, const SimOptions& options, const std::string& request_prefix,
                            std::ostream* trace = nullptr);

}  // namespace bigha::closed_loop
