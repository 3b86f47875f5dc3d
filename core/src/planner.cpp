// The planner facade: validates a problem, builds the named model and runs BiIgha over it.
#include "bigha/core/planner.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bigha/core/models/obstacle_bound.hpp"
#include "bigha/core/models/registry.hpp"
#include "bigha/core/search/bi_igha.hpp"
#include "bigha/core/search/partial_path.hpp"
#include "bigha/core/search/path_validator.hpp"
#include "bigha/core/search/warm_start.hpp"
#include "bigha/core/vehicle_profile.hpp"
#include "problem_checks.hpp"

namespace bigha {

using plan_checks::E;
using plan_checks::err;
using plan_checks::check_model_limits;
using plan_checks::validate_without_model;

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kNoPathInBudget: return "no_path_in_budget";
    case PlanStatus::kExhausted: return "exhausted";
    case PlanStatus::kStopped: return "stopped";
    case PlanStatus::kInvalidInput: return "invalid_input";
    case PlanStatus::kVertexCap: return "vertex_cap";
  }
  return "?";
}
std::string_view to_string(SearchVariant v) {
  switch (v) {
    case SearchVariant::kIgha: return "igha";
    case SearchVariant::kHybridAStar: return "hastar";
    case SearchVariant::kRestartPerLevel: return "hastar-m";
  }
  return "?";
}
std::optional<SearchVariant> parse_search_variant(std::string_view s) {
  if (s == "igha") return SearchVariant::kIgha;
  if (s == "hastar") return SearchVariant::kHybridAStar;
  if (s == "hastar-m") return SearchVariant::kRestartPerLevel;
  return std::nullopt;
}

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const ModelInfo& m : builtin_models()) names.emplace_back(m.name);
  return names;
}
int model_state_dim(std::string_view model) {
  const ModelInfo* m = find_model(model);
  return m ? static_cast<int>(m->dim) : 0;
}

namespace {

// The one checked conversion between the facade's variant and the search's.
IghaVariant to_igha_variant(SearchVariant v) {
  switch (v) {
    case SearchVariant::kIgha: return IghaVariant::kIgha;
    case SearchVariant::kHybridAStar: return IghaVariant::kHybridAStar;
    case SearchVariant::kRestartPerLevel: return IghaVariant::kRestartPerLevel;
  }
  throw std::invalid_argument("unknown search variant");
}

// The problem's vehicle parameters for model M (checked by validate_without_model: the alternative
// is M's), else M's defaults.
template <class T, class V>
constexpr bool kAlternativeOf = false;
template <class T, class... Ts>
constexpr bool kAlternativeOf<T, std::variant<Ts...>> = (std::is_same_v<T, Ts> || ...);

template <class M>
auto model_params(const PlanProblem& p) {
  using Params = std::decay_t<decltype(std::declval<const M&>().params())>;
  if constexpr (kAlternativeOf<Params, VehicleParams>) {
    if (p.vehicle) {
      if (const Params* q = std::get_if<Params>(&*p.vehicle)) return *q;
    }
  }
  return Params{};
}

// A model constructor's refusal of its parameters (std::invalid_argument), told apart from other
// errors so that plan() reports it as invalid input.
struct ModelParamsError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Builds the named model (known: checked by validate_without_model) and calls f(model).
template <class F>
auto with_model(const MapSnapshotPtr& map, const PlanProblem& p, F&& f) {
  auto r = for_model(p.model, [&]<class M>() {
    std::optional<M> model;
    try {
      model.emplace(map, p.footprint, to_model_state<M>(p.start), to_model_state<M>(p.goal), p.tolerance, model_params<M>(p),
                    p.start_tolerance);
    } catch (const std::invalid_argument& e) {
      throw ModelParamsError(e.what());
    }
    return f(*model);
  });
  if (!r) throw std::invalid_argument("unknown model " + p.model);
  return std::move(*r);
}

// A solution's path fields (PlanSolutionEvent), or a partial path's (PlanPartialPath: no source).
template <class M, class Event>
void fill_path(const BiPath<M>& path, Event& e) {
  e.path.clear();
  e.path.reserve(path.states.size());
  for (const auto& s : path.states) e.path.emplace_back(s.begin(), s.end());
  e.times_s = path.times_s;
  e.pieces = path.pieces;
  e.executable = path.executable;
  e.depth = path.depth;
  e.cost = path.cost;
  if constexpr (requires { e.source; }) e.source = path.source;
}

template <class M, class Event>
PlannedPath<typename M::State> to_planned_path(const Event& e) {
  PlannedPath<typename M::State> p;
  for (const auto& s : e.path) p.states.push_back(to_model_state<M>(s));
  p.times_s = e.times_s;
  p.pieces = e.pieces;
  p.cost = e.cost;
  p.executable = e.executable;
  return p;
}

// The model's own validator on one of its paths; an empty string when it passes. Without
// require_goal (partial paths) the path may end outside the goal region.
template <class M>
std::string check_path(const M& model, const MapSnapshotPtr& map, const PlannedPath<typename M::State>& path,
                       bool allow_bridges, bool require_goal = true) {
  PathValidationOptions o;
  o.allow_bridges = allow_bridges;
  o.require_goal = require_goal;
  const PathValidation v = validate_path(model, map, path, o);
  return v.ok ? std::string() : v.message;
}

// "0.05" rather than "0.050000": the margin and costs in warm-start texts.
std::string short_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// PlanOptions::partial_path, once the search has ended: for a plan without a solution that the
// caller did not stop (planner.hpp).
template <class M>
void add_partial_path(const BiIgha<M>& bi, const M& model, const MapSnapshotPtr& map, PlanResult& r) {
  if (r.status == PlanStatus::kSolved || r.status == PlanStatus::kStopped) {
    r.partial_reason = std::string(to_string(r.status)) + ": a partial path is only for a plan that ended without a solution";
    return;
  }
  PartialPathSearch<M> s = find_partial_path(bi, model, map);
  if (!s.path) {
    r.partial_reason = std::move(s.reason);
    return;
  }
  PlanPartialPath p;
  fill_path(*s.path, p);
  p.braking_states = s.braking_states;
  p.heuristic_start = s.heuristic_start;
  p.heuristic_to_goal = s.heuristic_end;
  p.candidates_tried = s.candidates_tried;
  p.expansions_forward = r.expansions_forward;
  p.expansions_backward = r.expansions_backward;
  r.partial = std::move(p);
}

template <class M>
PlanResult run_search(const M& model, const MapSnapshotPtr& map, const PlanOptions& o, const std::optional<PreviousPath>& previous,
                      const std::function<void(const PlanSolutionEvent&)>& on_solution, const std::atomic<bool>* stop,
                      const std::vector<double>& lcr) {
  BiIghaConfig<M> cfg;
  cfg.planner = o.planner;
  cfg.schedule = o.schedule;
  cfg.search.num_levels = o.num_levels;
  cfg.search.division_factor = o.division_factor;
  cfg.search.level0_cell = o.level0_cell;
  cfg.search.hysteresis = o.hysteresis;
  cfg.search.variant = to_igha_variant(o.variant);
  cfg.search.fixed_level = o.fixed_level;
  cfg.search.termination.caller_stop = stop;
  if (o.deadline_ms > 0) {
    cfg.search.termination.deadline = std::chrono::steady_clock::now() +
                          std::chrono::microseconds(static_cast<int64_t>(o.deadline_ms * 1000.0));
  }
  cfg.max_expansions_per_direction = o.max_expansions_per_direction;
  cfg.max_expansions_total = o.max_expansions_total;
  cfg.max_vertices_total = o.max_vertices;
  for (std::size_t i = 0; i < M::kDim; ++i) cfg.lcr[i] = lcr[i];
  cfg.near_meet = o.near_meet;
  if (o.replay_before_connect) cfg.replay_before_connect = *o.replay_before_connect;
  cfg.max_join_attempts_per_vertex = o.max_join_attempts_per_vertex;
  cfg.max_join_ancestors = o.max_join_ancestors;
  cfg.join_work_share = o.join_work_share;
  cfg.join_work_base_expansions = o.join_work_base_expansions;
  cfg.goal_samples = o.goal_samples;
  cfg.seed = o.seed;

  BiIgha<M> bi(model, cfg);
  std::vector<BiPath<M>> emitted;  // copies for validate_solutions, checked after the search
  bi.set_solution_callback([&](const BiSolutionEvent<M>& ev) {
    if (o.validate_solutions) emitted.push_back(*ev.path);
    if (!on_solution) return;
    PlanSolutionEvent e;
    e.sequence = ev.sequence;
    fill_path(*ev.path, e);
    e.level_forward = ev.level_forward;
    e.level_backward = ev.level_backward;
    e.expansions_forward = ev.expansions_forward;
    e.expansions_backward = ev.expansions_backward;
    e.vertices_forward = ev.vertices_forward;
    e.vertices_backward = ev.vertices_backward;
    e.joins = ev.joins;
    e.elapsed_ms = ev.elapsed_ms;
    on_solution(e);
  });
  // Warm start: the previous path, joined and validated on this map, is solution 0; the searches
  // prune with the replacement bound (1 - margin) x its cost from the first expansion on.
  std::string warm;
  double warm_bound = 0;
  bool warm_emitted = false;
  const auto warm_t0 = std::chrono::steady_clock::now();
  if (previous) {
    WarmStartJoin<M> w = join_previous_path(model, map, previous->states, previous->times_s, kWarmStartOnPathTolerance,
                                            kWarmStartJoinCandidates);
    warm = std::move(w.what);
    if (w.path) {
      warm_bound = w.path->cost * (1.0 - o.warm_start_margin);
      std::string head = "emitted as solution 0 (cost ";
      head += short_number(w.path->cost);
      head += "; ";
      warm.insert(0, head);
      warm += ")";
      bi.set_previous(std::move(*w.path), warm_bound);
      warm_emitted = true;
    }
  }
  const double warm_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - warm_t0).count();
  const bool solved = bi.run();

  PlanResult r;
  r.elapsed_ms = bi.elapsed_ms();
  r.expansions_forward = bi.expansions_forward();
  r.expansions_backward = bi.expansions_backward();
  r.solutions = bi.solutions();
  r.joins = bi.joins();
  for (const BiPath<M>& p : emitted) {
    const std::string err = check_path(model, map, p, o.near_meet == NearMeetMode::kPaper);
    r.validations.push_back({err.empty(), err});
  }
  for (const Igha<M>* s : {bi.forward(), bi.backward()}) {
    if (!s) continue;
    r.vertices += s->num_vertices();
    auto& per_level = s->direction() == Direction::kForward ? r.expansions_per_level_forward
                                                             : r.expansions_per_level_backward;
    per_level = s->expansions_per_level();
  }
  auto hit_cap = [](const Igha<M>* s) { return s && s->end_reason() == IghaEnd::kVertexCap; };
  const bool capped = hit_cap(bi.forward()) || hit_cap(bi.backward());
  const std::string cap_text = "the search reached its cap of " + std::to_string(o.max_vertices) + " vertices (memory)";
  if (solved) {
    r.status = PlanStatus::kSolved;
    if (capped) r.message = cap_text + "; the best solution found is final";
    const auto [cost, path] = bi.best();
    PlanSolutionEvent best;
    best.sequence = r.solutions - 1;
    fill_path(path, best);
    best.expansions_forward = r.expansions_forward;
    best.expansions_backward = r.expansions_backward;
    best.vertices_forward = bi.vertices_forward();
    best.vertices_backward = bi.vertices_backward();
    best.joins = r.joins;
    best.elapsed_ms = r.elapsed_ms;
    r.best = std::move(best);
    if (path.source == SolutionSource::kNearMeet) {
      r.near_meet.emplace_back(path.meet_forward.begin(), path.meet_forward.end());
      r.near_meet.emplace_back(path.meet_backward.begin(), path.meet_backward.end());
    }
  } else if (capped) {
    r.status = PlanStatus::kVertexCap;
    r.message = cap_text + " before it found a path";
  } else if (stop && stop->load()) {
    r.status = PlanStatus::kStopped;
    r.message = "stopped before a solution was found";
  } else {
    // An exhausted direction without a solution: nothing is left to find at the finest resolution.
    const bool exhausted = bi.exhausted();
    r.status = exhausted ? PlanStatus::kExhausted : PlanStatus::kNoPathInBudget;
    r.message = exhausted ? "the search space was exhausted: no path exists at the finest resolution"
                          : "no path found within the expansion or time budget";
  }
  if (o.partial_path) add_partial_path(bi, model, map, r);
  if (previous) {
    r.warm_start = std::move(warm);
    r.warm_start_emitted = warm_emitted;
    r.warm_start_ms = warm_ms;
    if (r.warm_start_emitted && r.best) {
      if (r.best->source == SolutionSource::kPrevious) {
        r.warm_start += "; kept: no solution below ";
        r.warm_start += short_number(warm_bound);
      } else {
        r.warm_start += "; replaced: the best is solution ";
        r.warm_start += std::to_string(r.best->sequence);
        r.warm_start += " (cost ";
        r.warm_start += short_number(r.best->cost);
        r.warm_start += ")";
      }
      r.warm_start += " (margin ";
      r.warm_start += short_number(o.warm_start_margin);
      r.warm_start += ")";
    }
  }
  if (o.record_tree) {
    // Every step-th vertex of both trees together: at most record_tree_max_vertices, none copied twice.
    uint64_t total = 0;
    for (const Igha<M>* s : {bi.forward(), bi.backward()}) total += s ? s->pool().size() : 0;
    const uint64_t cap = o.record_tree_max_vertices;
    const uint64_t step = cap == 0 || total <= cap ? 1 : (total + cap - 1) / cap;
    uint64_t index = 0;
    for (const Igha<M>* s : {bi.forward(), bi.backward()}) {
      if (!s) continue;
      const auto& pool = s->pool();
      for (uint32_t id = 0; id < pool.size(); ++id, ++index) {
        const auto& v = pool[id];
        if (v.parent == kNoVertex || index % step != 0) continue;
        const auto& p = pool[v.parent];
        r.tree.push_back({v.state[0], v.state[1], p.state[0], p.state[1], static_cast<uint8_t>(s->direction()),
                          v.status == VertexStatus::kExpanded});
      }
    }
  }
  return r;
}

}  // namespace

std::string_view to_string(PlanErrorCode c) {
  switch (c) {
    case E::kNone: return "none";
    case E::kNoMap: return "no_map";
    case E::kUnknownModel: return "unknown_model";
    case E::kInvalidState: return "invalid_state";
    case E::kStartOutsideMap: return "start_outside_map";
    case E::kGoalOutsideMap: return "goal_outside_map";
    case E::kStartInCollision: return "start_in_collision";
    case E::kGoalInCollision: return "goal_in_collision";
    case E::kInvalidTolerance: return "invalid_tolerance";
    case E::kInvalidFootprint: return "invalid_footprint";
    case E::kInvalidOption: return "invalid_option";
    case E::kInvalidVehicle: return "invalid_vehicle";
  }
  return "?";
}

PlanError validate_problem(const MapSnapshot& map, const PlanProblem& p, const PlanOptions& o) {
  if (PlanError e = validate_without_model(map, p, o); !e.ok()) return e;
  const MapSnapshotPtr alias(std::shared_ptr<const MapSnapshot>(&map, [](auto*) {}));
  try {
    return with_model(alias, p, [&](const auto& model) { return check_model_limits(model, p); });
  } catch (const ModelParamsError& e) {
    return err(E::kInvalidVehicle, std::string("vehicle: ") + e.what());
  }
}

PlanResult plan(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanOptions& options,
                const std::function<void(const PlanSolutionEvent&)>& on_solution, const std::atomic<bool>* stop) {
  auto invalid = [](PlanError e) {
    PlanResult r;
    r.status = PlanStatus::kInvalidInput;
    r.error = e.code;
    r.message = std::move(e.message);
    return r;
  };
  if (!map) return invalid(err(E::kNoMap, "no map"));
  if (PlanError e = validate_without_model(*map, problem, options); !e.ok()) return invalid(std::move(e));
  try {
    return with_model(map, problem, [&](auto& model) {
      if (PlanError e = check_model_limits(model, problem); !e.ok()) return invalid(std::move(e));
      if (options.heuristic == HeuristicKind::kObstacle) {  // each direction's own target area
        attach_obstacle_heuristics(model, map, problem.footprint, options.planner != PlannerKind::kBackward,
                                   options.planner != PlannerKind::kForward, options.obstacle_heuristic_cache.get());
      }
      // Without an LCR in the options, the built model's: derived from the vehicle's parameters.
      const auto model_lcr = model_default_lcr(model);
      const std::vector<double> lcr = options.lcr.empty() ? std::vector<double>(model_lcr.begin(), model_lcr.end()) : options.lcr;
      return run_search(model, map, options, problem.previous, on_solution, stop, lcr);
    });
  } catch (const ModelParamsError& e) {
    return invalid(err(E::kInvalidVehicle, std::string("vehicle: ") + e.what()));
  }
}

namespace {
// What check_solution and validate_partial_path check before building the model: nothing when fine,
// else the refusal (an obstacle on the start makes state 0, where every path begins, the first
// invalid state).
std::optional<SolutionCheck> check_before_model(const MapSnapshotPtr& map, const PlanProblem& problem,
                                                const std::vector<std::vector<double>>& path) {
  auto refused = [](std::string why) { return SolutionCheck{false, -1, std::move(why)}; };
  if (!map) return refused("no map");
  if (PlanError e = validate_without_model(*map, problem, PlanOptions{}); !e.ok()) {
    if (e.code == PlanErrorCode::kStartInCollision && !path.empty()) return SolutionCheck{false, 0, "state 0: " + e.message};
    return refused("problem: " + e.message);
  }
  for (const auto& s : path) {
    if (s.size() != static_cast<std::size_t>(model_state_dim(problem.model))) return refused("a path state has the wrong size");
  }
  return std::nullopt;
}
}  // namespace

std::string validate_solution(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanSolutionEvent& solution,
                              bool allow_bridges) {
  return check_solution(map, problem, solution, allow_bridges).message;
}

SolutionCheck check_solution(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanSolutionEvent& solution,
                             bool allow_bridges) {
  if (auto early = check_before_model(map, problem, solution.path)) return *early;
  return with_model(map, problem, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    PathValidationOptions o;
    o.allow_bridges = allow_bridges;
    const PathValidation v = validate_path(model, map, to_planned_path<M>(solution), o);
    if (v.ok) return SolutionCheck{true, -1, {}};
    return SolutionCheck{false, static_cast<int64_t>(v.first_invalid_index), v.message};
  });
}

std::string validate_partial_path(const MapSnapshotPtr& map, const PlanProblem& problem, const PlanPartialPath& partial) {
  if (auto early = check_before_model(map, problem, partial.path)) return early->message;
  return with_model(map, problem, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    std::string e = check_path(model, map, to_planned_path<M>(partial), false, false);
    if (!e.empty()) return e;
    const auto stop = model.stop_motion(to_model_state<M>(partial.path.back()));
    if (!stop || stop->states.size() != 1)
      return "state " + std::to_string(partial.path.size() - 1) + ": the vehicle is not at rest there (it would have to brake)";
    return std::string();
  });
}

}  // namespace bigha
