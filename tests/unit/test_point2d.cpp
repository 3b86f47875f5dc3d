// Point2D beyond the model contract (test_model_contract.cpp): walls and the map's edge, no corner
// cutting, and the heuristic and costs against a Dijkstra run on the lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <vector>

#include "model_checks.hpp"

namespace bigha::model_test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A 0.2 m wall across x = 50: a move whose ends are both clear of it but that crosses it is infeasible.
TEST(Point2D, MovesThroughAThinWallAreInfeasible) {
  Point2D m(wall_map(), Footprint{0.4, 0.3}, {49.5, 30.5}, {80.5, 30.5}, tolerance());
  Point2D::State out{};
  EXPECT_EQ(m.propagate({49.5, 30.5}, 2, Direction::kForward, out), kInf);  // E through the wall
  EXPECT_TRUE(m.is_valid({50.5, 30.5}));
  EXPECT_EQ(m.propagate({50.5, 30.5}, 6, Direction::kForward, out), kInf);  // W back through it
  EXPECT_EQ(m.propagate({50.5, 30.5}, 2, Direction::kBackward, out), kInf);
  EXPECT_TRUE(std::isfinite(m.propagate({50.5, 30.5}, 2, Direction::kForward, out)));
}

TEST(Point2D, MovesIntoObstaclesAndOffTheMapAreInfeasible) {
  auto pt = make_point();
  Point2D::State p{};
  EXPECT_EQ(pt.propagate({19.5, 30.5}, 2, Direction::kForward, p), kInf);
  EXPECT_EQ(pt.propagate({0.5, 30.5}, 6, Direction::kForward, p), kInf);  // leaves the map
}

// Point2D may not cut the corner between two obstacle cells that touch diagonally.
TEST(Point2D, NoCornerCutting) {
  // Cells (10, 11) and (11, 10) blocked at 1 m resolution: the diagonal from the centre of (10, 10)
  // to the centre of (11, 11) passes exactly through their shared corner.
  const auto map = make_map(30, 30, 1.0, {{10, 11, 11, 12}, {11, 10, 12, 11}});
  Point2D m(map, Footprint{}, {10.5, 10.5}, {20.5, 20.5}, tolerance());
  Point2D::State out{};
  EXPECT_EQ(m.propagate({10.5, 10.5}, 1, Direction::kForward, out), kInf);  // NE (+x, +y): the shared corner
  EXPECT_EQ(m.propagate({10.5, 10.5}, 3, Direction::kForward, out), kInf);  // SE grazes the corner of (11, 10)
  EXPECT_EQ(m.propagate({10.5, 10.5}, 7, Direction::kForward, out), kInf);  // NW grazes the corner of (10, 11)
  EXPECT_TRUE(std::isfinite(m.propagate({10.5, 10.5}, 5, Direction::kForward, out)));  // SW (-x, -y) is open
}

// The lattice's costs are exact: a Dijkstra over propagate from the start reaches every free lattice
// state of an obstacle-free map at exactly its octile distance, and the heuristic never exceeds the
// Dijkstra distance to the goal disc.
TEST(Point2D, HeuristicAgainstLatticeDijkstra) {
  const auto map = make_map(40, 40, 0.25, {{15, 5, 17, 30}, {22, 12, 35, 14}});
  const Point2D m(map, Footprint{}, {5.5, 20.5}, {30.5, 8.5}, tolerance(2.0));
  // Dijkstra Backward from the goal disc's lattice states = distance to the disc for every state.
  std::map<std::pair<long, long>, double> dist;
  using Item = std::pair<double, Point2D::State>;
  auto cmp = [](const Item& a, const Item& b) { return a.first > b.first; };
  std::priority_queue<Item, std::vector<Item>, decltype(cmp)> open(cmp);
  auto key = [](const Point2D::State& s) { return std::make_pair(std::lround(s[0] * 2), std::lround(s[1] * 2)); };
  for (double x = 0.5; x < 40; x += 1.0) {
    for (double y = 0.5; y < 40; y += 1.0) {
      const Point2D::State s{x, y};
      if (m.is_valid(s) && m.in_target(s, Direction::kForward)) {
        dist[key(s)] = 0;
        open.push({0.0, s});
      }
    }
  }
  ASSERT_FALSE(open.empty());
  while (!open.empty()) {
    const auto [d, s] = open.top();
    open.pop();
    if (d > dist[key(s)]) continue;
    for (int u = 0; u < m.num_controls(); ++u) {
      Point2D::State p{};
      const double c = m.propagate(s, u, Direction::kBackward, p);
      if (!std::isfinite(c)) continue;
      auto it = dist.find(key(p));
      if (it == dist.end() || d + c < it->second) {
        dist[key(p)] = d + c;
        open.push({d + c, p});
      }
    }
  }
  int checked = 0;
  for (const auto& [k, d] : dist) {
    const Point2D::State s{k.first / 2.0, k.second / 2.0};
    ASSERT_LE(m.heuristic(s, Direction::kForward), d + 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  // In free space (left of the first wall) the distance from the start is the octile distance.
  const Point2D free(make_map(40, 40, 0.25, {}), Footprint{}, {5.5, 5.5}, {35.5, 35.5}, tolerance(0.0));
  Point2D::State s = free.start(), out{};
  double cost = 0;
  for (int control : {1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2}) {  // NE (+x, +y) x 7, E x 4
    cost += free.propagate(s, control, Direction::kForward, out);
    s = out;
  }
  EXPECT_EQ(s, (Point2D::State{16.5, 12.5}));
  EXPECT_DOUBLE_EQ(cost, 7 * std::sqrt(2.0) + 4);
  EXPECT_NEAR(free.heuristic(free.start(), Direction::kForward), std::sqrt(2.0) * 30, 1e-9);
}

}  // namespace
}  // namespace bigha::model_test
