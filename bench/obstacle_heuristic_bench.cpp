// bigha-obstacle-heuristic-bench: what the obstacle-aware heuristic (obstacle_heuristic.hpp) costs to
// build, lazily for one query (a plan's start) and eagerly for the whole map, with its memory, on the
// real maps the study uses (Berlin_0_1024 and race-2 at 0.1 m), for 1, 2 and 4 map cells per node;
// then a replanning loop (the start moving along the first plan's path towards one goal, as a vehicle
// replanning 25 times a second) with the model's heuristic, the obstacle bound built per plan and the
// bound kept across plans (ObstacleHeuristicCache, what the daemon does): milliseconds per plan and to
// the first solution, expansions to the first solution, as medians and ratios.
//
//   bigha-obstacle-heuristic-bench [DATA_DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/obstacle_heuristic.hpp"
#include "bigha/core/obstacle_heuristic_cache.hpp"
#include "bigha/core/planner.hpp"

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void measure(const char* name, const bigha::MapSnapshotPtr& map, const bigha::PoseBox& goal, double sx, double sy) {
  const double r = bigha::Footprint{}.inscribed_radius_m();
  for (const int k : {1, 2, 4}) {
    auto t0 = std::chrono::steady_clock::now();
    const bigha::ObstacleHeuristic lazy(map, goal, r, k);
    const double build_ms = ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    const double d = lazy.distance_m(sx, sy);
    const double query_ms = ms_since(t0);
    const std::size_t lazy_settled = lazy.settled_corners(), lazy_bytes = lazy.memory_bytes();
    const bigha::ObstacleHeuristic eager(map, goal, r, k);
    t0 = std::chrono::steady_clock::now();
    eager.settle_all();
    const double all_ms = ms_since(t0);
    std::printf("%-14s k=%d corners %8zu | build %6.2f ms | start query %7.2f ms (h %.2f m, %zu settled, %.1f MiB) | "
                "whole map %7.2f ms (%zu settled, %.1f MiB)\n",
                name, k, lazy.corners(), build_ms, query_ms, d, lazy_settled, lazy_bytes / 1048576.0, all_ms,
                eager.settled_corners(), eager.memory_bytes() / 1048576.0);
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct LoopFigures {
  double plan_ms = 0, first_ms = 0, first_expansions = 0;
  int solved = 0, plans = 0;
};

// `plans` plans towards `problem.goal`, each starting `step` states further along the first plan's path.
LoopFigures replan_loop(const bigha::MapSnapshotPtr& map, bigha::PlanProblem problem, bigha::PlanOptions o,
                        const std::vector<std::vector<double>>& route, int plans, int step) {
  std::vector<double> plan_ms, first_ms, first_exp;
  LoopFigures f;
  for (int i = 0; i < plans && static_cast<std::size_t>(i * step) < route.size(); ++i) {
    problem.start = route[static_cast<std::size_t>(i * step)];
    const auto t0 = std::chrono::steady_clock::now();
    double first = -1, first_e = 0;
    const bigha::PlanResult r = bigha::plan(map, problem, o, [&](const bigha::PlanSolutionEvent& e) {
      if (first < 0) first = ms_since(t0), first_e = static_cast<double>(e.expansions_forward + e.expansions_backward);
    });
    plan_ms.push_back(ms_since(t0));
    ++f.plans;
    if (first >= 0) first_ms.push_back(first), first_exp.push_back(first_e), ++f.solved;
  }
  f.plan_ms = median(plan_ms);
  f.first_ms = median(first_ms);
  f.first_expansions = median(first_exp);
  return f;
}

void replanning(const char* name, const bigha::MapSnapshotPtr& map, const bigha::PlanProblem& problem) {
  bigha::PlanOptions o;
  o.max_expansions_per_direction = 5000;  // the closed loop's budget
  bigha::PlanOptions long_run = o;
  long_run.max_expansions_per_direction = 50000;
  const bigha::PlanResult first = bigha::plan(map, problem, long_run);
  if (!first.best) {
    std::printf("%-14s replanning: no first path (%s)\n", name, first.message.c_str());
    return;
  }
  const auto& route = first.best->path;
  const int plans = 25, step = std::max<int>(1, static_cast<int>(route.size() / 2 / plans));
  for (const auto planner : {bigha::PlannerKind::kForward, bigha::PlannerKind::kBidirectional}) {
    o.planner = planner;
    o.heuristic = bigha::HeuristicKind::kModel;
    o.obstacle_heuristic_cache.reset();
    const LoopFigures model = replan_loop(map, problem, o, route, plans, step);
    o.heuristic = bigha::HeuristicKind::kObstacle;
    const LoopFigures per_plan = replan_loop(map, problem, o, route, plans, step);
    o.obstacle_heuristic_cache = std::make_shared<bigha::ObstacleHeuristicCache>(64u << 20, 8);
    const LoopFigures cached = replan_loop(map, problem, o, route, plans, step);
    const char* p = planner == bigha::PlannerKind::kForward ? "forward" : "bi";
    const auto row = [&](const char* h, const LoopFigures& f) {
      std::printf("%-14s %-7s %-17s solved %2d/%2d | plan %7.2f ms (x%.2f) | first %7.2f ms (x%.2f) | first after %6.0f expansions (x%.2f)\n",
                  name, p, h, f.solved, f.plans, f.plan_ms, f.plan_ms / model.plan_ms, f.first_ms,
                  f.first_ms / model.first_ms, f.first_expansions, f.first_expansions / model.first_expansions);
    };
    row("model", model);
    row("obstacle", per_plan);
    row("obstacle+cache", cached);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : BIGHA_DATA_DIR;
  using bigha::MapSnapshot;
  // Problem 0 of each stored set (bench/problems): R3 on Berlin_0_1024, R4 on race-2; goal box 2 m x 2 m.
  const auto berlin = MapSnapshot::build(bigha::load_map(data + "/maps/street/Berlin_0_1024.map", 0.1), "berlin");
  measure("Berlin_0_1024", berlin, bigha::PoseBox(35.468, 45.077, 0.871, 2, 2, 0.2), 57.218, 82.354);
  const auto race = MapSnapshot::build(bigha::load_map(data + "/maps/offroad/race-2.npy", 0.1), "race-2");
  measure("race-2", race, bigha::PoseBox(5.119, 36.074, 1.509, 2, 2, 0.2), 40.220, 27.964);
  std::printf("\nreplanning: 25 plans of 5000 expansions per direction, the start moving along the first path; medians, ratios to model\n");
  bigha::PlanProblem p;
  p.model = "kinematic_car";
  p.start = {57.218, 82.354, -0.567};
  p.goal = {35.468, 45.077, 0.871};
  replanning("Berlin_0_1024", berlin, p);
  p.model = "kinodynamic_car";
  p.start = {40.220, 27.964, -0.592, 2.187};
  p.goal = {5.119, 36.074, 1.509, 2.678};
  p.tolerance.speed_mps = 1.0;
  replanning("race-2", race, p);
  return 0;
}
