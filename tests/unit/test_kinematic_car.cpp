// KinematicCar beyond the model contract (test_model_contract.cpp): walls, obstacles and the map's
// edge, long runs, the reverse penalty, the Reeds-Shepp goal ball, and the heuristic against the
// Reeds-Shepp length to every region pose and against a brute-force search.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <queue>
#include <vector>

#include "bigha/core/models/reeds_shepp.hpp"
#include "model_checks.hpp"

namespace bigha::model_test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(KinematicCar, TurningRadius) {
  EXPECT_NEAR(make_kinematic().turning_radius_m(), 2.6 / std::tan(25 * kDeg), 1e-12);
}

// Between two states of a turning edge the footprint's corners leave both states' footprints
// (the car turns about a centre beside it): an obstacle there, clear of every state, must make the
// edge infeasible. The obstacle is put where the front corners are halfway through the first step.
TEST(KinematicCar, EdgesAreSweptBetweenTheirStates) {
  const Footprint fp{2.6, 1.6};
  const KinematicCar::State s0{4.0, 4.0, 0.0};
  // Inside the rectangle of pose p, with margin (m; negative: outside by that much)?
  auto inside_by = [&](const std::array<double, 3>& p, double x, double y) {
    const double dx = x - p[0], dy = y - p[1];
    const double u = dx * std::cos(p[2]) + dy * std::sin(p[2]), v = -dx * std::sin(p[2]) + dy * std::cos(p[2]);
    return std::min(0.5 * fp.length_m - std::abs(u), 0.5 * fp.width_m - std::abs(v));
  };
  const double res = 0.005;
  const auto free_map = make_map(8, 8, res, {});
  const KinematicCar probe(free_map, fp, s0, {7, 7, 0}, tolerance());
  int tested = 0;
  for (int control = 0; control < probe.num_controls(); ++control) {
    std::vector<KinematicCar::State> samples;
    probe.edge_samples(s0, control, Direction::kForward, samples);
    const KinematicCar::State s1 = samples[0];
    const double dtheta = angle_diff(s1[2], s0[2]);
    if (std::abs(dtheta) < 0.01) continue;  // straight: the footprints cover the motion
    // The pose halfway through the step: the same arc, half as long (constant curvature).
    // Arc length from the chord: chord = ds sin(dtheta / 2) / (dtheta / 2).
    const double ds = std::hypot(s1[0] - s0[0], s1[1] - s0[1]) * (0.5 * dtheta) / std::sin(0.5 * dtheta) *
                      (s1[0] > s0[0] ? 1 : -1);
    const double half = 0.25 * dtheta, chord = 0.5 * ds * std::sin(half) / half;
    const std::array<double, 3> mid{s0[0] + chord * std::cos(s0[2] + half), s0[1] + chord * std::sin(s0[2] + half),
                                    s0[2] + 0.5 * dtheta};
    // The mid pose's corner farthest outside both states' rectangles, 4 mm inside its own.
    double best_out = 0, bx = 0, by = 0;
    for (double su : {-1.0, 1.0}) {
      for (double sv : {-1.0, 1.0}) {
        const double u = su * (0.5 * fp.length_m - 0.004), v = sv * (0.5 * fp.width_m - 0.004);
        const double x = mid[0] + u * std::cos(mid[2]) - v * std::sin(mid[2]);
        const double y = mid[1] + u * std::sin(mid[2]) + v * std::cos(mid[2]);
        const double out = -std::max(inside_by({s0[0], s0[1], s0[2]}, x, y), inside_by({s1[0], s1[1], s1[2]}, x, y));
        if (out > best_out) best_out = out, bx = x, by = y;
      }
    }
    if (best_out <= 4 * res) continue;  // milder steering: the corners stay within 2 cm of the footprints
    ++tested;
    // One cell of obstacle there (the cell whose centre is nearest: it holds the point).
    const auto map = make_map(8, 8, res, {{bx - 0.5 * res, by - 0.5 * res, bx + 0.5 * res, by + 0.5 * res}});
    const KinematicCar m(map, fp, s0, {7, 7, 0}, tolerance());
    ASSERT_FALSE(m.checker().is_free(mid[0], mid[1], mid[2])) << control;
    ASSERT_TRUE(m.checker().is_free(s0[0], s0[1], s0[2])) << control;
    for (const auto& st : samples) ASSERT_TRUE(m.checker().is_free(st[0], st[1], st[2])) << control;
    KinematicCar::State out{};
    EXPECT_EQ(m.propagate(s0, control, Direction::kForward, out), kInf) << "control " << control;
  }
  EXPECT_GE(tested, 4);  // full steering left and right, forwards and backwards
}

TEST(KinematicCar, HeadingsStayWrappedAlongLongRuns) {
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

// A 0.2 m wall across x = 50: an edge whose ends are both clear of it but that crosses it must be
// infeasible (the check runs at every integration step, not only at the edge's end).
TEST(KinematicCar, EdgesThroughAThinWallAreInfeasible) {
  KinematicCar m(wall_map(), Footprint{0.4, 0.3}, {48.5, 30, 0.0}, {80, 30, 0.0}, tolerance());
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

TEST(KinematicCar, EdgesIntoObstaclesAndOffTheMapAreInfeasible) {
  // Block {20, 20, 30, 45}: drive into its left face.
  auto kc = make_kinematic();
  KinematicCar::State out{};
  EXPECT_EQ(kc.propagate({18.0, 30, 0.0}, 5, Direction::kForward, out), kInf);
  EXPECT_EQ(kc.propagate({18.0, 30, kPi}, 4, Direction::kForward, out), kInf);  // reversing into it
  EXPECT_EQ(kc.propagate({2.0, 50, kPi}, 5, Direction::kForward, out), kInf);   // off the map's left edge
  EXPECT_FALSE(kc.is_valid({25, 30, 0}));
  EXPECT_FALSE(kc.is_valid({-1, 30, 0}));
}

// The contract's checks on the variants: a reverse penalty and the Reeds-Shepp goal ball.
TEST(KinematicCar, ReedsSheppBallHeuristicIsZeroInside) {
  KinematicCarParams ball;
  ball.goal_form = GoalRegionForm::kReedsSheppBall;
  ball.rs_threshold_m = 2.5;
  check_zero_in_region(make_kinematic(blocks_map(), ball), 25);
  check_region_tests(make_kinematic(blocks_map(), ball), 26);
}

TEST(KinematicCar, HeuristicNeverExceedsPathCostWithPenaltyAndBall) {
  const auto map = blocks_map();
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

}  // namespace
}  // namespace bigha::model_test
