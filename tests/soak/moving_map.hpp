#pragma once
// The soak's map: the generated city plus one moving obstacle, and the versions the publisher sent.
#include <algorithm>
#include <cstdint>
#include <map>
#include <mutex>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_snapshot.hpp"

namespace bigha::soak {

// The map: the generated city plus one moving obstacle (a 1 m block) that slides along a street.
// Version v of the map is the base with the block at the position recorded for v.
struct MovingMap {
  GridMap base;
  CityLayout layout;
  int strip_col0 = 0, strip_row0 = 0, strip_w = 0, strip_h = 0;  // the patched window
  int block = 10;                                                 // cells

  explicit MovingMap(uint64_t seed) : base(generate_city_map(seed)), layout(city_layout(seed)) {
    // A horizontal street in the east half; the strip spans 16 m of it.
    const CellSpan street = layout.street_rows[layout.street_rows.size() / 2];
    strip_row0 = street.begin;
    strip_h = street.size();
    strip_col0 = std::min(base.width - 1, layout.wall_cols.end + 20);
    strip_w = std::min(160, base.width - strip_col0);
    block = std::min(block, strip_h);
  }
  int positions() const { return std::max(1, 2 * (strip_w - block)); }
  int block_col(int pos) const {  // back and forth
    const int span = strip_w - block;
    const int p = pos % positions();
    return strip_col0 + (p <= span ? p : 2 * span - p);
  }
  int block_row() const { return strip_row0 + (strip_h - block) / 2; }
  GridMap full(int pos) const {
    GridMap g = base;
    const int c0 = block_col(pos), r0 = block_row();
    for (int r = r0; r < r0 + block; ++r) {
      for (int c = c0; c < c0 + block; ++c) g.traversability[g.index(c, r)] = 0;
    }
    return g;
  }
  GridMap patch(int pos) const {
    const GridMap g = full(pos);
    GridMap p;
    p.width = strip_w;
    p.height = strip_h;
    p.resolution_m = g.resolution_m;
    p.traversability.resize(static_cast<std::size_t>(strip_w) * strip_h);
    for (int r = 0; r < strip_h; ++r) {
      for (int c = 0; c < strip_w; ++c) p.traversability[static_cast<std::size_t>(r) * strip_w + c] = g.traversability[g.index(strip_col0 + c, strip_row0 + r)];
    }
    return p;
  }
  // Is the cell (col, row) within `margin` cells of the strip?
  bool near_strip(int col, int row, int margin) const {
    return col >= strip_col0 - margin && col < strip_col0 + strip_w + margin && row >= strip_row0 - margin &&
           row < strip_row0 + strip_h + margin;
  }
};

// Map versions the publisher sent (version -> obstacle position), and snapshots built on demand.
class VersionStore {
 public:
  explicit VersionStore(const MovingMap& m) : map_(m) {}
  void record(uint64_t version, int pos) {
    std::lock_guard lock(mutex_);
    positions_[version] = pos;
    while (positions_.size() > 4096) positions_.erase(positions_.begin());
  }
  // Null if the version was never published (or is too old to be remembered).
  MapSnapshotPtr snapshot(uint64_t version) {
    int pos = 0;
    {
      std::lock_guard lock(mutex_);
      auto it = positions_.find(version);
      if (it == positions_.end()) return nullptr;
      pos = it->second;
      auto c = cache_.find(pos);
      if (c != cache_.end()) return c->second;
    }
    MapSnapshotPtr s = MapSnapshot::build(map_.full(pos), "soak", version);
    std::lock_guard lock(mutex_);
    if (cache_.size() > 64) cache_.clear();
    cache_[pos] = s;
    return s;
  }
  std::size_t count() const {
    std::lock_guard lock(mutex_);
    return positions_.size();
  }

 private:
  const MovingMap& map_;
  mutable std::mutex mutex_;
  std::map<uint64_t, int> positions_;
  std::map<int, MapSnapshotPtr> cache_;  // by obstacle position: the grid only depends on it
};

}  // namespace bigha::soak
