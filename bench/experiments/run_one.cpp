#include "run_one.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "json_line.hpp"
#if BIGHA_EXPERIMENTS_SST
#include "sst_types.hpp"
#endif

namespace bigha::experiments {
namespace {

std::string_view kind_name(PlannerKind k) {
  switch (k) {
    case IGHA_FORWARD: return "forward";
    case IGHA_BACKWARD: return "backward";
    case BI_IGHA: return "bi";
    case HYBRID_ASTAR: return "hastar";
    case HASTAR_M: return "hastar_m";
    case SST: return "sst";
    default: return "unknown";
  }
}

JsonObject header(const LoadedStudy& study, const SystemData& system, const ProblemRow& problem, const Planner& planner) {
  JsonObject j;
  j.add("study", study.study.name())
      .add("system", system.spec->name())
      .add("model", system.spec->model())
      .add("map", problem.map)
      .add("problem", problem.index)
      .add("planner", planner.name())
      .add("kind", std::string(kind_name(planner.kind())))
      .add("hysteresis", planner.hysteresis())
      .add("lcr_scale", planner.lcr_volume_scale() > 0 ? planner.lcr_volume_scale() : 1.0)
      .add("lcr", scaled_lcr(*system.spec, planner))
      .add("fixed_level", planner.fixed_level())
      .add("near_meet", near_meet_label(planner))
      .add("heuristic", planner.heuristic().empty() ? std::string("model") : planner.heuristic())
      .add("budget_per_direction", study.study.max_expansions_per_direction())
      .add("edge_cost", system.spec->edge_cost());
  return j;
}

std::string igha(const LoadedStudy& study, const SystemData& system, const ProblemRow& row, const Planner& planner,
                 const RunInfo& info) {
  const PlanProblem problem = to_plan_problem(*system.spec, row);
  PlanOptions o;
  o.schedule = Schedule::kLockstep;  // reproducible counts
  o.max_expansions_per_direction = study.study.max_expansions_per_direction();
  o.hysteresis = planner.hysteresis();
  o.near_meet = parse_near_meet_mode(planner.near_meet()).value_or(NearMeetMode::kExact);
  o.validate_solutions = true;  // after the search: not in wall_ms
  o.heuristic = parse_heuristic_kind(planner.heuristic()).value_or(HeuristicKind::kModel);
  if (study.study.num_levels() > 0) o.num_levels = study.study.num_levels();
  switch (planner.kind()) {
    case IGHA_FORWARD: o.planner = bigha::PlannerKind::kForward; break;
    case IGHA_BACKWARD: o.planner = bigha::PlannerKind::kBackward; break;
    case BI_IGHA:
      o.planner = bigha::PlannerKind::kBidirectional;
      o.lcr = scaled_lcr(*system.spec, planner);
      break;
    case HYBRID_ASTAR:
      o.planner = bigha::PlannerKind::kForward;
      o.variant = SearchVariant::kHybridAStar;
      o.fixed_level = planner.fixed_level();
      break;
    case HASTAR_M:
      o.planner = bigha::PlannerKind::kForward;
      o.variant = SearchVariant::kRestartPerLevel;
      break;
    default: break;
  }
  std::vector<std::vector<double>> solutions;
  const PlanResult r = plan(system.maps.at(row.map), problem, o, [&](const PlanSolutionEvent& e) {
    solutions.push_back({static_cast<double>(e.expansions_forward), static_cast<double>(e.expansions_backward), e.cost,
                         static_cast<double>(e.level_forward), static_cast<double>(e.level_backward), e.elapsed_ms,
                         static_cast<double>(static_cast<int>(e.source)), e.executable ? 1.0 : 0.0,
                         static_cast<double>(e.depth.forward), static_cast<double>(e.depth.backward),
                         static_cast<double>(e.depth.connection), static_cast<double>(e.vertices_forward),
                         static_cast<double>(e.vertices_backward)});
  });
  int64_t valid = 0;
  std::string first_invalid;  // which emitted path failed first, and why, to diagnose it from the line
  for (std::size_t k = 0; k < r.validations.size(); ++k) {
    const auto& v = r.validations[k];
    valid += v.ok;
    if (!v.ok && first_invalid.empty()) first_invalid = "solution " + std::to_string(k) + ": " + v.message;
  }
  const double inf = std::numeric_limits<double>::infinity();
  JsonObject j = header(study, system, row, planner);
  j.add("status", std::string(to_string(r.status)))
      .add("message", r.message)
      .add("solved", r.best.has_value())
      .add("first_cost", solutions.empty() ? inf : solutions.front()[2])
      .add("best_cost", r.best ? r.best->cost : inf)
      .add("exp_f", r.expansions_forward)
      .add("exp_b", r.expansions_backward)
      .add("vertices", r.vertices)
      .add("wall_ms", r.elapsed_ms)
      .add("levels_f", r.expansions_per_level_forward)
      .add("levels_b", r.expansions_per_level_backward)
      .add("valid_solutions", valid)
      .add("invalid_solutions", static_cast<int64_t>(r.validations.size()) - valid)
      .add("first_invalid", first_invalid)
      .add("join_attempts", r.joins.attempts)
      .add("join_successes", r.joins.successes)
      .add("solutions", solutions)
      .add("commit", info.commit)
      .add("host", info.host);
  return j.str();
}

#if BIGHA_EXPERIMENTS_SST
std::string sst(const LoadedStudy& study, const SystemData& system, const ProblemRow& row, const Planner& planner,
                const RunInfo& info) {
  sst::SstOptions o;
  o.time_limit_s = planner.time_limit_s();
  o.seed = planner.seed() ? planner.seed() : 1;
  const sst::SstOutcome r = sst::run_sst_problem(system.maps.at(row.map), to_plan_problem(*system.spec, row), o);
  std::vector<std::vector<double>> solutions;
  for (const auto& s : r.solutions) solutions.push_back({static_cast<double>(s.propagations), 0.0, s.cost, 0, 0, s.elapsed_ms, 3});
  const double inf = std::numeric_limits<double>::infinity();
  JsonObject j = header(study, system, row, planner);
  j.add("status", r.error.empty() ? (r.solutions.empty() ? "no_path_in_budget" : "solved") : "invalid_input")
      .add("message", r.error)
      .add("solved", !r.solutions.empty())
      .add("first_cost", solutions.empty() ? inf : solutions.front()[2])
      .add("best_cost", solutions.empty() ? inf : solutions.back()[2])
      .add("exp_f", r.propagations)
      .add("exp_b", uint64_t{0})
      .add("vertices", r.vertices)
      .add("wall_ms", r.wall_ms)
      .add("time_limit_s", planner.time_limit_s())
      .add("invalid_replays", r.invalid_replays)
      .add("solutions", solutions)
      .add("commit", info.commit)
      .add("host", info.host);
  return j.str();
}
#endif

}  // namespace

bool planner_available(const Planner& planner) {
#if BIGHA_EXPERIMENTS_SST
  (void)planner;
  return true;
#else
  return planner.kind() != SST;
#endif
}

std::string run_one(const LoadedStudy& study, const SystemData& system, const ProblemRow& problem, const Planner& planner,
                    const RunInfo& info) {
  if (!planner_available(planner)) {
    JsonObject j = header(study, system, problem, planner);
    j.add("status", "skipped").add("message", "built without OMPL").add("solved", false).add("commit", info.commit).add("host", info.host);
    return j.str();
  }
#if BIGHA_EXPERIMENTS_SST
  if (planner.kind() == SST) return sst(study, system, problem, planner, info);
#endif
  return igha(study, system, problem, planner, info);
}

}  // namespace bigha::experiments
