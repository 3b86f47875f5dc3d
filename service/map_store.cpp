#include "map_store.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

namespace bigha::service {

MapStore::MapStore(uint32_t max_maps, uint64_t max_map_cells)
    : max_maps_(max_maps), max_map_cells_(max_map_cells), worker_([this] { worker_loop(); }) {}

MapStore::~MapStore() { stop(); }

void MapStore::stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
    queue_.clear();
  }
  queue_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

MapSnapshotPtr MapStore::get(const std::string& map_id) const {
  std::lock_guard lock(maps_mutex_);
  auto it = maps_.find(map_id);
  return it == maps_.end() ? nullptr : it->second;
}

std::vector<MapInfo> MapStore::list() const {
  std::lock_guard lock(maps_mutex_);
  std::vector<MapInfo> out;
  for (const auto& [id, snap] : maps_) out.push_back({id, snap->version, snap->grid.width, snap->grid.height});
  return out;
}

void MapStore::install(MapSnapshotPtr snapshot) {
  std::lock_guard lock(maps_mutex_);
  if (!maps_.count(snapshot->id) && maps_.size() >= max_maps_) {
    throw std::invalid_argument("map '" + snapshot->id + "': the daemon already holds limits.max_maps = " +
                                std::to_string(max_maps_) + " maps");
  }
  maps_[snapshot->id] = std::move(snapshot);
}

void MapStore::set_on_installed(std::function<void(const MapInfo&)> callback) {
  std::lock_guard lock(queue_mutex_);
  on_installed_ = std::move(callback);
}

void MapStore::submit(MapUpdateData update) {
  {
    std::lock_guard lock(queue_mutex_);
    if (stopping_) return;
    queue_.push_back(std::move(update));
  }
  queue_cv_.notify_one();
}

void MapStore::worker_loop() {
  std::unique_lock lock(queue_mutex_);
  while (true) {
    queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    std::deque<MapUpdateData> batch;
    batch.swap(queue_);
    lock.unlock();
    try {
      apply_batch(std::move(batch));
    } catch (const std::exception& e) {
      spdlog::error("map store: {}", e.what());
    }
    lock.lock();
  }
}

std::string MapStore::apply_to(GridMap& grid, uint64_t& version, bool& have_grid, MapUpdateData& u) const {
  std::ostringstream why;
  if (have_grid && u.version <= version) {
    why << "version " << u.version << " is not newer than the version " << version << " the daemon holds";
    return why.str();
  }
  const uint64_t cells = static_cast<uint64_t>(std::max(u.grid.width, 0)) * static_cast<uint64_t>(std::max(u.grid.height, 0));
  if (u.grid.width <= 0 || u.grid.height <= 0 || cells > max_map_cells_) {
    why << u.grid.width << " x " << u.grid.height << " cells is empty or exceeds limits.max_map_cells = " << max_map_cells_;
    return why.str();
  }
  if (u.grid.traversability.size() != cells || (!u.grid.elevation_m.empty() && u.grid.elevation_m.size() != cells) ||
      (!u.grid.unknown.empty() && u.grid.unknown.size() != cells)) {
    why << "layer sizes do not match " << u.grid.width << " x " << u.grid.height;
    return why.str();
  }
  if (!u.is_patch) {
    // Checked here, per update: a full map that fails only when the batch's snapshot is built would
    // take every valid update of the same batch down with it.
    try {
      u.grid.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    grid = std::move(u.grid);
    version = u.version;
    have_grid = true;
    return {};
  }
  if (!have_grid) return "a patch for a map this daemon does not hold (a full map must come first)";
  if (u.base_version != 0 && u.base_version != version) {
    why << "the patch applies to version " << u.base_version << " but the daemon holds " << version;
    return why.str();
  }
  if (u.patch_col < 0 || u.patch_row < 0 || int64_t{u.patch_col} + u.grid.width > grid.width ||
      int64_t{u.patch_row} + u.grid.height > grid.height) {
    why << "the patch (" << u.grid.width << " x " << u.grid.height << " at column " << u.patch_col << ", row "
        << u.patch_row << ") leaves the " << grid.width << " x " << grid.height << " map";
    return why.str();
  }
  if (!u.grid.elevation_m.empty() && !grid.has_elevation()) return "the patch carries elevation but the map has none";
  for (std::size_t i = 0; i < u.grid.elevation_m.size(); ++i) {
    if (!std::isfinite(u.grid.elevation_m[i])) {
      const auto w = static_cast<std::size_t>(u.grid.width);
      why << "the patch has a non-finite elevation at patch cell (" << i % w << ", " << i / w << ")";
      return why.str();
    }
  }
  write_patch(grid, u.patch_col, u.patch_row, u.grid);
  version = u.version;
  return {};
}

void MapStore::reject(const std::string& map_id, uint64_t version, const std::string& reason) {
  spdlog::warn("map '{}' version {}: {}; dropped", map_id, version, reason);
  MapRejection rejection{map_id, version, reason};
  {
    std::lock_guard lock(rejections_mutex_);
    rejections_.push_back(rejection);
    while (rejections_.size() > kRecentRejections) rejections_.pop_front();
  }
  std::function<void(const MapRejection&)> callback;
  {
    std::lock_guard lock(queue_mutex_);
    callback = on_rejected_;
  }
  if (callback) callback(rejection);
}

void MapStore::set_on_rejected(std::function<void(const MapRejection&)> callback) {
  std::lock_guard lock(queue_mutex_);
  on_rejected_ = std::move(callback);
}

std::vector<MapRejection> MapStore::recent_rejections() const {
  std::lock_guard lock(rejections_mutex_);
  return {rejections_.begin(), rejections_.end()};
}

void MapStore::apply_batch(std::deque<MapUpdateData> batch) {
  // Working copies per map id, in order of arrival; each is built into a snapshot once.
  struct Working {
    GridMap grid;
    uint64_t version = 0;
    bool have_grid = false;
    bool changed = false;
    int applied = 0;
  };
  std::map<std::string, Working> work;
  for (auto& u : batch) {
    auto it = work.find(u.map_id);
    if (it == work.end()) {
      Working w;
      if (MapSnapshotPtr current = get(u.map_id)) {
        w.version = current->version;
        w.have_grid = true;
        // Copy on write: the copy is only made when a patch needs the current cells.
        if (u.is_patch) w.grid = current->grid;
      }
      it = work.emplace(u.map_id, std::move(w)).first;
    }
    Working& w = it->second;
    if (u.is_patch && w.have_grid && w.grid.empty()) {
      if (MapSnapshotPtr current = get(u.map_id)) w.grid = current->grid;
    }
    const uint64_t version = u.version;
    if (std::string why = apply_to(w.grid, w.version, w.have_grid, u); why.empty()) {
      w.changed = true;
      ++w.applied;
    } else {
      reject(u.map_id, version, why);
    }
  }
  for (auto& [id, w] : work) {
    if (!w.changed) continue;
    {
      std::lock_guard lock(maps_mutex_);
      if (!maps_.count(id) && maps_.size() >= max_maps_) {
        reject(id, w.version, "the daemon already holds limits.max_maps = " + std::to_string(max_maps_) + " maps");
        continue;
      }
    }
    MapSnapshotPtr snapshot;
    try {
      snapshot = MapSnapshot::build(std::move(w.grid), id, w.version);
    } catch (const std::exception& e) {
      reject(id, w.version, e.what());
      continue;
    }
    MapInfo info{id, snapshot->version, snapshot->grid.width, snapshot->grid.height};
    {
      std::lock_guard lock(maps_mutex_);
      auto& slot = maps_[id];
      if (slot && slot->version >= snapshot->version) continue;
      slot = std::move(snapshot);
    }
    spdlog::info("map '{}' version {} installed ({} x {} cells, {} update(s) applied)", id, info.version, info.width,
                 info.height, w.applied);
    std::function<void(const MapInfo&)> callback;
    {
      std::lock_guard lock(queue_mutex_);
      callback = on_installed_;
    }
    if (callback) callback(info);
  }
}

}  // namespace bigha::service
