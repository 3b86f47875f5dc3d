// The obstacle-aware heuristic (obstacle_heuristic.hpp, PlanOptions::heuristic = kObstacle): never
// above the true cost-to-go, at least the model's own heuristic, and plans with it stay valid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <thread>
#include <vector>

#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/obstacle_bound.hpp"
#include "bigha/core/models/point2d.hpp"
#include "bigha/core/obstacle_heuristic.hpp"
#include "bigha/core/planner.hpp"
#include "real_maps.hpp"

namespace bigha {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A res-metre grid of w x h cells, origin (0, 0), each cell an obstacle with probability p.
MapSnapshotPtr random_map(int w, int h, double res, double p, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution obstacle(p);
  GridMap g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.traversability.assign(static_cast<std::size_t>(w) * h, 255);
  for (auto& t : g.traversability) t = obstacle(rng) ? 0 : 255;
  return MapSnapshot::build(std::move(g));
}

// The exact shortest distance through U, the union of the free cells' closed squares (where a point
// robot's motions lie), by a visibility graph over the obstacle cells' corners: a shortest path in U
// bends only there. A segment lies in U when every open piece between its grid-line crossings lies
// in a free cell (a piece along a grid line: beside a free cell); the crossing points then lie in U too.
class VisibilityOracle {
 public:
  VisibilityOracle(const GridMap& g, double gx, double gy) : g_(g) {
    nodes_.push_back({gx, gy});
    for (int j = 0; j <= g.height; ++j) {
      for (int i = 0; i <= g.width; ++i) {
        bool obstacle_corner = false;
        for (int b = j - 1; b <= j; ++b)
          for (int a = i - 1; a <= i; ++a) obstacle_corner |= g.in_bounds(a, b) && !g.is_free_cell(a, b);
        if (obstacle_corner) nodes_.push_back({i * g.resolution_m, j * g.resolution_m});
      }
    }
    // Dijkstra from the goal (node 0) over the visibility graph.
    const std::size_t n = nodes_.size();
    dist_.assign(n, kInf);
    dist_[0] = 0;
    std::vector<bool> done(n, false);
    for (std::size_t round = 0; round < n; ++round) {
      std::size_t u = n;
      for (std::size_t k = 0; k < n; ++k)
        if (!done[k] && dist_[k] < kInf && (u == n || dist_[k] < dist_[u])) u = k;
      if (u == n) break;
      done[u] = true;
      for (std::size_t v = 0; v < n; ++v) {
        if (done[v]) continue;
        const double d = dist_[u] + std::hypot(nodes_[v][0] - nodes_[u][0], nodes_[v][1] - nodes_[u][1]);
        if (d < dist_[v] && segment_in_u(nodes_[u], nodes_[v])) dist_[v] = d;
      }
    }
  }

  // Shortest distance through U from (x, y) to the goal point.
  double distance(double x, double y) const {
    double best = kInf;
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      if (dist_[k] == kInf) continue;
      const double d = dist_[k] + std::hypot(nodes_[k][0] - x, nodes_[k][1] - y);
      if (d < best && segment_in_u({x, y}, nodes_[k])) best = d;
    }
    return best;
  }

  bool segment_in_u(std::array<double, 2> a, std::array<double, 2> b) const {
    const double res = g_.resolution_m;
    std::vector<double> ts = {0.0, 1.0};
    for (int axis = 0; axis < 2; ++axis) {
      const double p = a[axis] / res, q = b[axis] / res;
      if (p == q) continue;
      for (long long k = static_cast<long long>(std::ceil(std::min(p, q))); k <= std::floor(std::max(p, q)); ++k) {
        const double t = (k - p) / (q - p);
        if (t > 0 && t < 1) ts.push_back(t);
      }
    }
    std::sort(ts.begin(), ts.end());
    for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
      if (ts[k + 1] - ts[k] < 1e-12) continue;
      const double t = 0.5 * (ts[k] + ts[k + 1]);
      const double x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
      const double cx = x / res, cy = y / res;
      const bool on_vertical = a[0] == b[0] && cx == std::floor(cx);
      const bool on_horizontal = a[1] == b[1] && cy == std::floor(cy);
      if (on_vertical) {
        const int c = static_cast<int>(cx), r = static_cast<int>(std::floor(cy));
        if (!g_.is_free_cell(c - 1, r) && !g_.is_free_cell(c, r)) return false;
      } else if (on_horizontal) {
        const int c = static_cast<int>(std::floor(cx)), r = static_cast<int>(cy);
        if (!g_.is_free_cell(c, r - 1) && !g_.is_free_cell(c, r)) return false;
      } else if (!g_.is_free_cell(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)))) {
        return false;
      }
    }
    return true;
  }

 private:
  const GridMap& g_;
  std::vector<std::array<double, 2>> nodes_;
  std::vector<double> dist_;
};

// Point2d: the bound never exceeds the exact continuous shortest distance (the visibility graph's,
// a lower bound of every lattice path's length, so of point2d's true cost) minus the goal radius
// (the goal disc lies in its free cell, so reaching the disc saves at most the radius), at every
// free cell's centre and at random points of free cells. And it is not trivially small: around
// obstacles it exceeds the straight distance, and it stays within exact / 1.0824 less 3 cells.
TEST(ObstacleHeuristic, PointNeverAboveTheExactOptimumOnGeneratedMaps) {
  int checked = 0, above_straight = 0, within = 0;
  double ratio_sum = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const MapSnapshotPtr map = random_map(18, 14, 0.5, 0.3, seed);
    const GridMap& g = map->grid;
    std::mt19937_64 rng(seed);
    int gc = 0, gr = 0;
    do {
      gc = std::uniform_int_distribution<int>(0, g.width - 1)(rng);
      gr = std::uniform_int_distribution<int>(0, g.height - 1)(rng);
    } while (!g.is_free_cell(gc, gr));
    const double gx = g.x_of(gc), gy = g.y_of(gr), radius = 0.2;
    const Point2D model(map, Footprint{}, {gx, gy}, {gx, gy}, GoalTolerance{radius, radius, 0.2, 1e9});
    const ObstacleHeuristic h(map, model.target_area(Direction::kForward), 0.0);
    const VisibilityOracle oracle(g, gx, gy);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width; ++c) {
        if (!g.is_free_cell(c, r)) continue;
        for (int k = 0; k < 3; ++k) {
          const double x = k == 0 ? g.x_of(c) : (c + unit(rng)) * g.resolution_m;
          const double y = k == 0 ? g.y_of(r) : (r + unit(rng)) * g.resolution_m;
          const double exact = oracle.distance(x, y) - radius;
          const double bound = h.distance_m(x, y);
          ASSERT_LE(bound, std::max(exact, 0.0) + 1e-9) << "seed " << seed << " at (" << x << ", " << y << ")";
          if (exact == kInf || exact < 1.0) continue;
          ++checked;
          ratio_sum += bound / exact;
          within += bound >= exact / 1.0824 - 3 * g.resolution_m;
          above_straight += bound > std::hypot(x - gx, y - gy) - radius + 0.05;
        }
      }
    }
  }
  ASSERT_GT(checked, 500);
  // Tightness (not a proof, a guard against a bound that collapses): the 1.0824 factor plus an additive
  // slack of a few cells (half a diagonal, the query's corner, the seeds' reach). At these 1-8 m distances
  // on 0.5 m cells the slack dominates (mean ratio about 0.7); on the real maps' 20-100 m problems the factor does.
  EXPECT_EQ(within, checked) << "somewhere the bound is more than 3 cells below exact / 1.0824";
  EXPECT_GT(ratio_sum / checked, 0.6) << "the bound is admissible but loose";
  EXPECT_GT(above_straight, checked / 20) << "the bound should see obstacles that the straight distance does not";
}

// A point2d plan's every state: the bound at the state never exceeds the cost still to go along the plan.
TEST(ObstacleHeuristic, PointBoundBelowTheCostLeftAlongPlans) {
  const MapSnapshotPtr map = random_map(60, 60, 1.0, 0.25, 11);
  const GridMap& g = map->grid;
  PlanProblem p;
  p.model = "point2d";
  p.tolerance.along_track_m = 0.5;
  std::mt19937_64 rng(5);
  int plans = 0;
  for (int tries = 0; tries < 40 && plans < 6; ++tries) {
    auto free_centre = [&] {
      while (true) {
        const int c = std::uniform_int_distribution<int>(0, g.width - 1)(rng);
        const int r = std::uniform_int_distribution<int>(0, g.height - 1)(rng);
        if (g.is_free_cell(c, r)) return std::vector<double>{g.x_of(c), g.y_of(r)};
      }
    };
    p.start = free_centre();
    p.goal = free_centre();
    PlanOptions o;
    o.planner = PlannerKind::kForward;
    o.heuristic = HeuristicKind::kObstacle;
    o.max_expansions_per_direction = 20000;
    o.validate_solutions = true;
    const PlanResult r = plan(map, p, o);
    if (!r.best) continue;
    ++plans;
    for (const auto& v : r.validations) EXPECT_TRUE(v.ok) << v.message;
    const Point2D model(map, Footprint{}, {p.goal[0], p.goal[1]}, {p.goal[0], p.goal[1]}, p.tolerance);
    const ObstacleHeuristic h(map, model.target_area(Direction::kForward), 0.0);
    const auto& path = r.best->path;
    double left = 0;
    for (std::size_t i = path.size(); i-- > 0;) {
      if (i + 1 < path.size()) left += std::hypot(path[i + 1][0] - path[i][0], path[i + 1][1] - path[i][1]);
      EXPECT_LE(h.distance_m(path[i][0], path[i][1]), left + 1e-9) << "state " << i;
    }
  }
  EXPECT_GE(plans, 4);
}

// Bigger clearance radii can only close passages: the bound never drops, and a gap narrower than
// the eroded free space closes (a detour, or no way at all).
TEST(ObstacleHeuristic, ErosionClosesNarrowGaps) {
  // 20 m x 10 m at 0.1 m: a wall at x = 10 m with a 1 m gap at y 4.5..5.5 m.
  GridMap g;
  g.width = 200;
  g.height = 100;
  g.resolution_m = 0.1;
  g.traversability.assign(20000, 255);
  for (int r = 0; r < 100; ++r)
    for (int c = 100; c < 102; ++c)
      if (r < 45 || r >= 55) g.traversability[g.index(c, r)] = 0;
  const MapSnapshotPtr map = MapSnapshot::build(std::move(g));
  const PoseBox goal(15.0, 5.0, 0.0, 0.5, 0.5, kPi);
  const ObstacleHeuristic thin(map, goal, 0.0), mid(map, goal, 0.3), wide(map, goal, 0.8);
  for (double y = 1; y <= 9; y += 0.5) {
    EXPECT_LE(thin.distance_m(5, y), mid.distance_m(5, y) + 1e-12);
    EXPECT_LE(mid.distance_m(5, y), wide.distance_m(5, y) + 1e-12);
  }
  EXPECT_LT(mid.distance_m(5, 5), 10.0);  // through the gap: 9.5 m less the slack
  EXPECT_GT(mid.distance_m(5, 5), 8.5);
  EXPECT_EQ(wide.distance_m(5, 5), kInf) << "a 1 m gap is closed for a 1.6 m wide disc";
  EXPECT_EQ(wide.distance_m(1.0, 5.0), kInf);
}

// Lazy (query order) and eager (the whole map) computations give bit-identical values, also when two
// threads share one instance.
TEST(ObstacleHeuristic, LazyEagerAndSharedAgree) {
  const MapSnapshotPtr& map = testing::berlin();
  const PoseBox goal(35.47, 45.08, 0.87, 2.0, 2.0, 0.2);
  const ObstacleHeuristic eager(map, goal, 0.8), lazy(map, goal, 0.8), shared(map, goal, 0.8);
  eager.settle_all();
  EXPECT_GT(eager.settled_corners(), 0u);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(0, map->grid.width_m()), uy(0, map->grid.height_m());
  std::vector<std::array<double, 2>> points(4000);
  for (auto& q : points) q = {ux(rng), uy(rng)};
  std::vector<double> want(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) want[i] = eager.distance_m(points[i][0], points[i][1]);
  for (std::size_t i = points.size(); i-- > 0;) EXPECT_EQ(lazy.distance_m(points[i][0], points[i][1]), want[i]);
  std::vector<double> a(points.size()), b(points.size());
  std::thread t1([&] {
    for (std::size_t i = 0; i < points.size(); ++i) a[i] = shared.distance_m(points[i][0], points[i][1]);
  });
  std::thread t2([&] {
    for (std::size_t i = points.size(); i-- > 0;) b[i] = shared.distance_m(points[i][0], points[i][1]);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(a, want);
  EXPECT_EQ(b, want);
  EXPECT_LE(lazy.settled_corners(), eager.settled_corners());
}

// The Berlin problems of bench/problems/r3_kinematic_car.csv (the first three on Berlin_0_1024).
struct CarProblem {
  std::vector<double> start, goal;
};
const std::vector<CarProblem> kBerlinProblems = {
    {{57.217637337413535, 82.353791512457036, -0.56700263157526187}, {35.468176303280678, 45.076926817904791, 0.87146090248340702}},
    {{75.493793992125504, 59.119900984667055, -1.2863248744371392}, {17.01228752016101, 90.871804944228344, -0.57363105365618061}},
    {{58.175559739329664, 8.9012489600084734, 1.5012243406030419}, {3.0933462606104629, 37.595196320142861, 1.573060094606648}},
};

// The kinematic car on Berlin: forward IGHA* with the model's heuristic at a large budget; the bound
// at every state of its best path never exceeds the path's length still to go (the sum of chords
// between its integration steps, below the arc length, and cost >= length), so never the best cost
// from the start either. With kObstacle the same problems plan, every path passes validate_solution,
// and the first solution comes in fewer expansions on at least one of them.
TEST(ObstacleHeuristic, CarBoundBelowIghaBestCostsOnBerlin) {
  const MapSnapshotPtr& map = testing::berlin();
  const Footprint footprint;  // 2.6 m x 1.6 m
  int fewer = 0;
  for (const CarProblem& cp : kBerlinProblems) {
    PlanProblem p;
    p.start = cp.start;
    p.goal = cp.goal;
    PlanOptions o;
    o.planner = PlannerKind::kForward;
    o.max_expansions_per_direction = 60000;
    uint64_t first_model = 0, first_obstacle = 0;
    const PlanResult model_run = plan(map, p, o, [&](const PlanSolutionEvent& e) {
      if (!first_model) first_model = e.expansions_forward;
    });
    ASSERT_TRUE(model_run.best) << model_run.message;
    const KinematicCar car(map, footprint, {cp.goal[0], cp.goal[1], cp.goal[2]}, {cp.goal[0], cp.goal[1], cp.goal[2]}, p.tolerance);
    const ObstacleHeuristic h(map, car.target_area(Direction::kForward), footprint.inscribed_radius_m());
    const auto& path = model_run.best->path;
    EXPECT_LE(h.distance_m(path[0][0], path[0][1]), model_run.best->cost);
    double left = 0;
    for (std::size_t i = path.size(); i-- > 0;) {
      if (i + 1 < path.size()) left += std::hypot(path[i + 1][0] - path[i][0], path[i + 1][1] - path[i][1]);
      ASSERT_LE(h.distance_m(path[i][0], path[i][1]), left + 1e-9) << "state " << i;
    }

    o.heuristic = HeuristicKind::kObstacle;
    o.validate_solutions = true;
    const PlanResult obstacle_run = plan(map, p, o, [&](const PlanSolutionEvent& e) {
      if (!first_obstacle) first_obstacle = e.expansions_forward;
    });
    ASSERT_TRUE(obstacle_run.best) << obstacle_run.message;
    ASSERT_FALSE(obstacle_run.validations.empty());
    for (const auto& v : obstacle_run.validations) EXPECT_TRUE(v.ok) << v.message;
    EXPECT_GE(obstacle_run.best->cost, h.distance_m(p.start[0], p.start[1]));
    fewer += first_obstacle < first_model;
  }
  EXPECT_GE(fewer, 1);
}

// Bi-IGHA* with kObstacle (both directions' bounds, the Backward one towards the start) on Berlin and
// the kinodynamic car on race-2: solutions, all valid; the kinodynamic bound in seconds never exceeds
// the time still to go along the best path.
TEST(ObstacleHeuristic, BidirectionalPlansStayValid) {
  {
    PlanProblem p;
    p.start = kBerlinProblems[0].start;
    p.goal = kBerlinProblems[0].goal;
    PlanOptions o;
    o.heuristic = HeuristicKind::kObstacle;
    o.validate_solutions = true;
    o.max_expansions_per_direction = 20000;
    const PlanResult r = plan(testing::berlin(), p, o);
    ASSERT_TRUE(r.best) << r.message;
    for (const auto& v : r.validations) EXPECT_TRUE(v.ok) << v.message;
  }
  const MapSnapshotPtr& map = testing::race2();
  PlanProblem p;
  p.model = "kinodynamic_car";
  p.start = {40.220072444358301, 27.963917080590505, -0.59219417154245191, 2.1869295992991051};
  p.goal = {5.1185683783716174, 36.073980930306973, 1.5088357978205678, 2.6775437486641787};
  p.tolerance.speed_mps = 1.0;
  PlanOptions o;
  o.heuristic = HeuristicKind::kObstacle;
  o.validate_solutions = true;
  o.max_expansions_per_direction = 20000;
  const PlanResult r = plan(map, p, o);
  ASSERT_TRUE(r.best) << r.message;
  for (const auto& v : r.validations) EXPECT_TRUE(v.ok) << v.message;
  KinodynamicCar car(map, p.footprint, {p.start[0], p.start[1], p.start[2], p.start[3]},
                     {p.goal[0], p.goal[1], p.goal[2], p.goal[3]}, p.tolerance);
  ASSERT_TRUE(attach_obstacle_heuristics(car, map, p.footprint, true, false));
  const auto& path = r.best->path;
  const auto& t = r.best->times_s;
  ASSERT_EQ(path.size(), t.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_LE(car.obstacle_bound()(path[i][0], path[i][1], Direction::kForward), t.back() - t[i] + 1e-9) << "state " << i;
  }
}

// With a bound attached, each model's heuristic is the max of its own and the bound (so at least
// its own) at random valid states; a footprint whose origin is outside it gets no bound.
TEST(ObstacleHeuristic, MaxWithTheModelsOwnHeuristic) {
  const MapSnapshotPtr& map = testing::berlin();
  const Footprint footprint;
  const KinematicCar::State start{57.22, 82.35, -0.567}, goal{35.47, 45.08, 0.871};
  const KinematicCar plain(map, footprint, start, goal, GoalTolerance{});
  KinematicCar aware(map, footprint, start, goal, GoalTolerance{});
  ASSERT_TRUE(attach_obstacle_heuristics(aware, map, footprint, true, true));
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(0, map->grid.width_m()), uy(0, map->grid.height_m()), ut(-kPi, kPi);
  int valid = 0, raised = 0;
  for (int k = 0; k < 20000 && valid < 2000; ++k) {
    const KinematicCar::State s{ux(rng), uy(rng), ut(rng)};
    if (!plain.is_valid(s)) continue;
    ++valid;
    for (const Direction dir : {Direction::kForward, Direction::kBackward}) {
      const double own = plain.heuristic(s, dir), both = aware.heuristic(s, dir);
      EXPECT_GE(both, own);
      EXPECT_EQ(both, std::max(own, aware.obstacle_bound()(s[0], s[1], dir)));
      raised += both > own + 1.0;
    }
  }
  EXPECT_GT(valid, 1000);
  EXPECT_GT(raised, valid / 10) << "on Berlin the streets should raise the bound well above the straight distance often";

  Footprint behind;  // a polygon whose origin lies outside it (a trailer hitch point, say)
  behind.polygon_m = {{0.5, -0.5}, {2.5, -0.5}, {2.5, 0.5}, {0.5, 0.5}};
  ASSERT_FALSE(normalize_footprint(behind));
  KinematicCar hitch(map, behind, start, goal, GoalTolerance{});
  EXPECT_FALSE(attach_obstacle_heuristics(hitch, map, behind, true, true));
  EXPECT_FALSE(hitch.obstacle_bound().has(Direction::kForward));
}

}  // namespace
}  // namespace bigha
