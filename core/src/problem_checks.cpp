// The planner facade's problem checks (problem_checks.hpp), apart from planning itself (planner.cpp).
#include "problem_checks.hpp"

#include <cmath>
#include <sstream>

#include "bigha/core/collision.hpp"
#include "bigha/core/models/model_info.hpp"
#include "bigha/core/vehicle_profile.hpp"

namespace bigha::plan_checks {

std::string describe(const std::vector<double>& s) {
  std::ostringstream o;
  o << "(";
  for (std::size_t i = 0; i < s.size(); ++i) o << (i ? ", " : "") << s[i];
  o << ")";
  return o.str();
}

namespace {

PlanError check_tolerances(const PlanProblem& p) {
  const GoalTolerance& t = p.tolerance;
  if (!(t.along_track_m > 0 && t.cross_track_m > 0 && t.heading_rad > 0 && t.speed_mps > 0) ||
      !std::isfinite(t.along_track_m) || !std::isfinite(t.cross_track_m) || !std::isfinite(t.heading_rad) ||
      std::isnan(t.speed_mps)) {
    return err(E::kInvalidTolerance, "goal tolerances must be positive finite numbers (along_track_m, cross_track_m "
                                     "in m, heading_rad in rad; speed_mps in m/s may be infinite)");
  }
  // Bounds that keep the hot path finite (found by fuzzing): a region bound of huge tolerances
  // overflows, and a needle-thin footprint splits into billions of collision pieces.
  if (t.along_track_m > 1e4 || t.cross_track_m > 1e4)
    return err(E::kInvalidTolerance, "goal position tolerances (along_track_m, cross_track_m) must be at most 10000 m");
  if (t.heading_rad > kTwoPi)
    return err(E::kInvalidTolerance, "goal heading tolerance (heading_rad) must be at most 2 pi rad (pi already accepts any heading)");
  const StartTolerance& st = p.start_tolerance;
  for (double v : {st.along_track_m, st.cross_track_m, st.heading_rad, st.speed_mps}) {
    if (!(v >= 0) || !std::isfinite(v)) {
      return err(E::kInvalidTolerance, "start tolerances must be finite and >= 0 (along_track_m, cross_track_m in m, "
                                       "heading_rad in rad, speed_mps in m/s; 0 = the exact start state)");
    }
  }
  if (st.along_track_m > 1e4 || st.cross_track_m > 1e4)
    return err(E::kInvalidTolerance, "start position tolerances (along_track_m, cross_track_m) must be at most 10000 m");
  if (st.heading_rad > kTwoPi) return err(E::kInvalidTolerance, "start heading tolerance (heading_rad) must be at most 2 pi rad");
  // The one footprint check (collision.hpp), as for vehicle profiles and the service.
  if (const auto e = footprint_problem(p.footprint)) {
    std::string m = "footprint ";
    m += e->text();
    return err(E::kInvalidFootprint, std::move(m));
  }
  return {};
}

PlanError check_vehicle(const PlanProblem& p) {
  if (!p.vehicle) return {};
  const std::string_view for_model = vehicle_model(*p.vehicle);
  if (for_model != p.model)
    return err(E::kInvalidVehicle, "vehicle parameters are for " + std::string(for_model) + ", the problem's model is " + p.model);
  if (const auto e = check_vehicle_params(*p.vehicle)) return err(E::kInvalidVehicle, "vehicle " + e->field + ": " + e->message);
  return {};
}

PlanError check_options(const PlanOptions& o, const std::string& model, std::size_t n) {
  const std::string dim = std::to_string(n);
  if (o.num_levels < 1 || o.num_levels > kMaxLevels)
    return err(E::kInvalidOption, "num_levels (levels) must be in 1.." + std::to_string(kMaxLevels) + ", got " + std::to_string(o.num_levels));
  if (!(o.division_factor > 1.0) || !std::isfinite(o.division_factor)) return err(E::kInvalidOption, "division_factor must be > 1");
  if (!o.level0_cell.empty() && o.level0_cell.size() != n)
    return err(E::kInvalidOption, "level0_cell needs " + dim + " values for " + model);
  for (double c : o.level0_cell)
    if (!(c > 0) || !std::isfinite(c)) return err(E::kInvalidOption, "level0_cell values must be positive (state units)");
  if (!o.lcr.empty() && o.lcr.size() != n)
    return err(E::kInvalidOption, "lcr needs " + dim + " values for " + model + ", got " + std::to_string(o.lcr.size()));
  for (double c : o.lcr)
    if (!(c > 0) || !std::isfinite(c)) return err(E::kInvalidOption, "lcr values must be positive (state units: m, rad, m/s)");
  if (o.hysteresis < -1) return err(E::kInvalidOption, "hysteresis must be a count of pops >= 0, or -1 for infinity");
  if (!(o.deadline_ms >= 0) || !std::isfinite(o.deadline_ms)) return err(E::kInvalidOption, "deadline_ms must be >= 0 ms");
  if (o.variant == SearchVariant::kHybridAStar && (o.fixed_level < 0 || o.fixed_level >= o.num_levels))
    return err(E::kInvalidOption, "fixed_level must be a level in 0..num_levels-1 (0.." + std::to_string(o.num_levels - 1) +
                                      "), got " + std::to_string(o.fixed_level));
  if (o.variant != SearchVariant::kIgha && o.planner == PlannerKind::kBidirectional)
    return err(E::kInvalidOption, "variant: the hastar and hastar-m variants run one direction: use planner forward or backward");
  if (o.max_join_attempts_per_vertex < 1 || o.max_join_attempts_per_vertex > 1000)
    return err(E::kInvalidOption, "max_join_attempts_per_vertex must be in 1..1000");
  if (o.max_join_ancestors < 0 || o.max_join_ancestors > 100) return err(E::kInvalidOption, "max_join_ancestors must be in 0..100");
  if (!(o.join_work_share >= 0) || !std::isfinite(o.join_work_share) || !(o.join_work_base_expansions >= 0) ||
      !std::isfinite(o.join_work_base_expansions))
    return err(E::kInvalidOption, "join_work_share and join_work_base_expansions must be finite numbers >= 0");
  if (!(o.warm_start_margin >= 0 && o.warm_start_margin < 1))
    return err(E::kInvalidOption, "warm_start_margin must be in [0, 1) (a fraction of the previous path's cost)");
  if (o.goal_samples < 0 || o.goal_samples > 254)
    return err(E::kInvalidOption, "goal_samples must be in 0..254, got " + std::to_string(o.goal_samples));
  return {};
}

}  // namespace

PlanError validate_without_model(const MapSnapshot& map, const PlanProblem& p, const PlanOptions& o) {
  const ModelInfo* info = find_model(p.model);
  if (!info) {
    std::string known;
    for (const auto& name : model_names()) known += (known.empty() ? "" : ", ") + name;
    return err(E::kUnknownModel, "unknown model '" + p.model + "' (known: " + known + ")");
  }
  const std::size_t n = info->dim;
  const std::string dim = std::to_string(n);
  if (p.start.size() != n)
    return err(E::kInvalidState, "start needs " + dim + " values for " + p.model + ", got " + std::to_string(p.start.size()));
  if (p.goal.size() != n)
    return err(E::kInvalidState, "goal needs " + dim + " values for " + p.model + ", got " + std::to_string(p.goal.size()));
  for (double v : p.start)
    if (!std::isfinite(v)) return err(E::kInvalidState, "start " + describe(p.start) + " holds a non-finite number");
  for (double v : p.goal)
    if (!std::isfinite(v)) return err(E::kInvalidState, "goal " + describe(p.goal) + " holds a non-finite number");
  for (std::size_t i = 0; i < n; ++i) {
    if (info->state_units[i] != "rad") continue;
    for (const auto* s : {&p.start, &p.goal}) {
      if (std::abs((*s)[i]) > kMaxStateAngleRad) {
        std::ostringstream m;
        m << (s == &p.start ? "start" : "goal") << " " << info->state_names[i] << " = " << (*s)[i]
          << " rad is outside -" << kMaxStateAngleRad << ".." << kMaxStateAngleRad << " rad";
        return err(E::kInvalidState, m.str());
      }
    }
  }
  if (PlanError e = check_tolerances(p); !e.ok()) return e;
  if (PlanError e = check_vehicle(p); !e.ok()) return e;
  const GridMap& g = map.grid;
  auto where = [&](bool start, const std::vector<double>& s) -> PlanError {
    const char* what = start ? "start" : "goal";
    if (!g.contains(s[0], s[1])) {
      std::ostringstream m;
      m << what << " (" << s[0] << ", " << s[1] << ") m is outside the map, which spans x " << g.origin_x_m << ".."
        << g.origin_x_m + g.width_m() << " m and y " << g.origin_y_m << ".." << g.origin_y_m + g.height_m() << " m";
      return err(start ? E::kStartOutsideMap : E::kGoalOutsideMap, m.str());
    }
    const bool free = !info->uses_footprint ? g.is_free_point(s[0], s[1])
                                           : FastCollisionChecker(std::shared_ptr<const MapSnapshot>(&map, [](auto*) {}),
                                                                  p.footprint)
                                                 .is_free(s[0], s[1], s[2]);
    if (!free) {
      return err(start ? E::kStartInCollision : E::kGoalInCollision,
                 std::string(what) + " " + describe(s) + " is in collision with the map (the footprint touches an obstacle)");
    }
    return {};
  };
  if (PlanError e = where(true, p.start); !e.ok()) return e;
  if (PlanError e = where(false, p.goal); !e.ok()) return e;
  return check_options(o, p.model, n);
}

}  // namespace bigha::plan_checks
