#pragma once
// An obstacle-aware lower bound of the distance a vehicle's origin must travel to reach a target
// area (PlanOptions::heuristic = kObstacle; issue 24, "goal-side reuse"). Metres, map frame.
//
// What it bounds. A model gives the set F of positions its state's origin may take along any motion
// it accepts: for the footprint models the points at distance >= r from every obstacle area, with
// r = Footprint::inscribed_radius_m() (the disc of radius r about the origin lies inside the
// footprint, and the motion rule keeps the footprint out of every obstacle cell all along a motion,
// touching allowed, so d(origin, obstacles) >= r at every instant; outside the map is obstacle);
// for point2d (r = 0) the closed squares of free cells (its segments touch only free cells). For a
// query point p, distance_m(p) <= the length of every curve in F from p to a point of the target
// area T (the position rectangle of a PoseBox: |along| <= along_m, |cross| <= cross_m; a disc is
// given as its bounding square). A path's cost is at least its length times the model's cost per
// metre (cars: metres, reverse penalty >= 1; time models: 1 / their top speed), so the bound times
// that factor is an admissible heuristic, and its max with the model's own one too.
//
// Why it is a lower bound (the grid and the discretisation). Work on nodes of k x k map cells
// (cells_per_node; side a = k * resolution). A node is *admitted* when one of its map cells is
// free and has centre_distance_m + half the cell's diagonal >= r (centre_distance_m, the distance
// to the nearest obstacle cell's centre, is at least the distance to the obstacle area, and no point
// of a cell is farther than half a diagonal from its centre): every point of F lies in the closed
// square of an admitted node. Let U be the union of the admitted nodes' closed squares (F in U).
// The graph C has the node corners as vertices; an axis edge of length a where one of the two nodes
// beside it is admitted, a diagonal of length a sqrt 2 across each admitted node: every edge lies in U.
//   Lemma 1. A straight segment in U from corner P to corner Q has a C path of length
//   octile(Q - P) <= k8 |Q - P|, k8 = sqrt(4 - 2 sqrt 2) = 1.0824 (the largest octile / Euclid ratio,
//   at 22.5 degrees). Proof, slope in [0, 1] (the others by symmetry): in column i the segment leaves
//   the grid line x = i at height y_i through the interior of node (i, floor y_i), which is
//   therefore admitted (an interior point lies in no other closed square); step from
//   (i, floor y_i) to (i + 1, floor y_{i+1}), the bottom edge or the diagonal of that node (the rows
//   differ by 0 or 1). A segment along a grid line uses edges beside which some node is admitted.
//   The steps number |dx|, |dy| of them diagonal: length octile(Q - P).
//   Lemma 2. A shortest curve in U between two corners is a polygonal line bending only at vertices of
//   U's boundary, i.e. at corners (the taut-string property of shortest paths in polygonal domains).
//   So D_C(X, Y) <= k8 L_U(X, Y) for corners X, Y, segment by segment.
// Let L be the length of a curve in F from p (in admitted node c_p) to q in T (in admitted node
// c_q), Y the corner of c_q nearest q (|q - Y| <= a / sqrt 2), X any corner of c_p: X-p and q-Y
// lie in c_p and c_q, so L_U(X, Y) <= |X - p| + L + a / sqrt 2. The Dijkstra runs from every corner
// of every admitted node within a / sqrt 2 of T (c_q is one), so D(X) <= k8 L_U(X, Y) and
//     L >= max over the corners X of c_p of (D(X) / k8 - |X - p|) - a / sqrt 2 =: distance_m(p).
// Rounding: D is summed in double, stored rounded down to float, and the result shrunk by a relative
// 1e-9 plus 1e-9 m. When no corner of c_p reaches T, no curve does: +infinity. A point whose node is
// not admitted (not a state the model accepts) gets 0. The k8 factor costs up to 8% in open space,
// where the model's own heuristic (Euclidean, Reeds-Shepp) is the larger one anyway.
//
// Computation: lazily, a Dijkstra from the target corners that settles nodes in order of distance
// and stops as soon as the queried corners are settled; later queries resume it. Memory: 13 bytes
// per corner (a 4-bit mask of the admitted nodes around it, the settled value as float, the tentative
// one as double) plus the heap. Thread-safe: settled values are read without a lock (atomics), the
// resumption is under a mutex, so one instance may serve many searches (the daemon's cache per (map,
// version, target area, r)); a plan builds one per direction (Forward: the goal area, Backward: the
// start area), each used by its direction's thread.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <vector>

#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/pose_box.hpp"

namespace bigha {

// PlanOptions::heuristic: the model's own heuristic, or its max with the obstacle-aware bound.
enum class HeuristicKind : uint8_t { kModel, kObstacle };
inline constexpr std::string_view to_string(HeuristicKind h) { return h == HeuristicKind::kObstacle ? "obstacle" : "model"; }
inline std::optional<HeuristicKind> parse_heuristic_kind(std::string_view s) {
  if (s == "model") return HeuristicKind::kModel;
  if (s == "obstacle") return HeuristicKind::kObstacle;
  return std::nullopt;
}

class ObstacleHeuristic {
 public:
  // target: only its position rectangle counts (the heading band is ignored). clearance_radius_m: r
  // above (>= 0). cells_per_node: k >= 1 (a coarser graph: less memory and time, a looser bound).
  // Throws std::invalid_argument without a map or for a negative or non-finite radius or k < 1.
  ObstacleHeuristic(MapSnapshotPtr map, const PoseBox& target, double clearance_radius_m, int cells_per_node = 1);

  // The lower bound above, metres (0 outside the map or off the admitted nodes, +inf when T cannot be
  // reached). Settles the Dijkstra as far as needed.
  double distance_m(double x_m, double y_m) const;

  // The whole map at once (for measurements: the cost of the eager alternative).
  void settle_all() const;

  const MapSnapshotPtr& map() const { return map_; }
  const PoseBox& target() const { return target_; }
  double clearance_radius_m() const { return radius_m_; }
  int cells_per_node() const { return k_; }
  double node_size_m() const { return node_m_; }
  std::size_t corners() const { return mask_.size(); }
  std::size_t settled_corners() const { return settled_count_.load(std::memory_order_relaxed); }
  // Bytes held now (arrays and the heap's capacity as of the last settling step); takes no lock.
  std::size_t memory_bytes() const;

 private:
  static constexpr float kUnsettled = -1.0f;
  struct HeapEntry {
    double d;
    uint32_t corner;
  };
  // Settled value of a corner, settling the Dijkstra up to it; +inf when it cannot reach T.
  double corner_distance_m(uint32_t corner) const;
  void settle_until(uint32_t corner) const;  // requires mutex_
  bool settle_one() const;                   // requires mutex_; false when the heap is empty

  MapSnapshotPtr map_;
  PoseBox target_;
  double radius_m_;
  int k_;
  double node_m_;
  double origin_x_m_, origin_y_m_;
  int nodes_x_, nodes_y_;  // nodes per axis; corners (nodes_x_ + 1) x (nodes_y_ + 1)
  // Per corner: bit 0 the node to its south-west is admitted, 1 south-east, 2 north-west, 3 north-east.
  std::vector<uint8_t> mask_;
  mutable std::vector<std::atomic<float>> settled_;  // kUnsettled until settled
  mutable std::mutex mutex_;
  mutable std::vector<double> tentative_;  // under mutex_
  mutable std::vector<HeapEntry> heap_;    // under mutex_; a min-heap on d
  mutable std::atomic<bool> exhausted_{false};
  mutable std::atomic<std::size_t> settled_count_{0};
  mutable std::atomic<std::size_t> heap_bytes_{0};  // heap_.capacity() in bytes, published under mutex_
};

using ObstacleHeuristicPtr = std::shared_ptr<const ObstacleHeuristic>;

}  // namespace bigha
