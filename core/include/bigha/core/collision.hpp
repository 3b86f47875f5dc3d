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
class FastCollisionChecker {
 public:
  FastCollisionChecker(MapSnapshotPtr map, Footprint footprint);
  bool is_free(double x_m, double y_m, double theta_rad) const;
  // The same with the heading given by its cosine and sine (for callers that carry them).
  bool is_free(double x_m, double y_m, double cos_theta, double sin_theta) const;
  // The same for a caller that has already looked up map().clearance.clearance_m(x_m, y_m) (any
  // lower bound of the clearance gives the same answer).
  bool is_free_with_clearance(double x_m, double y_m, double cos_theta, double sin_theta, double clearance_m) const;
  const Footprint& footprint() const { return footprint_; }
  const MapSnapshot& map() const { return *map_; }
  const MapSnapshotPtr& map_ptr() const { return map_; }

 private:
  struct Pose;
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
