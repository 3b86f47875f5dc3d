#pragma once
// The robot-centred map window bigha-closed-loop publishes every tick, and the goal it plans to.
//
// Window: an axis-aligned square of side_m around the vehicle, cut from the full map on its cell
// grid (so the window's cells are exactly the full map's), with origin_x_m / origin_y_m set to its
// lower-left (south-west) corner in the full map's frame. Cells beyond the full map are obstacles (the full map
// counts outside as obstacle too) and take the elevation of the nearest map cell.
//
// Goal: the current waypoint when it lies inside the window shrunk by a margin; otherwise a point on
// the segment from the vehicle towards the waypoint where it leaves that inner square, walked back
// towards the vehicle in 0.5 m steps (no closer than min_goal_distance_m) until the car can stand
// there, else the nearest such point on rings of up to 5 m around it inside the inner square.
// "Can stand" = KinodynamicCar::is_valid at the nominal goal speed, and some edge of the model ends
// there (a Backward edge from the state is feasible), with a heading from the preferred one (the
// bearing the car arrives on), trying +-45 degree steps. The second condition matters for
// Bi-IGHA*: its Backward search grows from the goal state, and a goal no edge reaches (say, with a
// slope or an obstacle right behind and ahead of it along that heading) leaves it one vertex; the
// goal region itself (any heading, any speed) does not depend on the heading chosen.
#include <array>
#include <optional>

#include "bigha/core/grid_map.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "vehicle.hpp"

namespace bigha::closed_loop {

// Throws std::invalid_argument for a non-positive or non-finite side.
GridMap robot_window(const GridMap& full, double x_m, double y_m, double side_m);

// A state at (x, y) the car can stand on and arrive at (see above): the preferred heading, else the
// nearest of it +-45, +-90, +-135, 180 degrees, at speed v_mps; nullopt where there is none.
std::optional<CarState> standing_state(const KinodynamicCar& car, double x_m, double y_m, double heading_rad,
                                       double v_mps);

struct WindowGoal {
  CarState state;
  bool projected = false;  // not the waypoint itself but a point towards it inside the window
};

// `car` is the model on the full map (inside the inner square the window's cells are the same).
std::optional<WindowGoal> window_goal(const KinodynamicCar& car, const GridMap& window, const CarState& vehicle,
                                      const CarState& waypoint, double margin_m, double min_goal_distance_m);

}  // namespace bigha::closed_loop
