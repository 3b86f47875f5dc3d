#pragma once
// Footprint collision checks of a vehicle on a MapSnapshot: a rectangle centred on the state, or a
// convex polygon given in the state's frame.
//
// The state (x, y, theta) is the origin of the footprint's frame; theta is the heading (radians,
// counter-clockwise from +x in the REP 103 world frame: x east, y north; the same formula
// x += cos(theta), y += sin(theta) used by every model). The footprint frame has u along the heading
// and v to its left, in metres.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bigha/core/map_snapshot.hpp"

namespace bigha {

// A pose with its heading as cosine and sine: centre (x, y) in metres, (c, s) = (cos theta, sin theta).
struct PlanarPose {
  double x = 0, y = 0, c = 1, s = 0;
};

// A box in the footprint's frame: u (along the heading) and v (to its left) ranges, metres.
struct FootprintBox {
  double u_min_m = 0, u_max_m = 0, v_min_m = 0, v_max_m = 0;
};

// The vehicle's outline. Either the rectangle length_m x width_m centred on the state with its long
// axis along the heading (polygon_m empty), or the convex polygon polygon_m: 3 to 16 vertices
// (u, v) in the footprint frame, metres, counter-clockwise once normalised (normalize_footprint
// accepts either order and puts clockwise input in counter-clockwise order). The state's origin need
// not lie inside the polygon (the rear axle of a car drawn from its bumpers, say).
//
// For a polygon, length_m and width_m are its bounding box's extents in the footprint frame
// (u_max - u_min, v_max - v_min): normalize_footprint sets them, overwriting what was given. Code
// that needs the outline uses polygon_m or bounding_box_m(), never length_m and width_m alone (they
// do not say where the box lies); the kinodynamic car's attitude corners (+-length_m / 2,
// +-width_m / 2 about the state) are the one use of the box's extents alone.
struct Footprint {
  double length_m = 2.6;  // along the heading (a polygon: its bounding box's extent in u)
  double width_m = 1.6;   // across the heading (a polygon: its bounding box's extent in v)
  std::vector<std::array<double, 2>> polygon_m{};  // empty: the rectangle; else (u, v) vertices, metres

  bool is_polygon() const { return !polygon_m.empty(); }
  // The largest disc centred at the state's origin inside the footprint (0 if the origin is not
  // inside it), metres. Either vertex order.
  double inscribed_radius_m() const;
  // The smallest disc centred at the state's origin holding the footprint (the farthest vertex),
  // metres.
  double circumscribed_radius_m() const;
  // The bounding box in the footprint frame (the rectangle: +-length_m / 2, +-width_m / 2).
  FootprintBox bounding_box_m() const;
};

inline constexpr int kMinFootprintVertices = 3;
inline constexpr int kMaxFootprintVertices = 16;
inline constexpr double kMinFootprintExtentM = 0.01;
inline constexpr double kMaxFootprintExtentM = 100.0;

// Why a footprint is refused: the field ("length_m", "width_m", "polygon_m", "polygon_m[3]") and
// what is wrong with it, with units.
struct FootprintProblem {
  std::string field;
  std::string message;
  std::string text() const;  // "field: message"
};

// The one footprint check (the planner's kInvalidFootprint, vehicle profiles, the service). A
// rectangle: length_m and width_m 0.01..100 m, neither more than 100 times the other. A polygon:
// 3..16 finite vertices, each coordinate within 100 m of the origin, strictly convex (no three
// consecutive vertices on one line, no repeated vertex, going round the outline once), its bounding
// box's extents 0.01..100 m and neither more than 100 times the other. Either vertex order is fine.
std::optional<FootprintProblem> footprint_problem(const Footprint& footprint);
// The same check; when it passes, also puts a polygon's vertices in counter-clockwise order and sets
// its length_m and width_m from its bounding box. A rectangle is left as it is.
std::optional<FootprintProblem> normalize_footprint(Footprint& footprint);

// Fast and conservative: never says "free" where the exact check says "collision". Used on the
// search's hot path. Clearance at the centre against the circumscribed radius decides most poses;
// otherwise the footprint's bounding box (the rectangle itself, or a polygon's box in the footprint
// frame, off the origin where it is not centred) is split into pieces, each either proven free by the distance field
// (clearance at its centre >= its half-diagonal) or split again, down to leaf pieces about a metre
// across (a cell without the snapshot's obstacle mask). The obstacle cells near a leaf, found a row at
// a time in the mask, are tested exactly against the whole footprint (separating axes: the world
// axes and the rectangle's axes or the polygon's edge normals; a piece proven free proves the part of
// a polygon inside it free). The result
// equals the exact answer except for poses that only touch an obstacle; it does not depend on the
// leaf size or on how the heading is given.
//
// Touching is free, everywhere: a footprint (or a swept region) and an obstacle cell collide when
// their interiors overlap; shapes that share only boundary points are apart: separated() for a
// pose's separating axes, strict comparisons for a swept hull's cells (collision.cpp, Sweep).
//
// motion_free is the one rule for motions (edges' steps, connection steps, bridges, the validator):
// see its comment and DESIGN.md section 3.
class FastCollisionChecker {
 public:
  // A polygon footprint is normalised (normalize_footprint); an invalid one throws
  // std::invalid_argument with the problem.
  FastCollisionChecker(MapSnapshotPtr map, Footprint footprint);
  bool is_free(double x_m, double y_m, double theta_rad) const;
  // The same with the heading given by its cosine and sine (for callers that carry them).
  bool is_free(double x_m, double y_m, double cos_theta, double sin_theta) const;
  // The same for a caller that has already looked up map().clearance.clearance_m(x_m, y_m) (any
  // lower bound of the clearance gives the same answer).
  bool is_free_with_clearance(double x_m, double y_m, double cos_theta, double sin_theta, double clearance_m) const;

  // The motion rule. True when the footprint is free along a motion from pose a to pose b during
  // which no point of the footprint strays more than bend_m (metres, >= 0) from the straight segment
  // between its own positions at a and b. Every position of such a point lies within bend_m of that
  // segment, and the segment lies in the convex hull of the footprints at a and b, so the motion
  // sweeps a subset of H = conv(F(a) u F(b)) grown by bend_m; H is what is tested, exactly (its
  // vertices are those of the two footprints grown by bend_m on every side, which contain F grown
  // by the disc of radius bend_m: a rectangle's corners pushed out by bend_m along both of its axes,
  // a polygon's vertices each moved by (+-bend_m, +-bend_m) in the footprint frame, i.e. F plus a
  // square of half side bend_m, which holds F plus the disc). Sound: "free" means no point of the footprint enters an obstacle
  // cell anywhere along the motion. With a == b and bend_m == 0 it is is_free. Regions of H are
  // first proven free with the clearance field (discs around the midpoints of pieces of the
  // footprint that cover the piece at a, at b and in between), the rest cell by cell. Both centres
  // must lie in the map (outside is obstacle).
  bool motion_free(const PlanarPose& a, const PlanarPose& b, double bend_m) const;

  // Whether a shape and a cell are apart along one axis: the distance between their centres'
  // projections against the sum of their half-extents on it. Equal means touching, which is free.
  static bool separated(double centre_distance, double half_extents) { return centre_distance >= half_extents; }
  const Footprint& footprint() const { return footprint_; }
  const MapSnapshot& map() const { return *map_; }
  const MapSnapshotPtr& map_ptr() const { return map_; }

 private:
  struct Pose;
  struct PolygonPose;
  struct Sweep;
  // The split hierarchy is the same for every pose: piece sizes per depth, precomputed.
  struct Level {
    double half_u = 0, half_v = 0, reach = 0;  // piece half-extents (u along the heading) and half-diagonal
    bool split_u = false;                      // the next split halves u (else v)
  };
  static constexpr int kMaxDepth = 8;
  bool contains(double x_m, double y_m) const { return x_m >= x_lo_ && y_m >= y_lo_ && x_m < x_hi_ && y_m < y_hi_; }
  bool pose_free(double x_m, double y_m, double cos_theta, double sin_theta) const;
  // P: Pose (the rectangle) or PolygonPose; the same hierarchy over the footprint's bounding box.
  template <class P>
  bool pieces_free(const P& pose) const;
  template <class P>
  bool piece_free(const P& pose, double cu, double cv, int depth) const;
  template <class P>
  bool cells_free(const P& pose, double px, double py, double reach) const;
  template <class P>
  bool masked_cells_free(const P& pose, double px, double py, double reach) const;
  bool axis_cover_free(const PlanarPose& a, const PlanarPose& b, double bend_m) const;
  bool sweep_piece_free(Sweep& sweep, double cu, double cv, int depth) const;
  bool sweep_cells_free(Sweep& sweep, double px, double py, double reach) const;
  MapSnapshotPtr map_;
  const GridMap* grid_;
  const DistanceField* field_;
  const ObstacleMask* mask_;
  Footprint footprint_;
  double circumscribed_m_;
  // The footprint's bounding box in its frame: centre (box_u_, box_v_), half extents, and the
  // first piece's low u end. The rectangle: centre 0, half its length and width.
  double box_u_ = 0, box_v_ = 0, box_half_u_ = 0, box_half_v_ = 0, box_u_lo_ = 0;
  // A polygon (footprint_.polygon_m counter-clockwise): vertices, unit outward edge normals (edge k
  // from vertex k to k + 1) and the polygon's extent [normal_lo_, normal_hi_] along each.
  int vertices_ = 0;
  std::array<double, kMaxFootprintVertices> vu_{}, vv_{}, nu_{}, nv_{}, normal_lo_{}, normal_hi_{};
  double x_lo_, y_lo_, x_hi_, y_hi_;  // the map's extent (GridMap::contains)
  double inv_resolution_;
  int pieces_;             // first split: near-square pieces along the long axis
  int leaf_depth_;         // pieces at this depth are checked cell by cell
  bool use_mask_;          // the obstacle mask covers every cell a footprint of the map can reach
  std::array<Level, kMaxDepth + 1> levels_;
};

// Exact (up to FCL's narrow phase) check with FCL: the footprint as an fcl::Box (a rectangle) or an
// fcl::Convex prism (a polygon extruded along z) against every obstacle cell, as a box, that its
// bounding box touches; outside the map is collision. Slow: for validating paths and bridges and as
// the test oracle. A polygon footprint is normalised; an invalid one throws std::invalid_argument.
class ExactCollisionChecker {
 public:
  ExactCollisionChecker(MapSnapshotPtr map, Footprint footprint);
  ~ExactCollisionChecker();
  ExactCollisionChecker(ExactCollisionChecker&&) noexcept;
  ExactCollisionChecker& operator=(ExactCollisionChecker&&) noexcept;
  bool is_free(double x_m, double y_m, double theta_rad) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bigha
