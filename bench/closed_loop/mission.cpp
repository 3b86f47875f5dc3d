#include "mission.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "../problem_sampler.hpp"
#include "bigha/core/planner.hpp"
#include "window.hpp"

namespace bigha::closed_loop {
namespace {

bool leg_plannable(const MapSnapshotPtr& map, const MissionSpec& spec, const CarState& from, const CarState& to) {
  PlanProblem p;
  p.model = "kinodynamic_car";
  p.start.assign(from.begin(), from.end());
  p.goal.assign(to.begin(), to.end());
  p.tolerance = spec.tolerance;
  p.footprint = spec.footprint;
  for (PlannerKind k : {PlannerKind::kBidirectional, PlannerKind::kForward}) {
    PlanOptions o;
    o.planner = k;
    o.schedule = Schedule::kLockstep;
    o.max_expansions_per_direction = 0;
    o.max_expansions_total = spec.check_expansions;
    if (plan(map, p, o).best) return true;
  }
  return false;
}

}  // namespace

double Mission::length_m() const {
  double total = 0;
  CarState prev = start;
  for (const CarState& w : waypoints) {
    total += std::hypot(w[0] - prev[0], w[1] - prev[1]);
    prev = w;
  }
  return total;
}

std::vector<Mission> sample_missions(const MapSnapshotPtr& map, const KinodynamicCar& car, const MissionSpec& spec) {
  if (spec.missions < 1 || spec.waypoints < 1) throw std::invalid_argument("missions and waypoints must be at least 1");
  if (!(spec.min_leg_m > 0) || !(spec.max_leg_m >= spec.min_leg_m)) {
    throw std::invalid_argument("leg lengths must satisfy 0 < min <= max");
  }
  const FastCollisionChecker fast(map, spec.footprint);
  const bench::StateFilter can_stand = [&](const std::vector<double>& s) {
    return car.is_valid({s[0], s[1], s[2], 0.0});
  };
  constexpr int kDrawsPerWaypoint = 400;
  std::vector<Mission> out;
  for (int m = 0; m < spec.missions; ++m) {
    std::mt19937_64 rng(spec.seed * 1000003ull + static_cast<uint64_t>(m));
    Mission mission;
    mission.index = m;
    const std::vector<double> s = bench::sample_free_state(rng, fast, "kinodynamic_car", can_stand);
    CarState prev = {s[0], s[1], s[2], 0.0};
    while (static_cast<int>(mission.waypoints.size()) < spec.waypoints) {
      bool placed = false;
      for (int draw = 0; draw < kDrawsPerWaypoint && !placed; ++draw) {
        const std::vector<double> w = bench::sample_free_state(rng, fast, "kinodynamic_car", can_stand);
        const double d = std::hypot(w[0] - prev[0], w[1] - prev[1]);
        if (d < spec.min_leg_m || d > spec.max_leg_m) continue;
        const double bearing = std::atan2(w[1] - prev[1], w[0] - prev[0]);
        if (mission.waypoints.empty()) {
          // The start faces its first waypoint (the nearest heading it can stand with).
          const auto start = standing_state(car, s[0], s[1], bearing, 0.0);
          if (!start) continue;
          prev = *start;
        }
        const auto goal = standing_state(car, w[0], w[1], bearing, spec.goal_speed_mps);
        if (!goal || !leg_plannable(map, spec, prev, *goal)) continue;
        if (mission.waypoints.empty()) mission.start = prev;
        mission.waypoints.push_back(*goal);
        // The next leg's check starts here at rest.
        prev = {(*goal)[0], (*goal)[1], (*goal)[2], 0.0};
        placed = true;
      }
      if (!placed) {
        throw std::runtime_error("mission " + std::to_string(m) + ": no plannable waypoint " +
                                 std::to_string(spec.min_leg_m) + ".." + std::to_string(spec.max_leg_m) +
                                 " m from the previous one after " + std::to_string(kDrawsPerWaypoint) + " draws");
      }
    }
    out.push_back(std::move(mission));
  }
  return out;
}

}  // namespace bigha::closed_loop
