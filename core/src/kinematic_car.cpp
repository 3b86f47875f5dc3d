// The kinematic car's constructor: parameter checks, the control arcs and the heuristic's region
// bounds (kinematic_car.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bigha/core/models/kinematic_car.hpp"

namespace bigha {

KinematicCar::KinematicCar(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
                         KinematicCarParams params, StartTolerance start_tolerance)
    : checker_(std::move(map), footprint), start_(start), goal_(goal), params_(std::move(params)) {
  const KinematicCarParams& p = params_;
  if (!(p.wheelbase_m > 0) || !(p.dt_s > 0) || p.steps_per_edge < 1 || p.steering_deg.empty() ||
      p.speeds_mps.empty()) {
    throw std::invalid_argument("kinematic_car: wheelbase, dt and steps must be positive, controls non-empty");
  }
  if (!(p.reverse_penalty >= 1.0) || !std::isfinite(p.reverse_penalty)) {
    throw std::invalid_argument("kinematic_car: reverse_penalty must be finite and >= 1 (keeps the heuristic admissible)");
  }
  start_[2] = wrap_angle(start_[2]);
  goal_[2] = wrap_angle(goal_[2]);
  double max_steer = 0;
  for (double steer_deg : p.steering_deg) {
    if (!(std::abs(steer_deg) < 89.0)) throw std::invalid_argument("kinematic_car: |steering| must be < 89 degrees");
    max_steer = std::max(max_steer, std::abs(steer_deg) * kPi / 180.0);
    const double k = std::tan(steer_deg * kPi / 180.0) / p.wheelbase_m;
    min_curvature_ = std::min(min_curvature_, k);
    max_curvature_ = std::max(max_curvature_, k);
    for (double v : p.speeds_mps) {
      if (v == 0 || !std::isfinite(v)) throw std::invalid_argument("kinematic_car: speeds must be finite and non-zero");
      const double ds = v * p.dt_s;
      Arc a = make_arc(std::tan(steer_deg * kPi / 180.0) / p.wheelbase_m, ds);
      a.cost = std::abs(ds) * p.steps_per_edge * (v < 0 ? p.reverse_penalty : 1.0);
      arcs_.push_back(a);
      (v > 0 ? forward_speed_ : reverse_speed_) = std::max(v > 0 ? forward_speed_ : reverse_speed_, std::abs(v));
    }
  }
  // A straight-only car has no finite turning radius; RS with a huge radius degrades gracefully.
  radius_m_ = max_steer > 0 ? p.wheelbase_m / std::tan(max_steer) : 1e9;
  inv_radius_ = 1.0 / radius_m_;
  for (const Arc& a : arcs_) max_edge_m_ = std::max(max_edge_m_, a.step_length_m * p.steps_per_edge);
  // Rounding of the integrated end pose (~1e-14 m) can change RS by up to ~4 sqrt(1e-14 m * r) (a
  // sideways shift is the costliest); far more than the RS evaluation's own rounding.
  rs_margin_m_ = 1e-3 + 1e-6 * radius_m_;
  circumscribed_m_ = footprint.circumscribed_radius_m();
  regions_ = TargetRegions(start_, goal_, tolerance, start_tolerance);
  const bool exact_start =
      start_tolerance.along_track_m == 0 && start_tolerance.cross_track_m == 0 && start_tolerance.heading_rad == 0;
  start_bound_m_ = exact_start ? 0.0
                               : reeds_shepp_box_bound_cached(start_tolerance.along_track_m, start_tolerance.cross_track_m,
                                                              start_tolerance.heading_rad, radius_m_, p.goal_bound_samples);
  // Connections turn at the tighter of the two sides' radii, so both L and R words are drivable.
  const double connect_curvature = std::min(max_curvature_, -min_curvature_);
  connect_radius_m_ = connect_curvature > 0 ? 1.0 / connect_curvature : 0.0;
  if (p.goal_form == GoalRegionForm::kBox) {
    region_bound_m_ = reeds_shepp_box_bound_cached(tolerance.along_track_m, tolerance.cross_track_m, tolerance.heading_rad,
                                            radius_m_, p.goal_bound_samples);
  } else {
    if (!(p.rs_threshold_m >= 0) || !std::isfinite(p.rs_threshold_m)) {
      throw std::invalid_argument("kinematic_car: rs_threshold_m must be finite and >= 0");
    }
    region_bound_m_ = p.rs_threshold_m;
  }
}

}  // namespace bigha
