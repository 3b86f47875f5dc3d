// The hovercraft's constructor: parameter checks, the controls and the per-direction step factors
// (hovercraft.hpp).
#include <cmath>
#include <stdexcept>

#include "bigha/core/models/hovercraft.hpp"

namespace bigha {

Hovercraft::Hovercraft(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
                       HovercraftParams params, StartTolerance start_tolerance)
    : checker_(std::move(map), footprint), start_(start), goal_(goal), params_(params) {
  const HovercraftParams& p = params_;
  if (!(p.dt_s > 0) || p.steps_per_edge < 1 || !(p.max_speed_mps > 0) || !(p.max_yaw_rate_radps > 0) ||
      !(p.thrust_mps2 >= 0) || !(p.torque_radps2 >= 0) || !(p.linear_damping_per_s >= 0) ||
      !(p.angular_damping_per_s >= 0) || !(tolerance.speed_mps >= 0) || !(start_tolerance.speed_mps >= 0)) {
    throw std::invalid_argument(
        "hovercraft: dt, steps, max speed and yaw rate must be positive; thrust, torque, damping and the "
        "speed tolerance >= 0");
  }
  // The defaults that depend on the limits follow them; at the default limits they are the paper's
  // values exactly (the ratios are 1).
  level0_cell_ = p.level0_cell;
  for (int i : {3, 4})
    if (level0_cell_[i] <= 0) level0_cell_[i] = 2.0 * p.max_speed_mps;
  if (level0_cell_[5] <= 0) level0_cell_[5] = 2.0 * p.max_yaw_rate_radps;
  const HovercraftParams defaults;
  default_lcr_ = kDefaultLcr;
  for (int i : {3, 4}) default_lcr_[i] = kDefaultLcr[i] * (p.max_speed_mps / defaults.max_speed_mps);
  default_lcr_[5] = kDefaultLcr[5] * (p.max_yaw_rate_radps / defaults.max_yaw_rate_radps);
  start_[2] = wrap_angle(start_[2]);
  goal_[2] = wrap_angle(goal_[2]);
  for (double thrust : {-p.thrust_mps2, 0.0, p.thrust_mps2}) {
    for (double torque : {-p.torque_radps2, 0.0, p.torque_radps2}) controls_.push_back({thrust, torque});
  }
  edge_time_s_ = p.dt_s * p.steps_per_edge;
  circumscribed_m_ = footprint.circumscribed_radius_m();
  undamp_half_ = std::exp(0.5 * p.dt_s * p.linear_damping_per_s);
  for (Direction dir : {Direction::kForward, Direction::kBackward}) {
    const int d = static_cast<int>(dir);
    dt_[d] = dir == Direction::kForward ? p.dt_s : -p.dt_s;  // Backward integrates with -dt
    damp_[d] = std::exp(-0.5 * dt_[d] * p.linear_damping_per_s);
    damp_w_[d] = std::exp(-0.5 * dt_[d] * p.angular_damping_per_s);
  }
  max_speed2_ = p.max_speed_mps * p.max_speed_mps;
  const double half = 0.5 * p.dt_s;
  inv_drift_speed_ = 1.0 / (p.max_speed_mps + half * p.thrust_mps2);
  const double accel = p.thrust_mps2 + p.linear_damping_per_s * p.max_speed_mps;
  inv_accel_ = accel > 0 ? 1.0 / accel : kInf;
  inv_yaw_rate_ = 1.0 / (p.max_yaw_rate_radps + half * p.torque_radps2);
  const double yaw_accel = p.torque_radps2 + p.angular_damping_per_s * p.max_yaw_rate_radps;
  inv_yaw_accel_ = yaw_accel > 0 ? 1.0 / yaw_accel : kInf;
  regions_ = TargetRegions(start_, goal_, tolerance, start_tolerance);
}

}  // namespace bigha
