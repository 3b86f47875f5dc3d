// The daemon's cache of obstacle heuristics (obstacle_heuristic_cache.hpp): one bound per (map
// snapshot, target area, radius, node size), shared by plans and threads, bounded by bytes and
// entries, and a plan that uses it finds exactly what a plan that builds its own finds.
#include <gtest/gtest.h>

#include <set>
#include <thread>
#include <vector>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/obstacle_heuristic_cache.hpp"
#include "bigha/core/planner.hpp"

namespace bigha {
namespace {

MapSnapshotPtr city(uint64_t version = 1) {
  static const GridMap grid = generate_city_map(3);
  return MapSnapshot::build(grid, "city", version);
}

const PoseBox kGoal(50.0, 50.0, 0.0, 1.0, 0.5, 0.3);

TEST(ObstacleHeuristicCache, TheSameArgumentsGiveTheSameBoundAndOthersAnother) {
  const MapSnapshotPtr map = city();
  ObstacleHeuristicCache cache(64u << 20, 8);
  const ObstacleHeuristicPtr a = cache.get(map, kGoal, 0.8, 2);
  EXPECT_EQ(cache.get(map, kGoal, 0.8, 2), a);
  // The heading band plays no part in the bound: the same entry.
  EXPECT_EQ(cache.get(map, PoseBox(50.0, 50.0, 0.0, 1.0, 0.5, 3.0), 0.8, 2), a);
  EXPECT_NE(cache.get(map, PoseBox(50.1, 50.0, 0.0, 1.0, 0.5, 0.3), 0.8, 2), a);  // another goal
  EXPECT_NE(cache.get(map, kGoal, 0.9, 2), a);                                    // another radius
  EXPECT_NE(cache.get(map, kGoal, 0.8, 3), a);                                    // another node size
  EXPECT_NE(cache.get(city(), kGoal, 0.8, 2), a);                                 // another snapshot
  const auto s = cache.stats();
  EXPECT_EQ(s.hits, 2u);
  EXPECT_EQ(s.misses, 5u);
  EXPECT_EQ(s.entries, 5u);
}

TEST(ObstacleHeuristicCache, TheLeastRecentlyUsedEntryLeavesFirst) {
  const MapSnapshotPtr map = city();
  ObstacleHeuristicCache cache(64u << 20, 2);
  const auto a = cache.get(map, kGoal, 0.8, 2);
  const auto b = cache.get(map, kGoal, 0.9, 2);
  EXPECT_EQ(cache.get(map, kGoal, 0.8, 2), a);  // a is now the most recent
  cache.get(map, kGoal, 1.0, 2);                // evicts b
  EXPECT_EQ(cache.get(map, kGoal, 0.8, 2), a);
  EXPECT_NE(cache.get(map, kGoal, 0.9, 2), b);  // rebuilt
  EXPECT_EQ(cache.stats().evictions, 2u);
  EXPECT_LE(cache.stats().entries, 2u);
}

TEST(ObstacleHeuristicCache, StaysWithinItsBytesAndKeepsNothingLargerThanThem) {
  const MapSnapshotPtr map = city();
  const std::size_t one = ObstacleHeuristic(map, kGoal, 0.8, 2).memory_bytes();
  ObstacleHeuristicCache small(one / 2, 8);
  const auto a = small.get(map, kGoal, 0.8, 2);
  EXPECT_NE(small.get(map, kGoal, 0.8, 2), a);  // never kept
  EXPECT_EQ(small.stats().entries, 0u);
  ObstacleHeuristicCache two(2 * one + one / 2, 8);
  for (double r : {0.8, 0.9, 1.0, 1.1}) two.get(map, kGoal, r, 2);
  EXPECT_LE(two.stats().entries, 2u);
  EXPECT_LE(two.stats().bytes, two.max_bytes());
}

TEST(ObstacleHeuristicCache, SupersededVersionsAreDropped) {
  ObstacleHeuristicCache cache(64u << 20, 8);
  const MapSnapshotPtr v1 = city(1), v2 = city(2);
  cache.get(v1, kGoal, 0.8, 2);
  const auto b = cache.get(v2, kGoal, 0.8, 2);
  cache.keep_only_snapshot("other", nullptr);
  EXPECT_EQ(cache.stats().entries, 2u);
  cache.keep_only_snapshot("city", v2.get());
  EXPECT_EQ(cache.stats().entries, 1u);
  EXPECT_EQ(cache.get(v2, kGoal, 0.8, 2), b);
}

// Threads asking at once share one bound, and reading it while others settle it is safe (TSan).
TEST(ObstacleHeuristicCache, ConcurrentPlansShareOneBound) {
  const MapSnapshotPtr map = city();
  ObstacleHeuristicCache cache(64u << 20, 8);
  std::vector<ObstacleHeuristicPtr> got(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      got[i] = cache.get(map, kGoal, 0.8, 2);
      for (int k = 0; k < 200; ++k) got[i]->distance_m(5.0 + 0.2 * k + i, 5.0 + 0.1 * k);
      (void)cache.stats();
    });
  }
  for (auto& t : threads) t.join();
  // A thread that built one while another kept its own gets the kept one: all share a single bound.
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
  EXPECT_EQ(cache.get(map, kGoal, 0.8, 2), got[0]);
  EXPECT_EQ(cache.stats().entries, 1u);
}

// The bound a plan gets from the cache is the one it would build: the same solutions, expansions and
// costs, with the cache cold, warm, and without one.
TEST(ObstacleHeuristicCache, APlanWithTheCacheFindsWhatAPlanWithoutFinds) {
  const MapSnapshotPtr map = city();
  const DemoProblem demo = city_demo_problem(3);
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = demo.start;
  p.goal = demo.goal;
  PlanOptions o;
  o.planner = PlannerKind::kForward;  // one thread: deterministic
  o.heuristic = HeuristicKind::kObstacle;
  o.max_expansions_per_direction = 20000;
  const PlanResult plain = plan(map, p, o);
  ASSERT_TRUE(plain.best) << plain.message;
  o.obstacle_heuristic_cache = std::make_shared<ObstacleHeuristicCache>(64u << 20, 8);
  for (int run = 0; run < 2; ++run) {  // cold, then warm
    const PlanResult cached = plan(map, p, o);
    ASSERT_TRUE(cached.best) << cached.message;
    EXPECT_EQ(cached.solutions, plain.solutions) << "run " << run;
    EXPECT_EQ(cached.expansions_forward, plain.expansions_forward) << "run " << run;
    EXPECT_EQ(cached.best->cost, plain.best->cost) << "run " << run;
    EXPECT_EQ(cached.best->path, plain.best->path) << "run " << run;
  }
  const auto s = o.obstacle_heuristic_cache->stats();
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.hits, 1u);
}

}  // namespace
}  // namespace bigha
