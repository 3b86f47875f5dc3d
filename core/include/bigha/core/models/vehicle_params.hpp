#pragma once
// The parameters of the vehicle models (the models' headers say what each one does), here on their
// own so that a plan problem (planner.hpp) and a vehicle profile (vehicle_profile.hpp) can carry them
// without the models' code. Units are in the names: m, s, m/s, m/s^2, rad, deg.
#include <array>
#include <cstdint>
#include <variant>
#include <vector>

#include "bigha/core/angles.hpp"

namespace bigha {

enum class GoalRegionForm : uint8_t {
  kBox,             // along/cross/heading tolerances in the goal's frame
  kReedsSheppBall,  // Reeds-Shepp distance to the goal <= rs_threshold_m
};

// KinematicCar (kinematic_car.hpp).
struct KinematicCarParams {
  double wheelbase_m = 2.6;
  std::vector<double> steering_deg = {-25.0, -10.0, 0.0, 10.0, 25.0};  // degrees, + turns left (theta grows)
  std::vector<double> speeds_mps = {-5.0, 5.0};                        // signed speeds, m/s, non-zero
  double dt_s = 0.05;
  int steps_per_edge = 10;
  double reverse_penalty = 1.0;  // >= 1: multiplies the cost of edges driven backwards (1 = none)
  GoalRegionForm goal_form = GoalRegionForm::kBox;
  double rs_threshold_m = 1.0;   // goal radius for kReedsSheppBall, metres
  int goal_bound_samples = 40000;  // RS evaluations spent on the region bound D at construction
  std::array<double, 3> level0_cell = {4.0, 4.0, kTwoPi};  // metres, metres, radians
  bool operator==(const KinematicCarParams&) const = default;
};

// KinodynamicCar (kinodynamic_car.hpp).
struct KinodynamicCarParams {
  double wheelbase_m = 2.6;
  std::vector<double> steering_deg = {-25.0, -10.0, 0.0, 10.0, 25.0};  // degrees, + turns left (theta grows)
  std::vector<double> accelerations_mps2 = {-5.0, 0.0, 5.0};
  double max_speed_mps = 10.0;      // |v| must stay strictly below
  double dt_s = 0.05;
  int steps_per_edge = 10;
  double max_roll_rad = 30.0 * kPi / 180.0;
  double max_pitch_rad = 30.0 * kPi / 180.0;
  double max_rollover_index = 0.8;  // |a_y / a_z|
  double max_vertical_accel_dev_mps2 = 3.0;  // |a_z - g|
  double gravity_mps2 = 9.81;
  double reversal_penalty_s = 1.0;  // added when the speed changes sign within an edge
  // m, m, rad, m/s; a speed entry <= 0 means derived: 10 m/s (the paper's) scaled with max_speed_mps
  // (10 m/s for the default top speed; kinodynamic_car.hpp, level0_cell()).
  std::array<double, 4> level0_cell = {4.0, 4.0, kTwoPi, 0.0};
  bool operator==(const KinodynamicCarParams&) const = default;
};

// Hovercraft (hovercraft.hpp).
struct HovercraftParams {
  double thrust_mps2 = 2.0;             // a: body-frame acceleration along the heading, m/s^2
  double torque_radps2 = 1.0;           // alpha: yaw acceleration, rad/s^2
  double linear_damping_per_s = 0.0;    // c
  double angular_damping_per_s = 0.0;   // c_w
  double max_speed_mps = 5.0;
  double max_yaw_rate_radps = 1.5;
  double dt_s = 0.05;
  int steps_per_edge = 10;
  // m, m, rad, m/s, m/s, rad/s; entries <= 0 past the heading mean derived (hovercraft.hpp,
  // level0_cell()): vx and vy 2 * max_speed_mps (10 m/s by default), omega 2 * max_yaw_rate_radps.
  std::array<double, 6> level0_cell = {4.0, 4.0, kTwoPi, 0.0, 0.0, 0.0};
  bool operator==(const HovercraftParams&) const = default;
};

// The parameters of one vehicle: the alternative says the model (vehicle_profile.hpp names it).
using VehicleParams = std::variant<KinematicCarParams, KinodynamicCarParams, HovercraftParams>;

}  // namespace bigha
