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
// any lattice path's length.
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
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/models/model.hpp"

namespace bigha {

struct Point2DParams {
  double step_m = 1.0;                      // lattice pitch per axis, metres
  std::array<double, 2> level0_cell = {4.0, 4.0};  // metres
};

// True when the closed segment (x0, y0)-(x1, y1) meets only free cells of the map (outside the map
// counts as obstacle). Exact for closed cell squares, up to rounding of the cell coordinates.
inline bool segment_free(const GridMap& g, double x0, double y0, double x1, double y1) {
  const double inv = 1.0 / g.resolution_m;
  // Cell coordinates: cell (c, r) is the closed square [c, c+1] x [r, r+1].
  const double u0 = (x0 - g.origin_x_m) * inv, v0 = (y0 - g.origin_y_m) * inv;
  const double u1 = (x1 - g.origin_x_m) * inv, v1 = (y1 - g.origin_y_m) * inv;
  const double vmin = std::min(v0, v1), vmax = std::max(v0, v1);
  const int r_lo = static_cast<int>(std::ceil(vmin)) - 1, r_hi = static_cast<int>(std::floor(vmax));
  for (int r = r_lo; r <= r_hi; ++r) {
    // The part of the segment with v in [r, r + 1].
    double ua, ub;
    if (v1 == v0) {
      ua = std::min(u0, u1);
      ub = std::max(u0, u1);
    } else {
      const double ta = std::clamp((r - v0) / (v1 - v0), 0.0, 1.0);
      const double tb = std::clamp((r + 1 - v0) / (v1 - v0), 0.0, 1.0);
      const double pa = u0 + (u1 - u0) * ta, pb = u0 + (u1 - u0) * tb;
      ua = std::min(pa, pb);
      ub = std::max(pa, pb);
    }
    const int c_lo = static_cast<int>(std::ceil(ua)) - 1, c_hi = static_cast<int>(std::floor(ub));
    for (int c = c_lo; c <= c_hi; ++c) {
      if (!g.is_free_cell(c, r)) return false;
    }
  }
  return true;
}

class Point2D {
 public:
  using State = std::array<double, 2>;
  static constexpr std::size_t kDim = 2;
  static constexpr std::string_view kName = "point2d";
  static constexpr std::array<bool, 2> kPeriodic = {false, false};

  using Steer = std::array<double, 2>;  // a straight move (dx, dy), metres

  // footprint is ignored (a point robot); tolerance.along_track_m is the goal radius and
  // start_tolerance.along_track_m the start radius.
  Point2D(MapSnapshotPtr map, Footprint /*footprint*/, State start, State goal, GoalTolerance tolerance,
          Point2DParams params = {}, StartTolerance start_tolerance = {})
      : map_(std::move(map)), start_(start), goal_(goal), radius_m_(tolerance.along_track_m),
        start_radius_m_(start_tolerance.along_track_m), params_(params) {
    if (!map_) throw std::invalid_argument("point2d: no map");
    if (!(params_.step_m > 0) || !std::isfinite(params_.step_m)) {
      throw std::invalid_argument("point2d: step_m must be a positive number of metres");
    }
    if (!(radius_m_ >= 0) || !std::isfinite(radius_m_)) {
      throw std::invalid_argument("point2d: goal radius (tolerance.along_track_m) must be finite and >= 0");
    }
    if (!(start_radius_m_ >= 0) || !std::isfinite(start_radius_m_)) {
      throw std::invalid_argument("point2d: start radius (start_tolerance.along_track_m) must be finite and >= 0");
    }
    static constexpr int kDx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    static constexpr int kDy[8] = {1, 1, 0, -1, -1, -1, 0, 1};
    for (int u = 0; u < 8; ++u) {
      dx_[u] = kDx[u] * params_.step_m;
      dy_[u] = kDy[u] * params_.step_m;
      cost_[u] = (kDx[u] != 0 && kDy[u] != 0) ? params_.step_m * std::numbers::sqrt2 : params_.step_m;
    }
  }

  int num_controls() const { return 8; }

  double propagate(const State& s, int control, Direction dir, State& out) const {
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    const State to = {s[0] + sign * dx_[control], s[1] + sign * dy_[control]};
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
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    samples.push_back({s[0] + sign * dx_[control], s[1] + sign * dy_[control]});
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
    return std::max({euclid, octile, 0.0});
  }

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
  std::optional<Connection<State, Steer>> connect(const State& u, const State& v, Direction dir, double max_cost) const {
    const double length = std::hypot(v[0] - u[0], v[1] - u[1]);
    if (!(length < max_cost) || !segment_free(map_->grid, u[0], u[1], v[0], v[1])) return std::nullopt;
    const State& from = dir == Direction::kForward ? u : v;
    const State& to = dir == Direction::kForward ? v : u;
    const int n = std::max(1, static_cast<int>(std::ceil(length / params_.step_m)));
    connect_work_steps += static_cast<uint64_t>(n);
    Connection<State, Steer> c;
    c.states.push_back(from);
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      c.states.push_back(k == n ? to : State{from[0] + t * (to[0] - from[0]), from[1] + t * (to[1] - from[1])});
      c.steers.push_back({c.states[k][0] - c.states[k - 1][0], c.states[k][1] - c.states[k - 1][1]});
    }
    c.cost = connection_cost(c.states, c.steers);
    return c;
  }
  double edge_step_duration_s(int control) const { return cost_[control]; }
  bool straight_line_free(const State& a, const State& b) const { return segment_free(map_->grid, a[0], a[1], b[0], b[1]); }
  double bridge_duration_s(const State& a, const State& b) const { return cost_lower_bound(a, b); }

  const State& start() const { return start_; }
  const State& goal() const { return goal_; }
  std::array<double, 2> level0_cell() const { return params_.level0_cell; }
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
};

static_assert(ConnectingModel<Point2D>);

}  // namespace bigha
