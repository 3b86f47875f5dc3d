// bigha-obstacle-heuristic-bench: what the obstacle-aware heuristic (obstacle_heuristic.hpp) costs to
// build, lazily for one query (a plan's start) and eagerly for the whole map, with its memory, on the
// real maps the study uses (Berlin_0_1024 and race-2 at 0.1 m), for 1, 2 and 4 map cells per node.
//
//   bigha-obstacle-heuristic-bench [DATA_DIR]
#include <chrono>
#include <cstdio>
#include <string>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/obstacle_heuristic.hpp"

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

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : BIGHA_DATA_DIR;
  using bigha::MapSnapshot;
  // Problem 0 of each stored set (bench/problems): R3 on Berlin_0_1024, R4 on race-2; goal box 2 m x 2 m.
  const auto berlin = MapSnapshot::build(bigha::load_map(data + "/maps/street/Berlin_0_1024.map", 0.1), "berlin");
  measure("Berlin_0_1024", berlin, bigha::PoseBox(35.468, 45.077, 0.871, 2, 2, 0.2), 57.218, 82.354);
  const auto race = MapSnapshot::build(bigha::load_map(data + "/maps/offroad/race-2.npy", 0.1), "race-2");
  measure("race-2", race, bigha::PoseBox(5.119, 36.074, 1.509, 2, 2, 0.2), 40.220, 27.964);
  return 0;
}
