// The kinodynamic car's constructor: parameter checks and the tables its hot path reads
// (kinodynamic_car.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bigha/core/models/kinodynamic_car.hpp"

namespace bigha {

KinodynamicCar::KinodynamicCar(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
                               KinodynamicCarParams params, StartTolerance start_tolerance)
    : checker_(std::move(map), footprint), start_(start), goal_(goal), params_(std::move(params)) {
  const KinodynamicCarParams& p = params_;
  if (!(p.wheelbase_m > 0) || !(p.dt_s > 0) || p.steps_per_edge < 1 || p.steering_deg.empty() ||
      p.accelerations_mps2.empty() || !(p.max_speed_mps > 0) || !(p.gravity_mps2 > 0)) {
    throw std::invalid_argument(
        "kinodynamic_car: wheelbase, dt, steps, max speed and gravity must be positive, controls non-empty");
  }
  if (!(p.max_roll_rad > 0 && p.max_roll_rad < kPi / 2) || !(p.max_pitch_rad > 0 && p.max_pitch_rad < kPi / 2)) {
    throw std::invalid_argument("kinodynamic_car: roll and pitch limits must lie in (0, pi/2)");
  }
  if (!(p.reversal_penalty_s >= 0) || !(tolerance.speed_mps >= 0) || !(start_tolerance.speed_mps >= 0)) {
    throw std::invalid_argument("kinodynamic_car: reversal penalty and speed tolerance must be >= 0");
  }
  // The checker's footprint: a polygon's normalised, its length_m and width_m its bounding box's.
  const Footprint& fp = checker_.footprint();
  if (!(fp.length_m > 0) || !(fp.width_m > 0)) {
    throw std::invalid_argument("kinodynamic_car: footprint length and width must be positive");
  }
  // The defaults that depend on the top speed follow it; at the default top speed they are the
  // paper's values exactly (the ratio is 1).
  level0_cell_ = p.level0_cell;
  if (level0_cell_[3] <= 0) level0_cell_[3] = p.max_speed_mps;
  default_lcr_ = kDefaultLcr;
  default_lcr_[3] = kDefaultLcr[3] * (p.max_speed_mps / KinodynamicCarParams{}.max_speed_mps);
  start_[2] = wrap_angle(start_[2]);
  goal_[2] = wrap_angle(goal_[2]);
  double max_curvature = 0, max_accel = 0;
  for (double steer_deg : p.steering_deg) {
    if (!(std::abs(steer_deg) < 89.0)) throw std::invalid_argument("kinodynamic_car: |steering| must be < 89 degrees");
    const double k = std::tan(steer_deg * kPi / 180.0) / p.wheelbase_m;
    max_curvature = std::max(max_curvature, std::abs(k));
    min_curvature_ = std::min(min_curvature_, k);
    max_curvature_ = std::max(max_curvature_, k);
    for (double a : p.accelerations_mps2) {
      if (!std::isfinite(a)) throw std::invalid_argument("kinodynamic_car: accelerations must be finite");
      max_accel = std::max(max_accel, std::abs(a));
      min_accel_ = std::min(min_accel_, a);
      max_accel_ = std::max(max_accel_, a);
      controls_.push_back({k, a});
    }
  }
  edge_time_s_ = p.dt_s * p.steps_per_edge;
  inv_max_speed_ = 1.0 / p.max_speed_mps;
  inv_max_accel_ = max_accel > 0 ? 1.0 / max_accel : kInf;
  const double max_yaw_rate = p.max_speed_mps * max_curvature;
  inv_max_yaw_rate_ = max_yaw_rate > 0 ? 1.0 / max_yaw_rate : kInf;
  circumscribed_m_ = footprint.circumscribed_radius_m();
  inv_length_ = 1.0 / fp.length_m;
  inv_width_ = 1.0 / fp.width_m;
  inv_half_length2_ = 4.0 * inv_length_ * inv_length_;
  const GridMap& grid = checker_.map().grid;
  if (grid.has_elevation()) elevation_ = grid.elevation_m.data();
  inv_res_ = 1.0 / grid.resolution_m;
  origin_x_ = grid.origin_x_m;
  origin_y_ = grid.origin_y_m;
  width_ = grid.width;
  height_ = grid.height;
  max_col_ = grid.width - 1;
  max_row_ = grid.height - 1;
  half_length_ = 0.5 * fp.length_m;
  half_width_ = 0.5 * fp.width_m;
  // A centre this many cells (the corner distance plus a hundredth of a cell for rounding) inside
  // the elevation samples' span puts every corner inside it too.
  const double corner_cells = std::hypot(half_length_, half_width_) * inv_res_ + 0.01;
  interior_lo_ = corner_cells;
  interior_hi_x_ = max_col_ - corner_cells;
  interior_hi_y_ = max_row_ - corner_cells;
  tan_max_roll_ = std::tan(p.max_roll_rad);
  tan_max_pitch_ = std::tan(p.max_pitch_rad);
  regions_ = TargetRegions(start_, goal_, tolerance, start_tolerance);
}

}  // namespace bigha
