// Point2D's constructor, its exact segment test and its straight connection (point2d.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bigha/core/models/point2d.hpp"

namespace bigha {

// True when the closed segment (x0, y0)-(x1, y1) meets only free cells of the map (outside the map
// counts as obstacle). Exact for closed cell squares, up to rounding of the cell coordinates.
bool segment_free(const GridMap& g, double x0, double y0, double x1, double y1) {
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

Point2D::Point2D(MapSnapshotPtr map, Footprint /*footprint*/, State start, State goal, GoalTolerance tolerance,
                 Point2DParams params, StartTolerance start_tolerance)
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

std::optional<Connection<Point2D::State, Point2D::Steer>> Point2D::connect(const State& u, const State& v, Direction dir,
                                                                         double max_cost) const {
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

}  // namespace bigha
