#pragma once
// Obstacle heuristics kept across plans (issue 24, goal-side reuse). A vehicle that replans 25 times a
// second towards one goal on one map version asks for the same bound every tick: the first plan builds
// it and settles the part its search queries; later plans read what is settled and resume the
// Dijkstra from where it stopped (ObstacleHeuristic is built for many concurrent readers).
//
// Key: the map snapshot by identity (a snapshot is immutable, and a daemon holds one per map version),
// the target area's position rectangle (the heading band plays no part in the bound), the clearance
// radius and the node size. An entry holds its snapshot alive, so the owner of the maps drops the
// entries of superseded versions (keep_only_snapshot). Bounded by bytes (the sum of the entries'
// memory_bytes, which grows as they settle, measured at each lookup) and by entries; the least recently
// used entry leaves first. A heuristic whose first measure is over the byte bound is not kept. A plan
// that holds an evicted entry keeps using it (a shared pointer), as it would an uncached one.
// Thread-safe.
#include <cstddef>
#include <cstdint>
#include <list>
#include <mutex>
#include <string_view>

#include "bigha/core/obstacle_heuristic.hpp"

namespace bigha {

class ObstacleHeuristicCache {
 public:
  struct Stats {
    uint64_t hits = 0, misses = 0, evictions = 0;
    std::size_t entries = 0, bytes = 0;  // bytes: at the last lookup
  };

  // Throws std::invalid_argument for max_entries 0.
  ObstacleHeuristicCache(std::size_t max_bytes, std::size_t max_entries);

  // The cached heuristic for these arguments, or a new one (then kept while the bounds allow).
  // Throws as the ObstacleHeuristic constructor does.
  ObstacleHeuristicPtr get(const MapSnapshotPtr& map, const PoseBox& target, double clearance_radius_m,
                           int cells_per_node);

  // Drops the entries of map `map_id` on any snapshot but `current` (a new version was applied;
  // versions may restart in a new epoch, so the snapshot, not its version, says which is current).
  void keep_only_snapshot(std::string_view map_id, const MapSnapshot* current);

  Stats stats() const;
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  static bool same_key(const ObstacleHeuristic& h, const MapSnapshot* map, const PoseBox& target, double r, int k);
  void evict_locked(std::size_t incoming_bytes);  // requires mutex_

  const std::size_t max_bytes_, max_entries_;
  mutable std::mutex mutex_;
  std::list<ObstacleHeuristicPtr> lru_;  // most recently used first
  Stats stats_;
};

}  // namespace bigha
