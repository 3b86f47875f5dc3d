#pragma once
// Seeded missions for bigha-closed-loop: a start pose at rest and a chain of waypoints on the full
// map, the same for every planner configuration.
//
// The start is a free position the car can stand on (bench/problem_sampler.hpp's sample_free_state
// with KinodynamicCar::is_valid), at speed 0, facing its first waypoint (the nearest heading it can
// stand with, window.hpp's standing_state). Each waypoint is drawn the same way at
// min_leg_m..max_leg_m from the previous one and kept only if the leg is plannable open loop on the
// full map: Bi-IGHA* (lockstep) or forward IGHA* with check_expansions in total solves it from the
// previous point (the start, or the previous waypoint at rest facing along the leg). That keeps legs
// no planner could drive out of the study; it says nothing about closed-loop success.
// A waypoint is stored as the goal state the planners get: its heading is the bearing of its leg
// (or the nearest one standing_state accepts), its speed the nominal goal speed.
#include <cstdint>
#include <string>
#include <vector>

#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "vehicle.hpp"

namespace bigha::closed_loop {

struct Mission {
  int index = 0;
  CarState start{};
  std::vector<CarState> waypoints;
  double length_m() const;  // sum of the straight legs
};

struct MissionSpec {
  int missions = 15;
  int waypoints = 3;
  double min_leg_m = 15.0, max_leg_m = 40.0;
  uint64_t seed = 1;
  uint64_t check_expansions = 40000;
  double goal_speed_mps = 3.0;
  GoalTolerance tolerance;
  Footprint footprint;
};

// `car` is the model on `map`. Throws std::runtime_error when a mission cannot be completed after
// many draws (a map without enough free, plannable room).
std::vector<Mission> sample_missions(const MapSnapshotPtr& map, const KinodynamicCar& car, const MissionSpec& spec);

// Missions stored as CSV (missions/*.csv): comment lines (#), the header `index,start,waypoints`, then
// per mission its index, the start state and the waypoint states separated by ';', every state
// "x y theta v" (REP 103 on the map: metres, radians counter-clockwise, m/s). Throws
// std::runtime_error naming the file and line on malformed input.
std::vector<Mission> read_missions_file(const std::string& path);

}  // namespace bigha::closed_loop
