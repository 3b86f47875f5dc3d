#include "bigha/core/obstacle_heuristic_cache.hpp"

#include <stdexcept>

namespace bigha {

ObstacleHeuristicCache::ObstacleHeuristicCache(std::size_t max_bytes, std::size_t max_entries)
    : max_bytes_(max_bytes), max_entries_(max_entries) {
  if (max_entries_ == 0) throw std::invalid_argument("obstacle heuristic cache: max_entries must be >= 1");
}

bool ObstacleHeuristicCache::same_key(const ObstacleHeuristic& h, const MapSnapshot* map, const PoseBox& target,
                                      double r, int k) {
  const PoseBox& t = h.target();
  // Exact comparisons: a replanning client sends the same goal bit for bit; any other goal is another bound.
  return h.map().get() == map && h.clearance_radius_m() == r && h.cells_per_node() == k && t.x == target.x &&
         t.y == target.y && t.theta == target.theta && t.along_m == target.along_m && t.cross_m == target.cross_m;
}

ObstacleHeuristicPtr ObstacleHeuristicCache::get(const MapSnapshotPtr& map, const PoseBox& target,
                                                 double clearance_radius_m, int cells_per_node) {
  {
    std::lock_guard lock(mutex_);
    for (auto it = lru_.begin(); it != lru_.end(); ++it) {
      if (!same_key(**it, map.get(), target, clearance_radius_m, cells_per_node)) continue;
      lru_.splice(lru_.begin(), lru_, it);
      ++stats_.hits;
      return lru_.front();
    }
    ++stats_.misses;
  }
  // Built outside the lock: the admitted-node pass reads the whole map (milliseconds on a large one).
  auto built = std::make_shared<const ObstacleHeuristic>(map, target, clearance_radius_m, cells_per_node);
  const std::size_t bytes = built->memory_bytes();
  std::lock_guard lock(mutex_);
  if (bytes > max_bytes_) return built;
  for (const auto& h : lru_) {  // another plan built the same one meanwhile: share the first
    if (same_key(*h, map.get(), target, clearance_radius_m, cells_per_node)) return h;
  }
  evict_locked(bytes);
  lru_.push_front(built);
  stats_.entries = lru_.size();
  return built;
}

void ObstacleHeuristicCache::evict_locked(std::size_t incoming_bytes) {
  std::size_t total = incoming_bytes;
  for (const auto& h : lru_) total += h->memory_bytes();
  while (!lru_.empty() && (total > max_bytes_ || lru_.size() + 1 > max_entries_)) {
    total -= lru_.back()->memory_bytes();
    lru_.pop_back();
    ++stats_.evictions;
  }
  stats_.bytes = total;
}

void ObstacleHeuristicCache::keep_only_snapshot(std::string_view map_id, const MapSnapshot* current) {
  std::lock_guard lock(mutex_);
  lru_.remove_if([&](const ObstacleHeuristicPtr& h) { return h->map()->id == map_id && h->map().get() != current; });
  stats_.entries = lru_.size();
}

ObstacleHeuristicCache::Stats ObstacleHeuristicCache::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.bytes = 0;
  for (const auto& h : lru_) s.bytes += h->memory_bytes();
  return s;
}

}  // namespace bigha
