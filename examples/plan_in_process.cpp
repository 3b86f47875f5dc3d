// Plans in-process with bigha::core: a kinematic car through the generated city map (no files), every
// improved solution printed as it is found, then the best path's first and last states.
#include <cstdio>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/planner.hpp"

int main() {
  const uint64_t seed = 7;
  const bigha::MapSnapshotPtr map = bigha::MapSnapshot::build(bigha::generate_city_map(seed), "city");
  const bigha::DemoProblem demo = bigha::city_demo_problem(seed);

  bigha::PlanProblem problem;  // kinematic_car (x, y, theta) in the map's frame: metres, radians
  problem.start = demo.start;
  problem.goal = demo.goal;
  bigha::PlanOptions options;  // Bi-IGHA*, exact near-meet connections: every path is drivable
  options.max_expansions_per_direction = 20000;
  if (const bigha::PlanError error = bigha::validate_problem(*map, problem, options); !error.ok()) {
    std::fprintf(stderr, "plan_in_process: %s (%s)\n", error.message.c_str(), std::string(bigha::to_string(error.code)).c_str());
    return 1;
  }
  const bigha::PlanResult result = bigha::plan(map, problem, options, [](const bigha::PlanSolutionEvent& e) {
    std::printf("solution %u: cost %.3f m after %llu expansions\n", e.sequence + 1, e.cost,
                static_cast<unsigned long long>(e.expansions_forward + e.expansions_backward));
  });
  if (!result.best) {
    std::printf("no path: %s\n", std::string(bigha::to_string(result.status)).c_str());
    return 3;
  }
  const auto& path = result.best->path;
  std::printf("best cost %.3f m, %zu states from (%.2f, %.2f, %.3f) to (%.2f, %.2f, %.3f)\n", result.best->cost,
              path.size(), path.front()[0], path.front()[1], path.front()[2], path.back()[0], path.back()[1],
              path.back()[2]);
  // The contract every emitted path keeps: starts at the start, drivable, collision free, true cost.
  if (const std::string why = bigha::validate_solution(map, problem, *result.best); !why.empty()) {
    std::fprintf(stderr, "plan_in_process: the path does not validate: %s\n", why.c_str());
    return 1;
  }
  return 0;
}
