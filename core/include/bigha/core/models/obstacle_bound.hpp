#pragma once
// The obstacle-aware term of a model's heuristic (PlanOptions::heuristic = kObstacle;
// obstacle_heuristic.hpp has the bound and why it is one). Each model keeps an ObstacleBound and
// returns max(its own heuristic, the bound at the state's (x, y) times its cost per metre); empty,
// the bound is 0 and the model's heuristic is what it was.
//
// A model that takes part offers, besides the SearchModel contract:
//   PoseBox target_area(Direction dir) const   the position rectangle holding every (x, y) of the
//                                              region a search in dir must reach (Forward: goal)
//   double cost_per_m() const                  a lower bound of cost per metre its origin travels
//   void set_obstacle_heuristic(Direction, ObstacleHeuristicPtr)
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <utility>

#include "bigha/core/collision.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/obstacle_heuristic.hpp"
#include "bigha/core/obstacle_heuristic_cache.hpp"

namespace bigha {

// The node size a plan's obstacle heuristic aims at, metres: cells_per_node = the whole number of map
// cells closest to it from below, at least 1 (4 on 0.1 m maps, 1 on 0.4 m ones). Measured on Berlin_0_1024
// (docs/RESULTS.md): 0.1 m nodes cost 16x the time and memory of 0.4 m ones for a bound about 1% higher.
inline constexpr double kObstacleHeuristicNodeM = 0.4;
inline int obstacle_cells_per_node(const GridMap& grid) {
  const double k = std::floor(kObstacleHeuristicNodeM / grid.resolution_m + 1e-9);
  return k >= 1 && k <= 64 ? static_cast<int>(k) : (k > 64 ? 64 : 1);
}

class ObstacleBound {
 public:
  void set(Direction dir, ObstacleHeuristicPtr h, double cost_per_m) {
    Entry& e = entries_[static_cast<int>(dir)];
    e.h = std::move(h);
    e.cost_per_m = cost_per_m;
  }
  bool has(Direction dir) const { return entries_[static_cast<int>(dir)].h != nullptr; }
  const ObstacleHeuristicPtr& get(Direction dir) const { return entries_[static_cast<int>(dir)].h; }
  // Cost units (metres or seconds); 0 without a heuristic for dir, +inf where the target cannot be reached.
  double operator()(double x_m, double y_m, Direction dir) const {
    const Entry& e = entries_[static_cast<int>(dir)];
    return e.h ? e.h->distance_m(x_m, y_m) * e.cost_per_m : 0.0;
  }

 private:
  struct Entry {
    ObstacleHeuristicPtr h;
    double cost_per_m = 0;
  };
  std::array<Entry, 2> entries_{};
};

template <class M>
concept ObstacleAwareModel = requires(M& m, const M& cm, Direction dir, ObstacleHeuristicPtr h) {
  { cm.target_area(dir) } -> std::convertible_to<PoseBox>;
  { cm.cost_per_m() } -> std::convertible_to<double>;
  m.set_obstacle_heuristic(dir, h);
};

// The clearance radius r the bound may assume for model M with this footprint: 0 for a point
// robot, else the footprint's inscribed radius about the origin; nothing (no bound) when the
// footprint model's origin is not strictly inside its footprint (r = 0 says nothing there).
template <class M>
std::optional<double> obstacle_clearance_radius_m(const Footprint& footprint) {
  if constexpr (!M::kUsesFootprint) {
    return 0.0;
  } else {
    const double r = footprint.inscribed_radius_m();
    if (!(r > 0)) return std::nullopt;
    return r;
  }
}

// Builds the obstacle heuristics of the directions asked for, or takes them from `cache` (may be
// null), and gives them to the model (cells_per_node 0: obstacle_cells_per_node). Returns false
// (nothing attached) where obstacle_clearance_radius_m gives nothing.
template <ObstacleAwareModel M>
bool attach_obstacle_heuristics(M& model, const MapSnapshotPtr& map, const Footprint& footprint, bool forward,
                                bool backward, ObstacleHeuristicCache* cache = nullptr, int cells_per_node = 0) {
  const std::optional<double> r = obstacle_clearance_radius_m<M>(footprint);
  if (!r) return false;
  if (cells_per_node < 1) cells_per_node = obstacle_cells_per_node(map->grid);
  for (const Direction dir : {Direction::kForward, Direction::kBackward}) {
    if (!(dir == Direction::kForward ? forward : backward)) continue;
    const PoseBox target = model.target_area(dir);
    model.set_obstacle_heuristic(dir, cache != nullptr ? cache->get(map, target, *r, cells_per_node)
                                                       : std::make_shared<const ObstacleHeuristic>(map, target, *r, cells_per_node));
  }
  return true;
}

}  // namespace bigha
