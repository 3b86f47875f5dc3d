#include "plan_offline.hpp"

#include "events.hpp"
#include "path_json.hpp"

#include <cstdio>
#include <iostream>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/render.hpp"

namespace bigha::cli {
void print_solution(const PlanSolutionEvent& e, const std::string& model, bool json, bool with_path) {
  if (json) {
    emit(solution_event(e, model, with_path));
    return;
  }
  std::printf("solution %u: cost %.3f %s via %s%s, expansions %llu (forward %llu, backward %llu), levels F%d/B%d, %zu states, %.1f ms\n",
              e.sequence + 1, e.cost, cost_unit(model), std::string(to_string(e.source)).c_str(),
              e.executable ? "" : " (bridged: not executable)",
              static_cast<unsigned long long>(e.expansions_forward + e.expansions_backward),
              static_cast<unsigned long long>(e.expansions_forward),
              static_cast<unsigned long long>(e.expansions_backward), e.level_forward, e.level_backward,
              e.path.size(), e.elapsed_ms);
  std::fflush(stdout);
}

void print_partial(const PlanPartialPath& p, const std::string& model, bool json, bool with_path) {
  if (json) {
    emit(partial_event(p, model, with_path));
    return;
  }
  std::printf("partial path (not a solution: it does not reach the goal region): cost %.3f %s, %zu states (%u braking to "
              "rest), heuristic to the goal %.3f %s (from %.3f at the start)\n",
              p.cost, cost_unit(model), p.path.size(), p.braking_states, p.heuristic_to_goal, cost_unit(model),
              p.heuristic_start);
  std::fflush(stdout);
}

void print_done(const PlanResult& r, bool json) {
  if (json) {
    emit(done_event(r));
    return;
  }
  std::printf("done: %s, %u solution(s), best cost %s, %llu expansions, %.1f ms%s%s\n",
              std::string(to_string(r.status)).c_str(), r.solutions,
              r.best ? std::to_string(r.best->cost).c_str() : "none",
              static_cast<unsigned long long>(r.expansions_forward + r.expansions_backward), r.elapsed_ms,
              r.message.empty() ? "" : ": ", r.message.c_str());
  std::fflush(stdout);
}

int run_offline_plan(PlanArgs a) {
  GridMap grid;
  std::string map_name;
  if (!a.map_path.empty()) {
    try {
      grid = load_map(a.map_path, a.resolution_m);
      grid.allow_unknown = a.allow_unknown;
    } catch (const std::exception& e) {
      return fail(a.json, kExitInput, e.what());
    }
    map_name = a.map_path;
    if (!a.have_start || !a.have_goal) return fail(a.json, kExitUsage, "--start and --goal are required with --map");
  } else {
    // The embedded default: a generated map and its known demo problem, no files needed.
    const uint64_t seed = 7;
    DemoProblem demo;
    if (a.builtin_map == "terrain") {
      grid = generate_terrain_map(seed);
      demo = terrain_demo_problem();
    } else {
      grid = generate_city_map(seed);
      demo = city_demo_problem(seed);
    }
    map_name = "generated " + a.builtin_map + " map (seed 7)";
    auto fit = [&](std::vector<double> s) {
      s.resize(static_cast<std::size_t>(model_state_dim(a.problem.model)), 0.0);
      return s;
    };
    if (!a.have_start) a.problem.start = fit(demo.start);
    if (!a.have_goal) a.problem.goal = fit(demo.goal);
  }
  MapSnapshotPtr map;
  try {
    map = MapSnapshot::build(std::move(grid), map_name);
  } catch (const std::exception& e) {
    return fail(a.json, kExitInput, map_name + ": " + e.what());
  }
  if (PlanError err = validate_problem(*map, a.problem, a.options); !err.ok()) {
    return fail(a.json, kExitInput, err.message);
  }
  if (!a.json) {
    const std::string vehicle = a.vehicle_name.empty() ? std::string() : " (vehicle " + a.vehicle_name + ")";
    std::printf("planning %s%s on %s (%dx%d cells, %.3f m/cell), planner %s, schedule %s, near-meet %s\n",
                a.problem.model.c_str(), vehicle.c_str(), map_name.c_str(), map->grid.width, map->grid.height, map->grid.resolution_m,
                std::string(to_string(a.options.planner)).c_str(), std::string(to_string(a.options.schedule)).c_str(),
                std::string(to_string(a.options.near_meet)).c_str());
  }
  a.options.record_tree = !a.png_path.empty();
  const std::string model = a.problem.model;
  const bool json = a.json, with_path = a.json_path;
  const PlanResult r =
      plan(map, a.problem, a.options, [&](const PlanSolutionEvent& e) { print_solution(e, model, json, with_path); });
  if (r.partial) print_partial(*r.partial, model, json, with_path);
  print_done(r, a.json);
  if (!a.json && !r.partial_reason.empty()) std::printf("no partial path: %s\n", r.partial_reason.c_str());
  if (!a.json && !r.warm_start.empty()) std::printf("warm start: %s (%.2f ms)\n", r.warm_start.c_str(), r.warm_start_ms);
  if (!a.path_out.empty()) {
    if (!r.best && !r.partial) {
      fail(a.json, kExitNoPath, "--path-out " + a.path_out + ": no path to write (" + std::string(to_string(r.status)) + ")");
    } else {
      try {
        // Without a solution, --partial-path's path, marked partial (it does not reach the goal).
        if (r.best) write_path_json(a.path_out, a.problem.model, *r.best);
        else write_path_json(a.path_out, a.problem.model, *r.partial);
        if (!a.json) std::printf("wrote %s%s\n", a.path_out.c_str(), r.best ? "" : " (the partial path)");
      } catch (const std::exception& e) {
        return fail(a.json, kExitInput, e.what());
      }
    }
  }
  if (!a.png_path.empty()) {
    try {
      write_plan_png(a.png_path, *map, a.problem, r,
                     std::string(to_string(a.options.planner)) + " " + a.problem.model + " on " + map_name);
      if (!a.json) std::printf("wrote %s\n", a.png_path.c_str());
    } catch (const std::exception& e) {
      return fail(a.json, kExitInput, e.what());
    }
  }
  return r.status == PlanStatus::kSolved ? kExitOk : kExitNoPath;
}

}  // namespace bigha::cli
