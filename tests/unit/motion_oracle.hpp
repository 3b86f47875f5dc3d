#pragma once
// An independent check of motions for the tests (issue 26): does the footprint enter an obstacle
// cell anywhere along a motion, and how deep? It shares no code with the planner's collision checks
// (no clearance field, no obstacle mask, no hull): poses are placed densely along the motion, at most
// kSpacingM of footprint motion apart, and each pose's footprint is tested exactly against every
// obstacle cell near the motion with the separating-axis theorem, which also gives the depth of an
// overlap (the smallest overlap over the four axes of a rectangle and a square; for a convex polygon
// footprint, over the two world axes and the polygon's edge normals, the vertices taken as given, in
// either order). The area outside the map counts as obstacle: a corner outside the map overlaps by
// its distance past the border.
//
// The motion inside one step of a path follows the model's definition (DESIGN.md section 3): the
// cars drive a constant-curvature arc, which the kinodynamic car, where its speed changes sign inside
// the step, follows to v = 0 and back; the hovercraft and the paper mode's bridges drift in a
// straight line while the heading turns at a constant rate.
#include <algorithm>
#include <cmath>
#include <array>
#include <functional>
#include <limits>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"
#include "bigha/core/grid_map.hpp"

namespace bigha::testing {

class MotionOracle {
 public:
  static constexpr double kSpacingM = 0.001;  // the most any footprint point moves between two tested poses

  struct Pose {
    double x, y, theta;
  };
  // The pose at fraction f in [0, 1] of a motion.
  using PoseAt = std::function<Pose(double)>;

  MotionOracle(const GridMap& grid, const Footprint& footprint)
      : grid_(grid), hl_(0.5 * footprint.length_m), hw_(0.5 * footprint.width_m), reach_(footprint.circumscribed_radius_m()),
        outline_(footprint.polygon_m) {
    if (outline_.empty()) return;
    // A polygon: its reach, edge normals (unit) and its extent along each, from the vertices alone.
    reach_ = 0;
    for (const auto& [u, v] : outline_) reach_ = std::max(reach_, std::hypot(u, v));
    for (std::size_t i = 0; i < outline_.size(); ++i) {
      const auto& a = outline_[i];
      const auto& b = outline_[(i + 1) % outline_.size()];
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      Axis axis{(b[1] - a[1]) / len, -(b[0] - a[0]) / len, std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity()};
      for (const auto& [u, v] : outline_) {
        axis.lo = std::min(axis.lo, u * axis.nu + v * axis.nv), axis.hi = std::max(axis.hi, u * axis.nu + v * axis.nv);
      }
      axes_.push_back(axis);
    }
  }

  // The deepest overlap (metres; <= 0: free, touching included) of the footprint at one pose.
  double pose_depth_at(const Pose& p) {
    collect_cells(p.x, p.y, reach_ + grid_.resolution_m);
    return pose_depth(p);
  }

  // The deepest overlap (metres; <= 0: free, touching included) of the footprint with an obstacle
  // along a motion whose centre stays within `centre_path_m` of pose_at(0) and whose footprint
  // points move at most `travel_m` in all.
  double depth(const PoseAt& pose_at, double centre_path_m, double travel_m) {
    ++motions_;
    const Pose a = pose_at(0.0);
    collect_cells(a.x, a.y, reach_ + centre_path_m + grid_.resolution_m);
    if (cells_.empty() && inside_map(a.x, a.y, reach_ + centre_path_m)) return -1.0;  // nothing near
    const int n = std::max(1, static_cast<int>(std::ceil(travel_m / kSpacingM)));
    double deepest = -1.0;
    for (int q = 0; q <= n; ++q) {
      deepest = std::max(deepest, pose_depth(pose_at(static_cast<double>(q) / n)));
      ++poses_;
    }
    return deepest;
  }

  // The motions of the models' steps (see the header comment). Arcs: from pose a by signed arc
  // length ds with curvature k.
  static Pose arc_pose(const Pose& a, double k, double s) {
    const double half = 0.5 * k * s;
    const double chord = std::abs(half) > 1e-12 ? s * std::sin(half) / half : s;
    return {a.x + chord * std::cos(a.theta + half), a.y + chord * std::sin(a.theta + half), a.theta + 2 * half};
  }
  // A car's step: the arc of curvature k from a, first ds_out (to where v = 0, or the whole step),
  // then back by ds_back (0 when the speed keeps its sign).
  double arc_depth(const Pose& a, double k, double ds_out, double ds_back) {
    const double path = std::abs(ds_out) + std::abs(ds_back);
    const double travel = path * (1 + reach_ * std::abs(k));
    return depth(
        [&](double f) {
          const double s = path > 0 ? f * path : 0.0;
          const double along = s <= std::abs(ds_out) ? std::copysign(s, ds_out)
                                                     : ds_out + std::copysign(s - std::abs(ds_out), ds_back);
          return arc_pose(a, k, along);
        },
        path, travel);
  }
  // A linear drift with a constant turn rate from a to b (dtheta: b's heading minus a's, wrapped).
  double drift_depth(const Pose& a, const Pose& b, double dtheta) {
    const double move = std::hypot(b.x - a.x, b.y - a.y);
    return depth([&](double f) { return Pose{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * dtheta}; }, move,
                 move + reach_ * std::abs(dtheta));
  }

  long motions() const { return motions_; }
  long poses() const { return poses_; }

 private:
  bool inside_map(double x, double y, double r) const {
    return x - r >= grid_.origin_x_m && y - r >= grid_.origin_y_m && x + r <= grid_.origin_x_m + grid_.width_m() &&
           y + r <= grid_.origin_y_m + grid_.height_m();
  }
  // The obstacle cells (inside the map) whose centres lie in the square of half-side r around (x, y).
  void collect_cells(double x, double y, double r) {
    cells_.clear();
    const int c0 = std::max(0, grid_.col_of(x - r)), c1 = std::min(grid_.width - 1, grid_.col_of(x + r));
    const int r0 = std::max(0, grid_.row_of(y - r)), r1 = std::min(grid_.height - 1, grid_.row_of(y + r));
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        if (!grid_.is_free_cell(col, row)) cells_.push_back({grid_.x_of(col), grid_.y_of(row)});
      }
    }
  }
  double pose_depth(const Pose& p) const {
    if (!outline_.empty()) return polygon_depth(p);
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    double deepest = -1.0;
    // The map's border: how far a corner lies outside.
    for (const double u : {-hl_, hl_}) {
      for (const double v : {-hw_, hw_}) {
        const double x = p.x + c * u - s * v, y = p.y + s * u + c * v;
        deepest = std::max({deepest, grid_.origin_x_m - x, grid_.origin_y_m - y, x - (grid_.origin_x_m + grid_.width_m()),
                            y - (grid_.origin_y_m + grid_.height_m())});
      }
    }
    const double h = 0.5 * grid_.resolution_m;
    const double ext_x = std::abs(c) * hl_ + std::abs(s) * hw_, ext_y = std::abs(s) * hl_ + std::abs(c) * hw_;
    const double cell_on_box = h * (std::abs(c) + std::abs(s));
    for (const auto& [cx, cy] : cells_) {
      const double dx = cx - p.x, dy = cy - p.y;
      const double du = c * dx + s * dy, dv = -s * dx + c * dy;
      const double overlap = std::min({ext_x + h - std::abs(dx), ext_y + h - std::abs(dy), hl_ + cell_on_box - std::abs(du),
                                       hw_ + cell_on_box - std::abs(dv)});
      deepest = std::max(deepest, overlap);
    }
    return deepest;
  }

  // A polygon footprint: the overlap of two intervals is the shorter of their two crossings.
  static double overlap(double lo_a, double hi_a, double lo_b, double hi_b) { return std::min(hi_a, hi_b) - std::max(lo_a, lo_b); }
  double polygon_depth(const Pose& p) const {
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    const double inf = std::numeric_limits<double>::infinity();
    double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
    for (const auto& [u, v] : outline_) {
      const double x = p.x + c * u - s * v, y = p.y + s * u + c * v;
      x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
    double deepest = std::max({-1.0, grid_.origin_x_m - x_lo, grid_.origin_y_m - y_lo, x_hi - (grid_.origin_x_m + grid_.width_m()),
                               y_hi - (grid_.origin_y_m + grid_.height_m())});
    const double h = 0.5 * grid_.resolution_m;
    for (const auto& [cx, cy] : cells_) {
      double d = std::min(overlap(x_lo, x_hi, cx - h, cx + h), overlap(y_lo, y_hi, cy - h, cy + h));
      if (d <= deepest) continue;  // the other axes can only lower it
      // On an edge normal (turned into the world): the polygon's extent moves with the pose's
      // origin, the cell's is its centre's projection plus half a cell on both world axes.
      const double du = c * (cx - p.x) + s * (cy - p.y), dv = -s * (cx - p.x) + c * (cy - p.y);
      for (const Axis& a : axes_) {
        const double t = du * a.nu + dv * a.nv;
        const double half = h * (std::abs(c * a.nu - s * a.nv) + std::abs(s * a.nu + c * a.nv));
        d = std::min(d, overlap(a.lo, a.hi, t - half, t + half));
      }
      deepest = std::max(deepest, d);
    }
    return deepest;
  }

  struct Axis {
    double nu, nv, lo, hi;  // a unit edge normal in the footprint frame and the polygon's extent along it
  };
  const GridMap& grid_;
  double hl_, hw_, reach_;
  std::vector<std::array<double, 2>> outline_;  // a polygon footprint's vertices (empty: the rectangle)
  std::vector<Axis> axes_;
  std::vector<std::pair<double, double>> cells_;
  long motions_ = 0, poses_ = 0;
};

}  // namespace bigha::testing
