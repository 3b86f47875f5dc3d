// The exact footprint check: the vehicle as an FCL box (a rectangle) or convex prism (a polygon
// extruded along z) against each obstacle cell as a box.
//
// Boundary cases: a footprint that only touches an obstacle cell's edge or corner may be reported
// either way (FCL's box-box test decides); a footprint whose corners lie exactly on the map border is
// inside the map (free unless it hits an obstacle).
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "bigha/core/collision.hpp"

namespace bigha {

namespace {
constexpr double kBoxThickness = 1.0;  // metres along z; both boxes sit at z = 0, so z never separates them

// The polygon (counter-clockwise) as a prism from z = -t/2 to t/2: vertices 0..n-1 below, n..2n-1
// above; faces listed as FCL wants them (the count, then the indices counter-clockwise seen from
// outside).
std::shared_ptr<fcl::Convexd> prism(const std::vector<std::array<double, 2>>& polygon) {
  const int n = static_cast<int>(polygon.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (const double z : {-0.5 * kBoxThickness, 0.5 * kBoxThickness}) {
    for (const auto& [u, v] : polygon) vertices->emplace_back(u, v, z);
  }
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(n);  // top, seen from above
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  faces->push_back(n);  // bottom, seen from below
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  for (int i = 0; i < n; ++i) {  // the side of edge i -> j, seen from outside
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  return std::make_shared<fcl::Convexd>(vertices, n + 2, faces, true);
}
}  // namespace

struct ExactCollisionChecker::Impl {
  MapSnapshotPtr map;
  Footprint footprint;
  std::vector<std::array<double, 2>> outline;  // the rectangle's corners or the polygon's vertices (u, v)
  FootprintBox box;                             // in the footprint frame
  std::shared_ptr<fcl::CollisionGeometryd> vehicle;
  fcl::Boxd cell;
  fcl::CollisionRequestd request;  // one contact is enough: we only ask whether they collide

  Impl(MapSnapshotPtr m, Footprint f)
      : map(std::move(m)),
        footprint(std::move(f)),
        box(footprint.bounding_box_m()),
        cell(map->grid.resolution_m, map->grid.resolution_m, kBoxThickness) {
    if (footprint.is_polygon()) {
      outline = footprint.polygon_m;
      vehicle = prism(outline);
    } else {
      outline = {{box.u_min_m, box.v_min_m}, {box.u_max_m, box.v_min_m}, {box.u_max_m, box.v_max_m}, {box.u_min_m, box.v_max_m}};
      vehicle = std::make_shared<fcl::Boxd>(footprint.length_m, footprint.width_m, kBoxThickness);
    }
  }

  bool is_free(double x, double y, double theta) const {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) return false;
    const GridMap& grid = map->grid;
    const double c = std::cos(theta), s = std::sin(theta);
    // The cells' filter works in the frame of the footprint's bounding box: its centre and half sizes.
    const double bu = 0.5 * (box.u_min_m + box.u_max_m), bv = 0.5 * (box.v_min_m + box.v_max_m);
    const double hl = 0.5 * (box.u_max_m - box.u_min_m), hw = 0.5 * (box.v_max_m - box.v_min_m);
    const double bx = x + bu * c - bv * s, by = y + bu * s + bv * c;

    // The footprint is convex, so it lies inside the map exactly when its corners (vertices) do.
    double x_min = x, x_max = x, y_min = y, y_max = y;
    for (const auto& [a, b] : outline) {
      const double cx = x + a * c - b * s;
      const double cy = y + a * s + b * c;
      x_min = std::min(x_min, cx);
      x_max = std::max(x_max, cx);
      y_min = std::min(y_min, cy);
      y_max = std::max(y_max, cy);
    }
    if (x_min < grid.origin_x_m || y_min < grid.origin_y_m || x_max > grid.origin_x_m + grid.width_m() ||
        y_max > grid.origin_y_m + grid.height_m()) {
      return false;
    }

    const fcl::Transform3d vehicle_pose =
        fcl::Translation3d(x, y, 0.0) * fcl::AngleAxisd(theta, fcl::Vector3d::UnitZ());
    const double res = grid.resolution_m;
    // A cell lies within half its diagonal of its centre: a cell centre farther than that outside the
    // footprint's bounding box (in the vehicle frame) cannot touch it, so FCL only sees cells that might.
    const double reach = 0.5 * std::sqrt(2.0) * res;
    const int c0 = std::max(0, grid.col_of(x_min)), c1 = std::min(grid.width - 1, grid.col_of(x_max));
    const int r0 = std::max(0, grid.row_of(y_min)), r1 = std::min(grid.height - 1, grid.row_of(y_max));
    for (int row = r0; row <= r1; ++row) {
      const uint8_t* line = grid.traversability.data() + grid.index(0, row);
      const double cy = grid.y_of(row);
      for (int col = c0; col <= c1; ++col) {
        if (line[col] != 0) continue;
        const double cx = grid.x_of(col);
        const double along = (cx - bx) * c + (cy - by) * s;
        const double across = -(cx - bx) * s + (cy - by) * c;
        if (std::abs(along) > hl + reach || std::abs(across) > hw + reach) continue;
        fcl::Transform3d cell_pose = fcl::Transform3d::Identity();
        cell_pose.translation() = fcl::Vector3d(cx, cy, 0.0);
        fcl::CollisionResultd result;
        fcl::collide(vehicle.get(), vehicle_pose, &cell, cell_pose, request, result);
        if (result.isCollision()) return false;
      }
    }
    return true;
  }
};

ExactCollisionChecker::ExactCollisionChecker(MapSnapshotPtr map, Footprint footprint) {
  if (!map) throw std::invalid_argument("ExactCollisionChecker needs a map");
  if (footprint.is_polygon()) {
    if (const auto e = normalize_footprint(footprint)) throw std::invalid_argument("ExactCollisionChecker: footprint " + e->text());
  } else if (!(footprint.length_m > 0) || !(footprint.width_m > 0) || !std::isfinite(footprint.length_m) ||
      !std::isfinite(footprint.width_m)) {
    throw std::invalid_argument("ExactCollisionChecker: footprint length and width must be positive metres");
  }
  impl_ = std::make_unique<Impl>(std::move(map), std::move(footprint));
}
ExactCollisionChecker::~ExactCollisionChecker() = default;
ExactCollisionChecker::ExactCollisionChecker(ExactCollisionChecker&&) noexcept = default;
ExactCollisionChecker& ExactCollisionChecker::operator=(ExactCollisionChecker&&) noexcept = default;

bool ExactCollisionChecker::is_free(double x_m, double y_m, double theta_rad) const {
  return impl_->is_free(x_m, y_m, theta_rad);
}

}  // namespace bigha
