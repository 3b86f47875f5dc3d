#pragma once
// Footprint collision checks of a rectangular vehicle on a MapSnapshot.
//
// The state (x, y, theta) is the centre of the footprint; theta is the heading of its long axis
// (radians, counter-clockwise from +x in the REP 103 world frame: x east, y north; the same formula
// x += cos(theta), y += sin(theta) used by every model).
#include <array>
#include <memory>

#include "bigha/core/map_snapshot.hpp"

namespace bigha {

// A pose with its heading as cosine and sine: centre (x, y) in metres, (c, s) = (cos theta, sin theta).
struct PlanarPose {
  double x = 0, y = 0, c = 1, s = 0;
};

struct Footprint {
  double length_m = 2.6;  // along the heading
  double width_m = 1.6;   // across the heading
  double inscribed_radius_m() const { return 0.5 * (length_m < width_m ? length_m : width_m); }
  double circumscribed_radius_m() const;
};

// Fast and conservative: never says "free" where the exact check says "collision". Used on the
// search's hot path. Clearance at the centre against the circumscribed radius decides most poses;
// otherwise the rectangle is split into pieces, each either proven free by the distance field
// (clearance at its centre >= its half-diagonal) or split again, down to leaf pieces about a metre
// across (a cell without the snapshot's obstacle mask). The obstacle cells near a leaf, found a row at
// a time in the mask, are tested exactly against the whole footprint (separating axes). The result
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
  // by the disc of radius bend_m). Sound: "free" means no point of the footprint enters an obstacle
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
  struct Sweep;
  // The split hierarchy is the same for every pose: piece sizes per depth, precomputed.
  struct Level {
    double half_u = 0, half_v = 0, reach = 0;  // piece half-extents (u along the heading) and half-diagonal
    bool split_u = false;                      // the next split halves u (else v)
  };
  static constexpr int kMaxDepth = 8;
  bool contains(double x_m, double y_m) const { return x_m >= x_lo_ && y_m >= y_lo_ && x_m < x_hi_ && y_m < y_hi_; }
  bool pieces_free(const Pose& pose) const;
  bool piece_free(const Pose& pose, double cu, double cv, int depth) const;
  bool cells_free(const Pose& pose, double px, double py, double reach) const;
  bool masked_cells_free(const Pose& pose, double px, double py, double reach) const;
  bool axis_cover_free(const PlanarPose& a, const PlanarPose& b, double bend_m) const;
  bool sweep_piece_free(Sweep& sweep, double cu, double cv, int depth) const;
  bool sweep_cells_free(Sweep& sweep, double px, double py, double reach) const;
  MapSnapshotPtr map_;
  const GridMap* grid_;
  const DistanceField* field_;
  const ObstacleMask* mask_;
  Footprint footprint_;
  double circumscribed_m_;
  double x_lo_, y_lo_, x_hi_, y_hi_;  // the map's extent (GridMap::contains)
  double inv_resolution_;
  int pieces_;             // first split: near-square pieces along the long axis
  int leaf_depth_;         // pieces at this depth are checked cell by cell
  bool use_mask_;          // the obstacle mask covers every cell a footprint of the map can reach
  std::array<Level, kMaxDepth + 1> levels_;
};

// Exact (up to FCL's box-box test) check with FCL: the footprint as an fcl::Box against every
// obstacle cell, as a unit box, that its bounding box touches; outside the map is collision. Slow:
// for validating paths and bridges and as the test oracle.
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
