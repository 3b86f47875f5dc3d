// Invariants of the single-direction IGHA* search, on an 8-connected lattice where the optimum is
// known exactly (Dijkstra on the same motion graph).
#include <gtest/gtest.h>

#include <map>
#include <queue>
#include <random>
#include <set>

#include "bigha/core/search/igha.hpp"
#include "bigha/core/search/incumbent.hpp"
#include "bigha/core/search/vertex_cell_map.hpp"
#include "lattice_model.hpp"

namespace bigha {
namespace {

using testing::LatticeModel;
using State = LatticeModel::State;

using Problem = testing::LatticeProblem;
Problem random_problem(uint64_t seed, int w = 40, int h = 30, int blocked_percent = 28) {
  return testing::random_lattice_problem(seed, w, h, blocked_percent);
}
double dijkstra(const LatticeModel& m) { return testing::lattice_dijkstra(m); }

struct SearchRun {
  std::vector<double> costs;
  std::vector<int> levels;  // level after each step
  uint64_t expansions = 0;
  std::vector<uint32_t> order;
  IghaEnd end = IghaEnd::kRunning;
  std::vector<State> best_path;
};

SearchRun run_igha(const LatticeModel& m, IghaConfig cfg) {
  Incumbent<std::vector<uint32_t>> inc;
  cfg.record_expansions = true;
  Igha<LatticeModel> s(m, Direction::kForward, cfg, &inc.cost_atomic());
  SearchRun r;
  s.set_target_hook([&](uint32_t id) {
    const bool ok = inc.offer(s.g_of(id), s.branch(id));
    if (ok) r.costs.push_back(s.g_of(id));
    return ok;
  });
  s.add_root(m.start());
  while (s.step()) r.levels.push_back(s.level());
  r.end = s.end_reason();
  r.expansions = s.expansions();
  r.order = s.expansion_order();
  for (uint32_t id : inc.snapshot().second) r.best_path.push_back(s.state_of(id));
  return r;
}

TEST(Igha, FinalCostEqualsDijkstraOnTheLattice) {
  int solved = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const Problem p = random_problem(seed);
    const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
    const double optimum = dijkstra(m);
    IghaConfig cfg;  // level 0 cells of 8 m, finest 0.5 m: every lattice point has its own cell
    const SearchRun r = run_igha(m, cfg);
    EXPECT_EQ(r.end, IghaEnd::kExhausted) << "seed " << seed;
    if (!std::isfinite(optimum)) {
      EXPECT_TRUE(r.costs.empty()) << "seed " << seed;
      continue;
    }
    ++solved;
    ASSERT_FALSE(r.costs.empty()) << "seed " << seed;
    EXPECT_NEAR(r.costs.back(), optimum, 1e-9) << "seed " << seed;
  }
  EXPECT_GE(solved, 20);
}

TEST(Igha, CostNeverIncreasesAndNoVertexIsExpandedTwice) {
  for (uint64_t seed = 100; seed < 130; ++seed) {
    const Problem p = random_problem(seed, 60, 60, 25);
    const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
    const SearchRun r = run_igha(m, IghaConfig{});
    for (std::size_t i = 1; i < r.costs.size(); ++i) EXPECT_LT(r.costs[i], r.costs[i - 1]);
    const std::set<uint32_t> unique(r.order.begin(), r.order.end());
    EXPECT_EQ(unique.size(), r.order.size()) << "seed " << seed;
    EXPECT_EQ(r.order.size(), r.expansions);
  }
}

TEST(Igha, PathIsConnectedByModelEdges) {
  const Problem p = random_problem(7, 50, 50, 20);
  const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
  const SearchRun r = run_igha(m, IghaConfig{});
  ASSERT_GE(r.best_path.size(), 2u);
  EXPECT_EQ(r.best_path.front(), m.start());
  EXPECT_TRUE(m.in_target(r.best_path.back(), Direction::kForward));
  for (std::size_t i = 1; i < r.best_path.size(); ++i) {
    bool reachable = false;
    for (int c = 0; c < 8; ++c) {
      State out;
      if (m.propagate(r.best_path[i - 1], c, Direction::kForward, out) < 1e18 && out == r.best_path[i]) reachable = true;
    }
    EXPECT_TRUE(reachable) << "edge " << i;
  }
}

TEST(Igha, InfiniteHysteresisNeverDropsALevel) {
  for (uint64_t seed = 200; seed < 215; ++seed) {
    const Problem p = random_problem(seed, 60, 60, 25);
    const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
    IghaConfig cfg;
    cfg.hysteresis = -1;
    const SearchRun r = run_igha(m, cfg);
    for (std::size_t i = 1; i < r.levels.size(); ++i) ASSERT_GE(r.levels[i], r.levels[i - 1]) << "seed " << seed;
  }
}

TEST(Igha, FiniteHysteresisDropsLevelsAndStillTerminates) {
  int drops = 0;
  for (uint64_t seed = 300; seed < 330; ++seed) {
    const Problem p = random_problem(seed, 60, 60, 25);
    const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
    IghaConfig cfg;
    cfg.hysteresis = 3;
    const SearchRun r = run_igha(m, cfg);
    EXPECT_EQ(r.end, IghaEnd::kExhausted) << "seed " << seed;
    for (std::size_t i = 1; i < r.levels.size(); ++i) drops += r.levels[i] < r.levels[i - 1];
    const double optimum = dijkstra(m);
    if (std::isfinite(optimum)) {
      ASSERT_FALSE(r.costs.empty());
      EXPECT_NEAR(r.costs.back(), optimum, 1e-9) << "seed " << seed;
    }
  }
  EXPECT_GT(drops, 0);
}

TEST(Igha, BudgetStopAndDeadlineEndTheSearch) {
  const Problem p = random_problem(9, 200, 200, 20);
  const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
  IghaConfig cfg;
  cfg.termination.max_expansions = 50;
  EXPECT_EQ(run_igha(m, cfg).expansions, 50u);
  EXPECT_EQ(run_igha(m, cfg).end, IghaEnd::kBudget);
  std::atomic<bool> stop{true};
  IghaConfig stopped;
  stopped.termination.caller_stop = &stop;
  const SearchRun rs = run_igha(m, stopped);
  EXPECT_EQ(rs.end, IghaEnd::kStopped);
  EXPECT_EQ(rs.expansions, 0u);
  IghaConfig late;
  late.termination.deadline = std::chrono::steady_clock::now();
  EXPECT_EQ(run_igha(m, late).end, IghaEnd::kDeadline);
}

TEST(Igha, HybridAStarAndRestartVariantsFindValidSolutions) {
  for (uint64_t seed = 400; seed < 410; ++seed) {
    const Problem p = random_problem(seed, 50, 50, 15);
    const LatticeModel m(p.w, p.h, p.blocked, p.start, p.goal);
    const double optimum = dijkstra(m);
    if (!std::isfinite(optimum)) continue;
    IghaConfig ha;
    ha.variant = IghaVariant::kHybridAStar;
    ha.fixed_level = 4;  // finest: plain A* on the lattice
    ha.hysteresis = 0;   // ignored: Hybrid A* never shifts level
    const SearchRun a = run_igha(m, ha);
    ASSERT_EQ(a.costs.size(), 1u);
    EXPECT_NEAR(a.costs[0], optimum, 1e-9);
    IghaConfig ham;
    ham.variant = IghaVariant::kRestartPerLevel;
    ham.hysteresis = 0;
    const SearchRun b = run_igha(m, ham);
    ASSERT_FALSE(b.costs.empty());
    EXPECT_NEAR(b.costs.back(), optimum, 1e-9);
  }
}

// The cell maps keep only ids and recompute keys from the vertices: a key that is not its vertex's
// own (an exception) must still be found exactly, across growth and replacement, and never mistaken
// for the vertex's own key.
TEST(VertexCellMap, ExceptionsAndOwnKeysAreFoundExactlyAcrossGrowthAndReplacement) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int32_t> coord(-40, 40);
  std::vector<CellKey<3>> own;  // id -> the key its "stored state" gives
  const auto key_of = [&](uint32_t id) { return own[id]; };
  VertexCellMap<3> map;
  std::map<CellKey<3>, uint32_t> expected;
  for (uint32_t id = 0; id < 20000; ++id) {
    own.push_back({coord(rng), coord(rng), coord(rng)});
    CellKey<3> key = own[id];
    const bool exception = id % 5 == 0;
    if (exception) key[1] += 1;  // the double state's cell, one cell over
    const auto hit = map.find_or_insert(key, id, [&] { return !exception; }, key_of);
    const auto it = expected.find(key);
    if (it == expected.end()) {
      ASSERT_EQ(hit.id, VertexCellMap<3>::kNone);
      expected[key] = id;
    } else {
      ASSERT_EQ(hit.id, it->second);
      if (id % 2 == 0) {  // a cheaper vertex takes the cell over
        map.set(hit.slot, key, id, !exception);
        it->second = id;
      }
    }
  }
  EXPECT_EQ(map.size(), expected.size());
  EXPECT_GT(map.exceptions(), 0u);
  for (const auto& [key, id] : expected) {
    ASSERT_EQ(map.find(key, key_of), id);
  }
  // Keys nobody inserted, including the own cells of exception vertices, are absent.
  for (uint32_t id = 0; id < own.size(); id += 5) {
    if (!expected.count(own[id])) {
      ASSERT_EQ(map.find(own[id], key_of), VertexCellMap<3>::kNone);
    }
  }
  EXPECT_EQ(map.bytes() % sizeof(uint32_t), 0u);
}

}  // namespace
}  // namespace bigha
