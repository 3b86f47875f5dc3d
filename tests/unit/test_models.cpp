// The vehicle models against the SearchModel contract: exact time reversal, Forward/Backward
// agreement, collision along edges, admissible heuristics, goal regions, terrain limits, costs.
// Ends with a micro-benchmark line per model (printed, not asserted).
#include <gtest/gtest.h>

#include <ctime>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/point2d.hpp"
#include "bigha/core/models/reeds_shepp.hpp"

namespace bigha {
namespace {

static_assert(SearchModel<Point2D>);
static_assert(SearchModel<KinematicCar>);
static_assert(SearchModel<KinodynamicCar>);
static_assert(SearchModel<Hovercraft>);

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = kPi / 180.0;

// --- maps -----------------------------------------------------------------------------------------

struct Block {
  double x0, y0, x1, y1;  // metres
};

// A free map of width_m x height_m with obstacle blocks and an optional elevation function z(x, y).
MapSnapshotPtr make_map(double width_m, double height_m, double res, const std::vector<Block>& blocks,
                        const std::function<double(double, double)>& elevation = {}) {
  GridMap g;
  g.width = static_cast<int>(std::lround(width_m / res));
  g.height = static_cast<int>(std::lround(height_m / res));
  g.resolution_m = res;
  g.traversability.assign(static_cast<std::size_t>(g.width) * g.height, 255);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const double x = g.x_of(c), y = g.y_of(r);
      for (const Block& b : blocks) {
        if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1) g.traversability[g.index(c, r)] = 0;
      }
    }
  }
  if (elevation) {
    g.elevation_m.resize(g.traversability.size());
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width; ++c) g.elevation_m[g.index(c, r)] = static_cast<float>(elevation(g.x_of(c), g.y_of(r)));
    }
  }
  return MapSnapshot::build(std::move(g));
}

// 100 m x 100 m, 0.2 m cells, a few blocks.
const std::vector<Block> kBlocks = {{20, 20, 30, 45}, {55, 10, 60, 60}, {70, 70, 90, 75}, {10, 80, 40, 85}};

MapSnapshotPtr blocks_map() {
  static const MapSnapshotPtr map = make_map(100, 100, 0.2, kBlocks);
  return map;
}

// Rolling terrain: gentle hills (slopes up to ~8 degrees), blocks as obstacles.
MapSnapshotPtr hills_map() {
  static const MapSnapshotPtr map = make_map(100, 100, 0.2, kBlocks, [](double x, double y) {
    return 1.2 * std::sin(x / 9.0) * std::cos(y / 11.0) + 0.05 * x;
  });
  return map;
}

GoalTolerance tolerance(double along = 2.0, double cross = 1.0, double heading = 0.3, double speed = 1e9) {
  GoalTolerance t;
  t.along_track_m = along;
  t.cross_track_m = cross;
  t.heading_rad = heading;
  t.speed_mps = speed;
  return t;
}

// --- per-model random states ------------------------------------------------------------------------

template <class M>
typename M::State random_state(std::mt19937_64& rng);

template <>
Point2D::State random_state<Point2D>(std::mt19937_64& rng) {
  // On the lattice of the default step through the cell centres (exact binary fractions).
  std::uniform_int_distribution<int> cell(2, 97);
  return {cell(rng) + 0.5, cell(rng) + 0.5};
}
template <>
KinematicCar::State random_state<KinematicCar>(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(3, 97), ang(-kPi, kPi);
  return {pos(rng), pos(rng), ang(rng)};
}
template <>
KinodynamicCar::State random_state<KinodynamicCar>(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(3, 97), ang(-kPi, kPi), v(-9.9, 9.9);
  // A quarter of the states at small speeds, where edges change the speed's sign.
  const double speed = (rng() % 4 == 0) ? 0.1 * v(rng) : v(rng);
  return {pos(rng), pos(rng), ang(rng), speed};
}
template <>
Hovercraft::State random_state<Hovercraft>(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(3, 97), ang(-kPi, kPi), unit(-1, 1);
  const double sp = 5.0 * std::sqrt(std::abs(unit(rng))), dir = kPi * unit(rng);
  return {pos(rng), pos(rng), ang(rng), sp * std::cos(dir), sp * std::sin(dir), 1.5 * unit(rng)};
}

template <class M>
typename M::State random_valid_state(const M& m, std::mt19937_64& rng) {
  for (;;) {
    auto s = random_state<M>(rng);
    if (m.is_valid(s)) return s;
  }
}

// Largest per-dimension difference, angles compared on the circle.
template <class M>
double state_distance(const typename M::State& a, const typename M::State& b) {
  double d = 0;
  for (std::size_t i = 0; i < M::kDim; ++i) {
    d = std::max(d, M::kPeriodic[i] ? std::abs(angle_diff(a[i], b[i])) : std::abs(a[i] - b[i]));
  }
  return d;
}

template <class M>
bool angles_wrapped(const typename M::State& s) {
  for (std::size_t i = 0; i < M::kDim; ++i) {
    if (M::kPeriodic[i] && !(s[i] >= -kPi && s[i] < kPi)) return false;
  }
  return true;
}

Point2D make_point(MapSnapshotPtr map = blocks_map()) { return Point2D(map, Footprint{}, {10.5, 10.5}, {80.5, 50.5}, tolerance(1.5)); }
KinematicCar make_kinematic(MapSnapshotPtr map = blocks_map(), KinematicCarParams p = {}) {
  return KinematicCar(map, Footprint{}, {10, 10, 0.0}, {80, 50, 1.0}, tolerance(), std::move(p));
}
KinodynamicCar make_kinodynamic(MapSnapshotPtr map = hills_map(), KinodynamicCarParams p = {}) {
  return KinodynamicCar(map, Footprint{}, {10, 10, 0.0, 0.0}, {80, 50, 1.0, 0.0}, tolerance(2, 1, 0.3, 1.0),
                        std::move(p));
}
Hovercraft make_hovercraft(MapSnapshotPtr map = blocks_map(), HovercraftParams p = {}) {
  return Hovercraft(map, Footprint{1.5, 1.0}, {10, 10, 0.0, 0, 0, 0}, {80, 50, 1.0, 0, 0, 0}, tolerance(2, 1, 0.3, 0.5),
                    p);
}

// --- contract checks shared by every model ----------------------------------------------------------

// backward(forward(s, u), u) == s, the same cost both ways, and feasibility agrees: a finite Forward
// edge s -> s' is a finite Backward edge s' -> s and vice versa.
template <class M>
void check_reversal(const M& m, int trials, double tol, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int finite_fwd = 0, finite_bwd = 0, infinite = 0;
  for (int t = 0; t < trials; ++t) {
    const auto s = random_valid_state(m, rng);
    for (int u = 0; u < m.num_controls(); ++u) {
      typename M::State a{}, back{};
      const double cf = m.propagate(s, u, Direction::kForward, a);
      if (std::isfinite(cf)) {
        ++finite_fwd;
        ASSERT_GT(cf, 0);
        ASSERT_TRUE(angles_wrapped<M>(a));
        const double cb = m.propagate(a, u, Direction::kBackward, back);
        ASSERT_TRUE(std::isfinite(cb)) << M::kName << " control " << u << ": Forward feasible, Backward not";
        ASSERT_DOUBLE_EQ(cf, cb);
        ASSERT_LE(state_distance<M>(back, s), tol) << M::kName << " control " << u;
      } else {
        ++infinite;
      }
      const double cb = m.propagate(s, u, Direction::kBackward, a);
      if (std::isfinite(cb)) {
        ++finite_bwd;
        ASSERT_TRUE(angles_wrapped<M>(a));
        const double cf2 = m.propagate(a, u, Direction::kForward, back);
        ASSERT_TRUE(std::isfinite(cf2)) << M::kName << " control " << u << ": Backward feasible, Forward not";
        ASSERT_DOUBLE_EQ(cb, cf2);
        ASSERT_LE(state_distance<M>(back, s), tol) << M::kName << " control " << u;
      }
    }
  }
  // Both outcomes occur often enough for the checks to mean something.
  EXPECT_GT(finite_fwd, trials);
  EXPECT_GT(finite_bwd, trials);
  EXPECT_GT(infinite, trials / 20);
  std::printf("%s: %d forward and %d backward feasible edges reversed, %d infeasible\n", M::kName.data(), finite_fwd,
              finite_bwd, infinite);
}

// edge_samples ends at propagate's result, has every integration step, and each sample is valid.
template <class M>
void check_samples(const M& m, int trials, std::size_t steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int t = 0; t < trials; ++t) {
    const auto s = random_valid_state(m, rng);
    for (int u = 0; u < m.num_controls(); ++u) {
      for (Direction dir : {Direction::kForward, Direction::kBackward}) {
        typename M::State out{};
        if (!std::isfinite(m.propagate(s, u, dir, out))) continue;
        std::vector<typename M::State> samples;
        m.edge_samples(s, u, dir, samples);
        ASSERT_EQ(samples.size(), steps);
        ASSERT_LE(state_distance<M>(samples.back(), out), 1e-12);
        for (const auto& q : samples) {
          ASSERT_TRUE(m.is_valid(q)) << M::kName << " sample not valid";
          ASSERT_TRUE(angles_wrapped<M>(q));
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, trials);
}

// A concrete feasible path: from a random valid s, a random sequence of feasible edges. The model is
// then re-created with that path's end as goal (and s as start); h(s_i) Forward must not exceed the
// remaining cost from s_i, and h Backward at s_i not the cost from s to s_i.
template <class M, class Make>
void check_heuristic_on_paths(const M& proto, const Make& make_with, int paths, int max_edges, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  double worst_ratio = 0;
  for (int p = 0; p < paths; ++p) {
    const auto s = random_valid_state(proto, rng);
    std::vector<typename M::State> states = {s};
    std::vector<double> costs = {0};
    const int n = 1 + static_cast<int>(rng() % max_edges);
    int control = static_cast<int>(rng() % proto.num_controls());
    for (int e = 0; e < n; ++e) {
      // Keep a control for a while (long arcs), sometimes switch.
      if (rng() % 3 == 0) control = static_cast<int>(rng() % proto.num_controls());
      typename M::State next{};
      const double c = proto.propagate(states.back(), control, Direction::kForward, next);
      if (!std::isfinite(c)) break;
      states.push_back(next);
      costs.push_back(costs.back() + c);
    }
    if (states.size() < 2) continue;
    const M m = make_with(states.front(), states.back());
    ASSERT_TRUE(m.in_target(states.back(), Direction::kForward));
    ASSERT_TRUE(m.in_target(states.front(), Direction::kBackward));
    ASSERT_EQ(m.heuristic(states.back(), Direction::kForward), 0.0);
    ASSERT_EQ(m.heuristic(states.front(), Direction::kBackward), 0.0);
    for (std::size_t i = 0; i < states.size(); ++i) {
      const double to_go = costs.back() - costs[i];
      const double hf = m.heuristic(states[i], Direction::kForward);
      ASSERT_LE(hf, to_go + 1e-9) << M::kName << " forward h at step " << i << " of " << states.size() - 1;
      const double hb = m.heuristic(states[i], Direction::kBackward);
      ASSERT_LE(hb, costs[i] + 1e-9) << M::kName << " backward h at step " << i;
      if (to_go > 0) worst_ratio = std::max(worst_ratio, hf / to_go);
      ++checked;
    }
  }
  EXPECT_GT(checked, paths);
  std::printf("%s: heuristic <= cost on %d path states (largest h / cost-to-go %.3f)\n", M::kName.data(), checked,
              worst_ratio);
}

// h == 0 on goal-region samples (Forward); in_target holds for them.
template <class M>
void check_zero_in_region(const M& m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 2000; ++i) {
    const auto g = m.sample_goal(rng);
    ASSERT_TRUE(m.in_target(g, Direction::kForward));
    ASSERT_EQ(m.heuristic(g, Direction::kForward), 0.0);
  }
  ASSERT_TRUE(m.in_target(m.start(), Direction::kBackward));
  ASSERT_EQ(m.heuristic(m.start(), Direction::kBackward), 0.0);
  ASSERT_EQ(m.heuristic(m.goal(), Direction::kForward), 0.0);
}

// --- generic tests ----------------------------------------------------------------------------------

TEST(Angles, WrapStaysInRangeForHugeInputs) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> expo(-3, 300);
  for (int i = 0; i < 100000; ++i) {
    const double a = ((rng() & 1) ? 1 : -1) * std::pow(10.0, expo(rng));
    const double w = wrap_angle(a);
    ASSERT_GE(w, -kPi) << a;
    ASSERT_LT(w, kPi) << a;
  }
  for (double a : {kPi, -kPi, 3 * kPi, -3 * kPi, 1e300, -1e300, 1e16 + 0.5, std::nextafter(kPi, 0.0)}) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
  }
  EXPECT_EQ(wrap_angle(kPi), -kPi);
  for (int k = -50; k <= 50; ++k) EXPECT_NEAR(angle_diff(wrap_angle(0.3 + k * kTwoPi), 0.3), 0.0, 1e-12);
}

TEST(Models, LevelCellsAndControlCounts) {
  EXPECT_EQ(make_point().num_controls(), 8);
  EXPECT_EQ(make_kinematic().num_controls(), 10);
  EXPECT_EQ(make_kinodynamic().num_controls(), 15);
  EXPECT_EQ(make_hovercraft().num_controls(), 9);
  EXPECT_EQ(make_point().level0_cell(), (std::array<double, 2>{4, 4}));
  EXPECT_EQ(make_kinematic().level0_cell(), (std::array<double, 3>{4, 4, kTwoPi}));
  EXPECT_EQ(make_kinodynamic().level0_cell(), (std::array<double, 4>{4, 4, kTwoPi, 10}));
  EXPECT_EQ(make_hovercraft().level0_cell(), (std::array<double, 6>{4, 4, kTwoPi, 10, 10, 3.0}));
  EXPECT_NEAR(make_kinematic().turning_radius_m(), 2.6 / std::tan(25 * kDeg), 1e-12);
}

TEST(Models, TimeReversalAndDirectionAgreement) {
  check_reversal(make_point(), 3000, 0.0, 1);  // the lattice is exact
  check_reversal(make_kinematic(), 3000, 1e-9, 2);
  check_reversal(make_kinodynamic(), 4000, 1e-9, 3);
  check_reversal(make_kinodynamic(blocks_map()), 2000, 1e-9, 4);
  check_reversal(make_hovercraft(), 4000, 1e-9, 5);
  HovercraftParams damped;
  damped.linear_damping_per_s = 0.4;
  damped.angular_damping_per_s = 0.7;
  check_reversal(make_hovercraft(blocks_map(), damped), 2000, 1e-9, 6);
}

TEST(Models, EdgeSamplesEndAtTheEdgeAndAreFree) {
  check_samples(make_point(), 500, 1, 11);
  check_samples(make_kinematic(), 500, 10, 12);
  check_samples(make_kinodynamic(), 500, 10, 13);
  check_samples(make_hovercraft(), 500, 10, 14);
}

TEST(Models, HeadingsStayWrappedAlongLongRuns) {
  auto m = make_kinematic(make_map(400, 400, 0.5, {}));
  KinematicCar::State s = {200, 200, 3.1}, out{};
  for (int i = 0; i < 2000; ++i) {
    ASSERT_TRUE(std::isfinite(m.propagate(s, 9, Direction::kForward, out)));  // full left, forwards: circles
    ASSERT_GE(out[2], -kPi);
    ASSERT_LT(out[2], kPi);
    s = out;
  }
  // 2000 edges of 2.5 m on a circle of radius r: back near the start circle, still exact to ~1e-9.
  EXPECT_NEAR(std::hypot(s[0] - 200 + m.turning_radius_m() * std::sin(3.1), s[1] - 200 - m.turning_radius_m() * std::cos(3.1)),
              m.turning_radius_m(), 1e-8);
}

// --- collisions along edges --------------------------------------------------------------------------

// A 0.2 m wall across x = 50: an edge whose ends are both clear of it but that crosses it must be
// infeasible (the check runs at every integration step, not only at the edge's end).
TEST(Models, EdgesThroughAThinWallAreInfeasible) {
  const auto wall = make_map(100, 100, 0.2, {{50.0, 0.0, 50.2, 100.0}});
  const Footprint small{0.4, 0.3};
  {
    Point2D m(wall, small, {49.5, 30.5}, {80.5, 30.5}, tolerance());
    Point2D::State out{};
    EXPECT_EQ(m.propagate({49.5, 30.5}, 2, Direction::kForward, out), kInf);  // E through the wall
    EXPECT_TRUE(m.is_valid({50.5, 30.5}));
    EXPECT_EQ(m.propagate({50.5, 30.5}, 6, Direction::kForward, out), kInf);  // W back through it
    EXPECT_EQ(m.propagate({50.5, 30.5}, 2, Direction::kBackward, out), kInf);
    EXPECT_TRUE(std::isfinite(m.propagate({50.5, 30.5}, 2, Direction::kForward, out)));
  }
  {
    KinematicCar m(wall, small, {48.5, 30, 0.0}, {80, 30, 0.0}, tolerance());
    KinematicCar::State out{};
    const KinematicCar::State before{48.8, 30, 0.0}, after{51.5, 30, 0.0};
    ASSERT_TRUE(m.is_valid(before));
    ASSERT_TRUE(m.is_valid(after));
    const int straight_forward = 2 * 2 + 1;  // steer 0 deg, +5 m/s
    EXPECT_EQ(m.propagate(before, straight_forward, Direction::kForward, out), kInf);
    EXPECT_EQ(m.propagate(after, straight_forward, Direction::kBackward, out), kInf);
    EXPECT_EQ(m.propagate(after, straight_forward - 1, Direction::kForward, out), kInf);  // reversing into it
    EXPECT_TRUE(std::isfinite(m.propagate(after, straight_forward, Direction::kForward, out)));
  }
  {
    Hovercraft m(wall, small, {48.0, 30, 0, 5, 0, 0}, {80, 30, 0, 0, 0, 0}, tolerance());
    Hovercraft::State out{};
    const Hovercraft::State fast{48.8, 30, 0.0, 4.9, 0, 0};  // 2.45 m per edge
    EXPECT_EQ(m.propagate(fast, 4, Direction::kForward, out), kInf);
    EXPECT_TRUE(std::isfinite(m.propagate({51.5, 30, 0.0, 4.9, 0, 0}, 4, Direction::kForward, out)));
  }
  {
    KinodynamicCar m(wall, small, {48.0, 30, 0, 0}, {80, 30, 0, 0}, tolerance());
    KinodynamicCar::State out{};
    const int straight_coast = 2 * 3 + 1;  // steer 0, accel 0
    EXPECT_EQ(m.propagate({48.8, 30, 0.0, 6.0}, straight_coast, Direction::kForward, out), kInf);
    EXPECT_TRUE(std::isfinite(m.propagate({51.5, 30, 0.0, 6.0}, straight_coast, Direction::kForward, out)));
  }
}

TEST(Models, EdgesIntoObstaclesAndOffTheMapAreInfeasible) {
  // Block {20, 20, 30, 45}: drive into its left face.
  auto kc = make_kinematic();
  KinematicCar::State out{};
  EXPECT_EQ(kc.propagate({18.0, 30, 0.0}, 5, Direction::kForward, out), kInf);
  EXPECT_EQ(kc.propagate({18.0, 30, kPi}, 4, Direction::kForward, out), kInf);  // reversing into it
  EXPECT_EQ(kc.propagate({2.0, 50, kPi}, 5, Direction::kForward, out), kInf);   // off the map's left edge
  EXPECT_FALSE(kc.is_valid({25, 30, 0}));
  EXPECT_FALSE(kc.is_valid({-1, 30, 0}));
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

// --- heuristics ----------------------------------------------------------------------------------------

TEST(Models, HeuristicIsZeroInsideTheTargetRegions) {
  check_zero_in_region(make_point(), 21);
  check_zero_in_region(make_kinematic(), 22);
  check_zero_in_region(make_kinodynamic(), 23);
  check_zero_in_region(make_hovercraft(), 24);
  KinematicCarParams ball;
  ball.goal_form = GoalRegionForm::kReedsSheppBall;
  ball.rs_threshold_m = 2.5;
  check_zero_in_region(make_kinematic(blocks_map(), ball), 25);
}

TEST(Models, HeuristicNeverExceedsTheCostOfAFeasiblePath) {
  const auto map = blocks_map();
  const auto hills = hills_map();
  check_heuristic_on_paths(make_point(), [&](auto s, auto g) {
    return Point2D(map, Footprint{}, s, g, tolerance(1.5));
  }, 300, 40, 31);
  check_heuristic_on_paths(make_kinematic(), [&](auto s, auto g) {
    return KinematicCar(map, Footprint{}, s, g, tolerance(1.0, 0.5, 0.1));
  }, 150, 12, 32);
  KinematicCarParams penal;
  penal.reverse_penalty = 2.0;
  check_heuristic_on_paths(make_kinematic(map, penal), [&](auto s, auto g) {
    return KinematicCar(map, Footprint{}, s, g, tolerance(0.5, 0.5, 0.05), penal);
  }, 150, 12, 33);
  KinematicCarParams ball;
  ball.goal_form = GoalRegionForm::kReedsSheppBall;
  ball.rs_threshold_m = 1.5;
  check_heuristic_on_paths(make_kinematic(map, ball), [&](auto s, auto g) {
    return KinematicCar(map, Footprint{}, s, g, tolerance(), ball);
  }, 150, 12, 34);
  check_heuristic_on_paths(make_kinodynamic(), [&](auto s, auto g) {
    return KinodynamicCar(hills, Footprint{}, s, g, tolerance(1.0, 0.5, 0.1, 0.3));
  }, 300, 20, 35);
  check_heuristic_on_paths(make_hovercraft(), [&](auto s, auto g) {
    return Hovercraft(map, Footprint{1.5, 1.0}, s, g, tolerance(1.0, 0.5, 0.1, 0.2));
  }, 300, 20, 36);
}

// The kinematic car's heuristic is a lower bound of the RS length to EVERY pose of the goal region
// (which lower-bounds any path's cost), for states near the goal where the RS term matters.
TEST(KinematicCar, HeuristicBelowReedsSheppToEveryRegionPose) {
  const auto map = make_map(100, 100, 0.2, {});
  const GoalTolerance tol = tolerance(2.0, 1.0, 0.3);
  const KinematicCar m(map, Footprint{}, {10, 10, 0}, {50, 50, 0.7}, tol);
  const double r = m.turning_radius_m();
  std::mt19937_64 rng(41);
  // Dense random region poses and the bound D.
  std::vector<KinematicCar::State> region(4000);
  double max_rs = 0;
  for (auto& g : region) {
    g = m.sample_goal(rng);
    max_rs = std::max(max_rs, reeds_shepp_length(g[0], g[1], g[2], 50, 50, 0.7, r));
  }
  EXPECT_GE(m.region_bound_m(), max_rs);
  EXPECT_LT(m.region_bound_m(), max_rs * 1.3 + 1.0);  // and not uselessly loose
  std::printf("kinematic_car: D = %.3f m, largest sampled RS(g', goal) = %.3f m\n", m.region_bound_m(), max_rs);
  std::uniform_real_distribution<double> pos(35, 65), ang(-kPi, kPi);
  int rs_term_wins = 0;
  for (int i = 0; i < 300; ++i) {
    const KinematicCar::State s{pos(rng), pos(rng), ang(rng)};
    const double h = m.heuristic(s, Direction::kForward);
    double best = kInf;
    for (const auto& g : region) best = std::min(best, reeds_shepp_length(s[0], s[1], s[2], g[0], g[1], g[2], r));
    ASSERT_LE(h, best + 1e-9);
    const double plain = std::max(PoseBox(50, 50, 0.7, 2.0, 1.0, 0.3).distance_m(s[0], s[1]),
                                  r * PoseBox(50, 50, 0.7, 2.0, 1.0, 0.3).heading_excess_rad(s[2]));
    if (h > plain + 1e-9) ++rs_term_wins;
  }
  // The RS term is what makes this heuristic better than the plain distance near the goal.
  EXPECT_GT(rs_term_wins, 10);
  std::printf("kinematic_car: RS term raised h on %d of 300 states near the goal\n", rs_term_wins);
}

// A small brute-force search (uniform cost over the model's own edges, states merged in fine cells)
// finds feasible paths into the goal region; h must not exceed their cost.
TEST(KinematicCar, HeuristicBelowBruteForceSearchCost) {
  const auto map = make_map(60, 60, 0.2, {{36, 20, 38, 40}});
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> pos(22, 34), ang(-kPi, kPi);
  int solved = 0;
  double sum_ratio = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const KinematicCar::State goal{30, 30, ang(rng)};
    const KinematicCar m(map, Footprint{}, {pos(rng), pos(rng), ang(rng)}, goal, tolerance(1.0, 0.5, 0.15));
    const KinematicCar::State s = m.start();
    if (!m.is_valid(s)) continue;
    std::map<std::array<long, 3>, double> best;
    using Item = std::pair<double, KinematicCar::State>;
    auto cmp = [](const Item& a, const Item& b) { return a.first > b.first; };
    std::priority_queue<Item, std::vector<Item>, decltype(cmp)> open(cmp);
    auto key = [](const KinematicCar::State& q) {
      return std::array<long, 3>{std::lround(q[0] / 0.3), std::lround(q[1] / 0.3), std::lround(q[2] / (5 * kDeg))};
    };
    open.push({0.0, s});
    best[key(s)] = 0;
    double found = kInf;
    for (int expansions = 0; !open.empty() && expansions < 300000; ++expansions) {
      const auto [g, q] = open.top();
      open.pop();
      if (m.in_target(q, Direction::kForward)) {
        found = g;
        break;
      }
      for (int u = 0; u < m.num_controls(); ++u) {
        KinematicCar::State p{};
        const double c = m.propagate(q, u, Direction::kForward, p);
        if (!std::isfinite(c)) continue;
        auto it = best.find(key(p));
        if (it != best.end() && it->second <= g + c) continue;
        best[key(p)] = g + c;
        open.push({g + c, p});
      }
    }
    if (!std::isfinite(found)) continue;
    const double h = m.heuristic(s, Direction::kForward);
    ASSERT_LE(h, found + 1e-9);
    sum_ratio += h / found;
    ++solved;
  }
  EXPECT_GE(solved, 8);
  std::printf("kinematic_car: brute force solved %d, mean h / found cost %.3f\n", solved, sum_ratio / std::max(solved, 1));
}

TEST(KinematicCar, ReedsSheppBallRegion) {
  KinematicCarParams p;
  p.goal_form = GoalRegionForm::kReedsSheppBall;
  p.rs_threshold_m = 3.0;
  const auto m = make_kinematic(blocks_map(), p);
  const double r = m.turning_radius_m();
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> near(-4, 4), ang(-kPi, kPi);
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const KinematicCar::State s{80 + near(rng), 50 + near(rng), ang(rng)};
    const double rs = reeds_shepp_length(s[0], s[1], s[2], 80, 50, 1.0, r);
    if (std::abs(rs - 3.0) > 1e-9) {
      ASSERT_EQ(m.in_target(s, Direction::kForward), rs <= 3.0);
    }
    ASSERT_EQ(m.in_target(s, Direction::kForward), m.heuristic(s, Direction::kForward) == 0.0);
    ASSERT_NEAR(m.heuristic(s, Direction::kForward), std::max(0.0, rs - 3.0), 1e-9);
    inside += rs <= 3.0;
  }
  EXPECT_GT(inside, 10);
}

TEST(KinematicCar, ReversePenaltyScalesReverseEdgesOnly) {
  KinematicCarParams p;
  p.reverse_penalty = 1.5;
  const auto m = make_kinematic(blocks_map(), p);
  KinematicCar::State out{};
  EXPECT_DOUBLE_EQ(m.propagate({40, 60, 0}, 5, Direction::kForward, out), 2.5);
  EXPECT_DOUBLE_EQ(m.propagate({40, 60, 0}, 4, Direction::kForward, out), 3.75);
  EXPECT_THROW(make_kinematic(blocks_map(), [] {
                 KinematicCarParams q;
                 q.reverse_penalty = 0.5;
                 return q;
               }()),
               std::invalid_argument);
}

// --- kinodynamic car: terrain and dynamics --------------------------------------------------------------

// A ramp rising along +x from x = 40 with the given slope, flat before.
MapSnapshotPtr ramp_map(double slope_deg) {
  const double t = std::tan(slope_deg * kDeg);
  return make_map(100, 60, 0.2, {}, [t](double x, double) { return x > 40 ? (x - 40) * t : 0.0; });
}

TEST(KinodynamicCar, RejectsTooSteepTerrainAcceptsGentleSlopes) {
  const KinodynamicCar::State on_ramp{60, 30, 0.0, 2.0};
  const int straight_coast = 2 * 3 + 1;
  for (double slope : {5.0, 10.0, 20.0}) {
    const auto m = make_kinodynamic(ramp_map(slope));
    EXPECT_TRUE(m.is_valid(on_ramp)) << slope;
    KinodynamicCar::State out{};
    EXPECT_TRUE(std::isfinite(m.propagate(on_ramp, straight_coast, Direction::kForward, out))) << slope;
    // Driving up along the slope, across it and diagonally.
    EXPECT_TRUE(m.is_valid({60, 30, kPi / 2, 2.0})) << slope;
    EXPECT_TRUE(m.is_valid({60, 30, kPi / 4, 2.0})) << slope;
  }
  const auto steep = make_kinodynamic(ramp_map(40.0));
  EXPECT_FALSE(steep.is_valid(on_ramp));                    // pitch 40 deg
  EXPECT_FALSE(steep.is_valid({60, 30, kPi / 2, 2.0}));     // roll 40 deg
  EXPECT_TRUE(steep.is_valid({20, 30, 0.0, 2.0}));          // the flat part
  KinodynamicCar::State out{};
  // From the flat part onto the ramp (3 m: the front axle line ends 2.3 m up the ramp).
  EXPECT_EQ(steep.propagate({38.0, 30, 0.0, 6.0}, straight_coast, Direction::kForward, out), kInf);
  EXPECT_EQ(steep.propagate({38.0, 30, kPi, -6.0}, straight_coast, Direction::kForward, out), kInf);  // reversing up
  // The same edge on the 20 degree ramp is fine.
  EXPECT_TRUE(std::isfinite(make_kinodynamic(ramp_map(20.0)).propagate({38.0, 30, 0.0, 3.0}, straight_coast,
                                                                        Direction::kForward, out)));
}

TEST(KinodynamicCar, RejectsRolloverAtSpeedWithFullSteering) {
  const auto flat = make_kinodynamic(make_map(100, 100, 0.2, {}));
  KinodynamicCar::State out{};
  const int full_left_coast = 4 * 3 + 1, mild_left_coast = 3 * 3 + 1;
  // a_y = v^2 tan(25 deg) / 2.6: at 9 m/s 14.5 m/s^2 (index 1.48): rollover; at 5 m/s index 0.46.
  EXPECT_EQ(flat.propagate({50, 50, 0, 9.0}, full_left_coast, Direction::kForward, out), kInf);
  EXPECT_EQ(flat.propagate({50, 50, 0, -9.0}, full_left_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, 5.0}, full_left_coast, Direction::kForward, out)));
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, 9.0}, mild_left_coast, Direction::kForward, out)));
  // Exactly at the boundary speed sqrt(0.8 g L / tan 25) ~ 6.62 m/s.
  const double v_lim = std::sqrt(0.8 * 9.81 * 2.6 / std::tan(25 * kDeg));
  EXPECT_EQ(flat.propagate({50, 50, 0, v_lim + 0.01}, full_left_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, v_lim - 0.01}, full_left_coast, Direction::kForward, out)));
}

TEST(KinodynamicCar, VerticalAccelerationOverACrest) {
  // A sharp crest: up at 15 deg to x = 50, down at 15 deg after.
  const double t = std::tan(15 * kDeg);
  const auto crest = make_kinodynamic(make_map(100, 60, 0.2, {}, [t](double x, double) { return -std::abs(x - 50) * t; }));
  const int straight_coast = 2 * 3 + 1;
  KinodynamicCar::State out{};
  // At 9 m/s the car would leave the ground over the crest; slowly it is fine.
  EXPECT_EQ(crest.propagate({48.0, 30, 0.0, 9.0}, straight_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(crest.propagate({48.5, 30, 0.0, 2.0}, straight_coast, Direction::kForward, out)));
}

TEST(KinodynamicCar, SpeedLimitsAndSignChangePenalty) {
  const auto flat = make_kinodynamic(make_map(100, 100, 0.2, {}));
  KinodynamicCar::State out{};
  const int brake = 2 * 3 + 0, coast = 2 * 3 + 1, accelerate = 2 * 3 + 2;
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 3.0}, brake, Direction::kForward, out), 0.5);  // 3 -> 0.5
  EXPECT_NEAR(out[3], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 0.5}, brake, Direction::kForward, out), 1.5);  // 0.5 -> -2: reverses
  EXPECT_NEAR(out[3], -2.0, 1e-12);
  EXPECT_DOUBLE_EQ(flat.propagate(out, brake, Direction::kBackward, out), 1.5);              // the same edge backwards
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 0.0}, brake, Direction::kForward, out), 0.5);  // from rest: no reversal
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, -1.0}, accelerate, Direction::kForward, out), 1.5);
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 4.0}, coast, Direction::kForward, out), 0.5);
  EXPECT_NEAR(out[0], 52.0, 1e-9);  // 4 m/s for 0.5 s
  // Speed limit: |v| < 10 at every state.
  EXPECT_EQ(flat.propagate({50, 50, 0, 9.0}, accelerate, Direction::kForward, out), kInf);
  EXPECT_EQ(flat.propagate({50, 50, 0, -9.0}, brake, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, 7.4}, accelerate, Direction::kForward, out)));
  EXPECT_FALSE(flat.is_valid({50, 50, 0, 10.0}));
  // Kinematics of a constant acceleration: distance (v0 + v1)/2 * t.
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 2.0}, accelerate, Direction::kForward, out), 0.5);
  EXPECT_NEAR(out[0], 50 + (2.0 + 4.5) / 2 * 0.5, 1e-9);
}

// --- hovercraft --------------------------------------------------------------------------------------

TEST(Hovercraft, SlidesInTheMapFrameAndRespectsLimits) {
  const auto m = make_hovercraft(make_map(100, 100, 0.2, {}));
  Hovercraft::State out{};
  const int coast = 1 * 3 + 1, thrust_fwd = 2 * 3 + 1, spin_left = 1 * 3 + 2;
  // Heading north-east but sliding east at 2 m/s: coasting keeps the velocity and the heading.
  ASSERT_DOUBLE_EQ(m.propagate({50, 50, kPi / 4, 2.0, 0.0, 0.0}, coast, Direction::kForward, out), 0.5);
  EXPECT_NEAR(out[0], 51.0, 1e-12);
  EXPECT_NEAR(out[1], 50.0, 1e-12);
  EXPECT_NEAR(out[2], kPi / 4, 1e-12);
  // Thrust accelerates along the heading: dv = a t = 1 m/s along (cos, sin)(pi/4).
  m.propagate({50, 50, kPi / 4, 0.0, 0.0, 0.0}, thrust_fwd, Direction::kForward, out);
  EXPECT_NEAR(out[3], std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(out[4], std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(out[0], 50 + 0.5 * 2.0 * 0.25 * std::cos(kPi / 4), 1e-12);
  // Torque spins it up: omega 0 -> 0.5 rad/s, heading + 0.125 rad.
  m.propagate({50, 50, 0.0, 0.0, 0.0, 0.0}, spin_left, Direction::kForward, out);
  EXPECT_NEAR(out[5], 0.5, 1e-12);
  EXPECT_NEAR(out[2], 0.125, 1e-12);
  // Limits: speed 5, yaw rate 1.5.
  EXPECT_EQ(m.propagate({50, 50, 0.0, 4.8, 0.0, 0.0}, thrust_fwd, Direction::kForward, out), kInf);
  EXPECT_EQ(m.propagate({50, 50, 0.0, 0.0, 0.0, 1.4}, spin_left, Direction::kForward, out), kInf);
  EXPECT_FALSE(m.is_valid({50, 50, 0.0, 4.0, 3.1, 0.0}));
  EXPECT_TRUE(m.is_valid({50, 50, 0.0, 4.0, 2.9, 0.0}));
}

TEST(Hovercraft, DampingSlowsItDown) {
  HovercraftParams p;
  p.linear_damping_per_s = 0.5;
  const auto m = make_hovercraft(make_map(100, 100, 0.2, {}), p);
  Hovercraft::State out{};
  m.propagate({50, 50, 0.0, 2.0, 0.0, 0.0}, 4, Direction::kForward, out);
  EXPECT_NEAR(out[3], 2.0 * std::exp(-0.25), 1e-12);
}

// --- micro-benchmark (printed, not asserted) ------------------------------------------------------------

// Thread CPU time, so that other processes on a loaded machine do not inflate the numbers.
double cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e9 + ts.tv_nsec;
}

template <class M>
void bench(const M& m, const char* label, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<typename M::State> states(2000);
  for (auto& s : states) s = random_valid_state(m, rng);
  typename M::State out{};
  double sink = 0;
  long calls = 0;
  double t0 = cpu_ns();
  for (int rep = 0; rep < 5; ++rep) {
    for (const auto& s : states) {
      for (int u = 0; u < m.num_controls(); ++u) {
        const double c = m.propagate(s, u, Direction::kForward, out);
        sink += std::isfinite(c) ? c + out[0] : 1.0;
        ++calls;
      }
    }
  }
  const double ns_prop = (cpu_ns() - t0) / calls;
  long hcalls = 0;
  t0 = cpu_ns();
  for (int rep = 0; rep < 20; ++rep) {
    for (const auto& s : states) {
      sink += m.heuristic(s, Direction::kForward);
      ++hcalls;
    }
  }
  const double ns_h = (cpu_ns() - t0) / hcalls;
  std::printf("[bench] %-16s %-28s %7.1f ns/propagate  %7.1f ns/heuristic  (checksum %.1f)\n", M::kName.data(), label,
              ns_prop, ns_h, sink);
}

TEST(Models, MicroBenchmark) {
  // 1024 x 1024 cells of 0.2 m with scattered blocks, as in the search's throughput target.
  std::vector<Block> blocks;
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> where(0, 200), size(2, 12);
  for (int i = 0; i < 60; ++i) {
    const double x = where(rng), y = where(rng);
    blocks.push_back({x, y, x + size(rng), y + size(rng)});
  }
  const auto big = make_map(204.8, 204.8, 0.2, blocks);
  const auto big_hills = make_map(204.8, 204.8, 0.2, blocks, [](double x, double y) {
    return 1.2 * std::sin(x / 9.0) * std::cos(y / 11.0);
  });
  bench(Point2D(big, Footprint{}, {10.5, 10.5}, {180.5, 150.5}, tolerance(1.5)), "1024^2 blocks", 1);
  bench(KinematicCar(big, Footprint{}, {10, 10, 0}, {180, 150, 1.0}, tolerance()), "1024^2 blocks", 2);
  bench(KinodynamicCar(big, Footprint{}, {10, 10, 0, 0}, {180, 150, 1.0, 0}, tolerance()), "1024^2 blocks flat", 3);
  bench(KinodynamicCar(big_hills, Footprint{}, {10, 10, 0, 0}, {180, 150, 1.0, 0}, tolerance()), "1024^2 blocks hills", 4);
  bench(Hovercraft(big, Footprint{1.5, 1.0}, {10, 10, 0, 0, 0, 0}, {180, 150, 1.0, 0, 0, 0}, tolerance()), "1024^2 blocks", 5);
  {
    // The kinematic car's heuristic near its goal, where the RS length cannot stop early.
    const KinematicCar near(big, Footprint{}, {10, 10, 0}, {50, 50, 1.0}, tolerance());
    std::uniform_real_distribution<double> around(35, 65), ang(-kPi, kPi);
    std::vector<KinematicCar::State> states(4000);
    for (auto& s : states) s = {around(rng), around(rng), ang(rng)};
    double sink = 0;
    const double t0 = cpu_ns();
    for (int rep = 0; rep < 10; ++rep) {
      for (const auto& s : states) sink += near.heuristic(s, Direction::kForward);
    }
    std::printf("[bench] kinematic_car    within 15 m of the goal      %7.1f ns/heuristic  (checksum %.1f)\n",
                (cpu_ns() - t0) / (10.0 * states.size()), sink);
  }
  const double t0 = cpu_ns();
  const KinematicCar kc(big, Footprint{}, {10, 10, 0}, {180, 150, 1.0}, tolerance());
  std::printf("[bench] kinematic_car construction (region bound D = %.2f m): %.1f ms\n", kc.region_bound_m(),
              (cpu_ns() - t0) * 1e-6);
}

}  // namespace
}  // namespace bigha
