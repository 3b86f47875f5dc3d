#pragma once
// Point2D: a point robot on an 8-connected lattice (R2: x, y in metres, map frame).
//
// Controls 0..7 are the moves N, NE, E, SE, S, SW, W, NW of `step_m` per axis (north is +y, the top
// of the picture, REP 103): straight moves have length step, diagonal ones step * sqrt(2), and the cost is the
// length. Every state a search reaches is its root plus an integer combination of (step, 0) and
// (0, step); with a step and root coordinates that are exact binary fractions (e.g. step 1.0 or 0.5
// and roots on multiples of 0.5) every such state is represented exactly, so the model matches a
// Dijkstra run on the lattice to the last bit.
//
// Collision: the robot is a point (the Footprint is not used). A move is free when the closed segment
// touches only free cells: every cell whose closed square the segment meets, so a move may not slip
// between two obstacle cells that share a corner, nor graze an obstacle's edge. The distance field
// accepts most moves with one look-up.
//
// Goal region: the disc of radius tolerance.along_track_m around the goal; Backward target: the disc
// of radius start_tolerance.along_track_m around the start (0 by default: the start itself).
// Heuristic: the larger of the Euclidean and the octile distance to the disc, both lower bounds of
// any lattice path's length (and, with PlanOptions::heuristic = kObstacle, the obstacle-aware bound
// through the free cells, obstacle_heuristic.hpp).
//
// Connections (connection.hpp): the straight segment, split into pieces of at most step_m, free by
// the same exact segment test as the moves; cost its length. The point has no dynamics: time stamps
// take it to move at 1 m/s (a move of length L lasts L seconds).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/models/obstacle_bound.hpp"

namespace bigha {

struct Point2DParams {
  double step_m = 1.0;                      // lattice pitch per axis, metres
  std::array<double, 2> level0_cell = {4.0, 4.0};  // metres
};

// True when the closed segment (x0, y0)-(x1, y1) meets only free cells of the map (outside the map
// counts as obstacle). Exact for closed cell squares, up to rounding of the cell coordinates.
bool segment_free(const GridMap& g, double x0, double y0, double x1, double y1);

class Point2D {
 public:
  using State = std::array<double, 2>;
  static constexpr std::size_t kDim = 2;
  static constexpr std::string_view kName = "point2d";
  static constexpr std::array<bool, 2> kPeriodic = {false, false};
  // Registry facts (models/registry.hpp): state names and units, cost unit, the default
  // near-meet radius per dimension (the paper's base LCR, state units), footprint use.
  static constexpr std::array<std::string_view, 2> kStateNames = {"x", "y"};
  static constexpr std::array<std::string_view, 2> kStateUnits = {"m", "m"};
  static constexpr std::string_view kCostUnit = "m";
  static constexpr std::array<double, 2> kDefaultLcr = {1.0, 1.0};
  static constexpr bool kUsesFootprint = false;
  static constexpr std::size_t kPlanBytesPerVertex = 160;  // memory per stored vertex (model_info.hpp)

  using Steer = std::array<double, 2>;  // a straight move (dx, dy), metres

  // footprint is ignored (a point robot); tolerance.along_track_m is the goal radius and
  // start_tolerance.along_track_m the start radius.
  // Throws std::invalid_argument without a map or for a step or radius outside its range (point2d.cpp).
  Point2D(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
          Point2DParams params = {}, StartTolerance start_tolerance = {});

  int num_controls() const { return 8; }

  double propagate(const State& s, int control, Direction dir, State& out) const {
    const State to = move(s, control, dir);
    const GridMap& g = map_->grid;
    if (!g.contains(to[0], to[1])) return kInf;
    // The whole segment lies within cost_ of s: free if s is that far from every obstacle.
    if (map_->clearance.clearance_m(s[0], s[1]) <= cost_[control] && !segment_free(g, s[0], s[1], to[0], to[1])) {
      return kInf;
    }
    out = to;
    return cost_[control];
  }

  void edge_samples(const State& s, int control, Direction dir, std::vector<State>& samples) const {
    samples.push_back(move(s, control, dir));
  }

  double heuristic(const State& s, Direction dir) const {
    const State& c = dir == Direction::kForward ? goal_ : start_;
    const double radius = dir == Direction::kForward ? radius_m_ : start_radius_m_;
    const double ax = std::abs(s[0] - c[0]), ay = std::abs(s[1] - c[1]);
    const double euclid = std::hypot(ax, ay) - radius;
    // Octile distance is the lattice's own metric; over a disc of radius R it drops by at most
    // R * max over unit vectors of the octile norm = R * sqrt(4 - 2 sqrt 2).
    constexpr double kOctileOfUnit = 1.0823922002923940;
    const double octile = std::max(ax, ay) + (std::numbers::sqrt2 - 1.0) * std::min(ax, ay) - kOctileOfUnit * radius;
    return std::max({euclid, octile, 0.0, obstacle_(s[0], s[1], dir)});
  }

  // The obstacle-aware heuristic (obstacle_bound.hpp): the disc's bounding square, 1 per metre.
  PoseBox target_area(Direction dir) const {
    const State& c = dir == Direction::kForward ? goal_ : start_;
    const double radius = dir == Direction::kForward ? radius_m_ : start_radius_m_;
    return PoseBox(c[0], c[1], 0.0, radius, radius, kPi);
  }
  double cost_per_m() const { return 1.0; }
  void set_obstacle_heuristic(Direction dir, ObstacleHeuristicPtr h) { obstacle_.set(dir, std::move(h), cost_per_m()); }
  const ObstacleBound& obstacle_bound() const { return obstacle_; }

  bool in_target(const State& s, Direction dir) const {
    const State& c = dir == Direction::kForward ? goal_ : start_;
    return std::hypot(s[0] - c[0], s[1] - c[1]) <= (dir == Direction::kForward ? radius_m_ : start_radius_m_);
  }

  State sample_goal(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double r = radius_m_ * std::sqrt(unit(rng)), a = kTwoPi * unit(rng);
    return {goal_[0] + r * std::cos(a), goal_[1] + r * std::sin(a)};
  }

  bool is_valid(const State& s) const { return map_->grid.contains(s[0], s[1]) && map_->grid.is_free_point(s[0], s[1]); }

  // The straight distance: a lower bound of any motion's cost between the two states.
  double cost_lower_bound(const State& a, const State& b) const { return std::hypot(b[0] - a[0], b[1] - a[1]); }

  // --- connections (connection.hpp) ---
  State steer_step(const State& s, const Steer& u, Direction dir) const {
    return dir == Direction::kForward ? State{s[0] + u[0], s[1] + u[1]} : State{s[0] - u[0], s[1] - u[1]};
  }
  std::optional<Steer> infer_steer(const State& a, const State& b, double dt_s) const {
    const Steer u{b[0] - a[0], b[1] - a[1]};
    if (!(std::abs(std::hypot(u[0], u[1]) - dt_s) <= 1e-9 * (1.0 + dt_s))) return std::nullopt;  // 1 m/s
    return u;
  }
  double steer_duration_s(const Steer& u) const { return std::hypot(u[0], u[1]); }
  bool steer_feasible(const State& a, const Steer& u, const State& b) const {
    return std::hypot(u[0], u[1]) <= params_.step_m * (1 + 1e-9) && segment_free(map_->grid, a[0], a[1], b[0], b[1]);
  }
  double connection_cost(const std::vector<State>& /*states*/, const std::vector<Steer>& steers) const {
    double c = 0;
    for (const Steer& u : steers) c += std::hypot(u[0], u[1]);
    return c;
  }
  std::optional<Connection<State, Steer>> connect(const State& u, const State& v, Direction dir, double max_cost) const;
  double edge_step_duration_s(int control) const { return cost_[control]; }
  bool straight_line_free(const State& a, const State& b) const { return segment_free(map_->grid, a[0], a[1], b[0], b[1]); }
  // No speed in the state: the vehicle stops wherever it is free (connection.hpp).
  std::optional<Connection<State, Steer>> stop_motion(const State& s) const {
    if (!is_valid(s)) return std::nullopt;
    return Connection<State, Steer>{{s}, {}, 0.0};
  }
  double bridge_duration_s(const State& a, const State& b) const { return cost_lower_bound(a, b); }

  const State& start() const { return start_; }
  const State& goal() const { return goal_; }
  std::array<double, 2> level0_cell() const { return params_.level0_cell; }
  // The largest |value| of each dimension past x and y (those are bounded by the map; 0 here).
  State abs_limits() const { return {0.0, 0.0}; }
  const Point2DParams& params() const { return params_; }
  double goal_radius_m() const { return radius_m_; }
  double start_radius_m() const { return start_radius_m_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  MapSnapshotPtr map_;
  State start_, goal_;
  double radius_m_, start_radius_m_;
  Point2DParams params_;
  double dx_[8], dy_[8], cost_[8];
  ObstacleBound obstacle_;

  // The one move of an edge (propagate, edge_samples): control's step, against it Backward.
  State move(const State& s, int control, Direction dir) const {
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    return {s[0] + sign * dx_[control], s[1] + sign * dy_[control]};
  }
};

static_assert(ConnectingModel<Point2D>);

}  // namespace bigha
