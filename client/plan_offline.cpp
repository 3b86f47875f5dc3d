#include "plan_offline.hpp"

#include "json_text.hpp"
#include "path_json.hpp"

#include <cstdio>
#include <iostream>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/render.hpp"

namespace bigha::cli {
void print_solution(const PlanSolutionEvent& e, const std::string& model, bool json) {
  if (json) {
    std::printf(
        "{\"event\":\"solution\",\"sequence\":%u,\"cost\":%.6f,\"source\":\"%s\",\"expansions\":%llu,"
        "\"expansions_forward\":%llu,\"expansions_backward\":%llu,\"level\":%d,\"level_forward\":%d,"
        "\"level_backward\":%d,\"path_states\":%zu,\"executable\":%s,\"depth\":%u,\"depth_forward\":%u,"
        "\"depth_backward\":%u,\"depth_connection\":%u,\"vertices_forward\":%llu,\"vertices_backward\":%llu,"
        "\"join_attempts\":%llu,\"join_successes\":%llu,\"elapsed_ms\":%.3f}\n",
        e.sequence, e.cost, std::string(to_string(e.source)).c_str(),
        static_cast<unsigned long long>(e.expansions_forward + e.expansions_backward),
        static_cast<unsigned long long>(e.expansions_forward), static_cast<unsigned long long>(e.expansions_backward),
        std::max(e.level_forward, e.level_backward), e.level_forward, e.level_backward, e.path.size(),
        e.executable ? "true" : "false", e.depth.total(), e.depth.forward, e.depth.backward, e.depth.connection,
        static_cast<unsigned long long>(e.vertices_forward), static_cast<unsigned long long>(e.vertices_backward),
        static_cast<unsigned long long>(e.joins.attempts), static_cast<unsigned long long>(e.joins.successes),
        e.elapsed_ms);
  } else {
    std::printf("solution %u: cost %.3f %s via %s%s, expansions %llu (forward %llu, backward %llu), levels F%d/B%d, %zu states, %.1f ms\n",
                e.sequence + 1, e.cost, cost_unit(model), std::string(to_string(e.source)).c_str(),
                e.executable ? "" : " (bridged: not executable)",
                static_cast<unsigned long long>(e.expansions_forward + e.expansions_backward),
                static_cast<unsigned long long>(e.expansions_forward),
                static_cast<unsigned long long>(e.expansions_backward), e.level_forward, e.level_backward,
                e.path.size(), e.elapsed_ms);
  }
  std::fflush(stdout);
}

void print_done(const PlanResult& r, bool json) {
  const unsigned long long total = r.expansions_forward + r.expansions_backward;
  if (json) {
    std::printf("{\"event\":\"done\",\"status\":\"%s\",\"expansions\":%llu,\"expansions_forward\":%llu,"
                "\"expansions_backward\":%llu,\"solutions\":%u,\"best_cost\":%s,\"join_attempts\":%llu,"
                "\"join_successes\":%llu,\"elapsed_ms\":%.3f,\"message\":\"%s\"}\n",
                std::string(to_string(r.status)).c_str(), total, static_cast<unsigned long long>(r.expansions_forward),
                static_cast<unsigned long long>(r.expansions_backward), r.solutions,
                r.best ? std::to_string(r.best->cost).c_str() : "null", static_cast<unsigned long long>(r.joins.attempts),
                static_cast<unsigned long long>(r.joins.successes), r.elapsed_ms, json_escape(r.message).c_str());
  } else {
    std::printf("done: %s, %u solution(s), best cost %s, %llu expansions, %.1f ms%s%s\n",
                std::string(to_string(r.status)).c_str(), r.solutions,
                r.best ? std::to_string(r.best->cost).c_str() : "none", total, r.elapsed_ms,
                r.message.empty() ? "" : ": ", r.message.c_str());
  }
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
      std::fprintf(stderr, "bigha: %s\n", e.what());
      return 1;
    }
    map_name = a.map_path;
    if (!a.have_start || !a.have_goal) {
      std::fprintf(stderr, "bigha: --start and --goal are required with --map\n");
      return 2;
    }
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
    std::fprintf(stderr, "bigha: %s: %s\n", map_name.c_str(), e.what());
    return 1;
  }
  if (std::string err = validate_problem(*map, a.problem, a.options); !err.empty()) {
    std::fprintf(stderr, "bigha: %s\n", err.c_str());
    return 1;
  }
  if (!a.json) {
    std::printf("planning %s on %s (%dx%d cells, %.3f m/cell), planner %s, schedule %s, near-meet %s\n",
                a.problem.model.c_str(), map_name.c_str(), map->grid.width, map->grid.height, map->grid.resolution_m,
                std::string(to_string(a.options.planner)).c_str(), std::string(to_string(a.options.schedule)).c_str(),
                std::string(to_string(a.options.near_meet)).c_str());
  }
  a.options.record_tree = !a.png_path.empty();
  const std::string model = a.problem.model;
  const bool json = a.json;
  const PlanResult r = plan(map, a.problem, a.options, [&](const PlanSolutionEvent& e) { print_solution(e, model, json); });
  print_done(r, a.json);
  if (!a.path_out.empty()) {
    if (!r.best) {
      std::fprintf(stderr, "bigha: --path-out %s: no path to write (%s)\n", a.path_out.c_str(), std::string(to_string(r.status)).c_str());
    } else {
      try {
        write_path_json(a.path_out, a.problem.model, *r.best);
        if (!a.json) std::printf("wrote %s\n", a.path_out.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bigha: %s\n", e.what());
        return 1;
      }
    }
  }
  if (!a.png_path.empty()) {
    try {
      write_plan_png(a.png_path, *map, a.problem, r,
                     std::string(to_string(a.options.planner)) + " " + a.problem.model + " on " + map_name);
      if (!a.json) std::printf("wrote %s\n", a.png_path.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bigha: %s\n", e.what());
      return 1;
    }
  }
  return r.status == PlanStatus::kSolved ? 0 : 3;
}

}  // namespace bigha::cli
