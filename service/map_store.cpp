#include "map_store.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

#include "memory_budget.hpp"

namespace bigha::service {

namespace {
constexpr const char* kRepeat = "-";  // apply_to: the version held, sent again

std::string megabytes(uint64_t bytes) {
  std::ostringstream out;
  out.precision(1);
  out << std::fixed << static_cast<double>(bytes) / static_cast<double>(kMiB) << " MB";
  return out.str();
}
}  // namespace

// A map's state while a batch of updates is applied to it.
struct MapStore::Working {
  GridMap grid;
  uint32_t epoch = 0;
  uint64_t version = 0;
  bool have_grid = false;  // held, and owned (an unowned map starts over like a new one)
  std::string owner;
  std::string owner_at_start;  // release_owner() may clear it while the batch is applied
  bool changed = false;
  int applied = 0;
};

MapStore::MapStore(MapStoreLimits limits) : limits_(std::move(limits)), worker_([this] { worker_loop(); }) {}

MapStore::~MapStore() { stop(); }

void MapStore::stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
    queue_.clear();
    queued_bytes_ = 0;
  }
  queue_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

MapSnapshotPtr MapStore::get(const std::string& map_id) const {
  std::lock_guard lock(maps_mutex_);
  auto it = maps_.find(map_id);
  return it == maps_.end() ? nullptr : it->second.snapshot;
}

std::vector<MapInfo> MapStore::list() const {
  std::lock_guard lock(maps_mutex_);
  std::vector<MapInfo> out;
  for (const auto& [id, e] : maps_) {
    out.push_back({id, e.epoch, e.snapshot->version, e.snapshot->grid.width, e.snapshot->grid.height, e.owner,
                   snapshot_bytes(*e.snapshot)});
  }
  return out;
}

uint64_t MapStore::charged_bytes_locked() const {
  uint64_t total = 0;
  held_.erase(std::remove_if(held_.begin(), held_.end(), [](const auto& h) { return h.first.expired(); }), held_.end());
  for (const auto& h : held_) total += h.second;
  return total;
}

uint64_t MapStore::charged_bytes() const {
  std::lock_guard lock(maps_mutex_);
  return charged_bytes_locked();
}

void MapStore::remember_locked(const MapSnapshotPtr& snapshot) { held_.emplace_back(snapshot, snapshot_bytes(*snapshot)); }

void MapStore::install(MapSnapshotPtr snapshot) {
  std::lock_guard lock(maps_mutex_);
  if (!maps_.count(snapshot->id) && maps_.size() >= limits_.max_maps) {
    throw std::invalid_argument("map '" + snapshot->id + "': the daemon already holds limits.max_maps = " +
                                std::to_string(limits_.max_maps) + " maps");
  }
  if (charged_bytes_locked() + snapshot_bytes(*snapshot) > limits_.max_charged_bytes) {
    throw std::invalid_argument("map '" + snapshot->id + "': the built-in maps need more than the " +
                                megabytes(limits_.max_charged_bytes) + " limits.max_memory_mb leaves for maps");
  }
  remember_locked(snapshot);
  Entry& e = maps_[snapshot->id];
  e.snapshot = std::move(snapshot);
  e.owner = kBuiltinOwner;
}

void MapStore::release_owner(const std::string& identity) {
  std::lock_guard lock(maps_mutex_);
  for (auto& [id, e] : maps_) {
    if (e.owner == identity) {
      e.owner.clear();
      spdlog::info("map '{}': its owner {} left; the next publisher may claim it", id, identity);
    }
  }
}

void MapStore::set_on_installed(std::function<void(const MapInfo&)> callback) {
  std::lock_guard lock(queue_mutex_);
  on_installed_ = std::move(callback);
}

void MapStore::set_on_rejected(std::function<void(const MapRejection&)> callback) {
  std::lock_guard lock(queue_mutex_);
  on_rejected_ = std::move(callback);
}

std::string MapStore::ownership_refusal(const MapUpdateData& u) const {
  std::lock_guard lock(maps_mutex_);
  auto reserved = limits_.reserved_owners.find(u.map_id);
  if (reserved != limits_.reserved_owners.end() && reserved->second != u.publisher) {
    return "map '" + u.map_id + "' is reserved for " + reserved->second + " by the daemon's configuration (map_owners)";
  }
  auto it = maps_.find(u.map_id);
  if (it == maps_.end() || it->second.owner.empty()) return {};
  if (it->second.owner == kBuiltinOwner) return "map '" + u.map_id + "' is built into the daemon's configuration: read-only";
  if (it->second.owner != u.publisher) return "map '" + u.map_id + "' belongs to " + it->second.owner + ", which published it first";
  return {};
}

void MapStore::submit(MapUpdateData update) {
  // What the header alone tells, before the update is queued (nothing is built or copied yet).
  const uint64_t cells = static_cast<uint64_t>(std::max(update.grid.width, 0)) * static_cast<uint64_t>(std::max(update.grid.height, 0));
  if (cells > limits_.max_map_cells) {
    std::ostringstream why;
    why << update.grid.width << " x " << update.grid.height << " cells exceeds limits.max_map_cells = " << limits_.max_map_cells;
    reject(update, why.str());
    return;
  }
  if (std::string why = ownership_refusal(update); !why.empty()) {
    reject(update, why);
    return;
  }
  const uint64_t queued = map_sample_bytes(cells);
  {
    std::unique_lock lock(queue_mutex_);
    if (stopping_) return;
    if (queued_bytes_ + queued > limits_.max_queued_bytes && !queue_.empty()) {
      lock.unlock();
      reject(update, "the daemon's map intake queue is full (" + megabytes(queued_bytes_) + " waiting); send it again later");
      return;
    }
    queued_bytes_ += queued;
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
    queued_bytes_ = 0;
    lock.unlock();
    try {
      apply_batch(std::move(batch));
    } catch (const std::exception& e) {
      spdlog::error("map store: {}", e.what());
    }
    lock.lock();
  }
}

std::string MapStore::apply_to(Working& w, MapUpdateData& u) const {
  std::ostringstream why;
  if (w.owner == kBuiltinOwner) return "map '" + u.map_id + "' is built into the daemon's configuration: read-only";
  if (!w.owner.empty() && w.owner != u.publisher) return "map '" + u.map_id + "' belongs to " + w.owner + ", which published it first";
  if (u.version == 0) return "versions start at 1";
  if (!w.have_grid) {
    if (u.is_patch) return "a patch for a map this daemon does not hold (a full map must come first)";
  } else if (u.epoch < w.epoch) {
    why << "epoch " << u.epoch << " is older than the epoch " << w.epoch << " the daemon holds";
    return why.str();
  } else if (u.epoch > w.epoch) {
    if (u.is_patch) return "a new epoch starts with a full map, not a patch";
  } else if (u.version == w.version && !u.is_patch) {
    return kRepeat;
  } else if (u.is_patch ? (w.version == UINT64_MAX || u.version != w.version + 1) : u.version < w.version) {
    why << "version " << u.version << (u.is_patch ? " does not follow" : " is older than") << " the version " << w.version
        << " the daemon holds: within an epoch a patch is the next version and a full map a later one; start a new "
           "epoch with a full map to renumber";
    return why.str();
  }
  const uint64_t cells = static_cast<uint64_t>(std::max(u.grid.width, 0)) * static_cast<uint64_t>(std::max(u.grid.height, 0));
  if (u.grid.width <= 0 || u.grid.height <= 0 || cells > limits_.max_map_cells) {
    why << u.grid.width << " x " << u.grid.height << " cells is empty or exceeds limits.max_map_cells = " << limits_.max_map_cells;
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
    w.grid = std::move(u.grid);
  } else {
    if (u.base_version != 0 && u.base_version != w.version) {
      why << "the patch applies to version " << u.base_version << " but the daemon holds " << w.version;
      return why.str();
    }
    GridMap& grid = w.grid;
    if (u.patch_col < 0 || u.patch_row < 0 || int64_t{u.patch_col} + u.grid.width > grid.width ||
        int64_t{u.patch_row} + u.grid.height > grid.height) {
      why << "the patch (" << u.grid.width << " x " << u.grid.height << " at column " << u.patch_col << ", row "
          << u.patch_row << ") leaves the " << grid.width << " x " << grid.height << " map";
      return why.str();
    }
    if (!u.grid.elevation_m.empty() && !grid.has_elevation()) return "the patch carries elevation but the map has none";
    for (std::size_t i = 0; i < u.grid.elevation_m.size(); ++i) {
      if (!std::isfinite(u.grid.elevation_m[i])) {
        const auto width = static_cast<std::size_t>(u.grid.width);
        why << "the patch has a non-finite elevation at patch cell (" << i % width << ", " << i / width << ")";
        return why.str();
      }
    }
    write_patch(grid, u.patch_col, u.patch_row, u.grid);
  }
  w.epoch = u.epoch;
  w.version = u.version;
  w.have_grid = true;
  w.owner = u.publisher;
  return {};
}

void MapStore::reject(const MapUpdateData& u, const std::string& reason) {
  spdlog::warn("map '{}' epoch {} version {} from {}: {}; dropped", u.map_id, u.epoch, u.version, u.publisher, reason);
  MapRejection rejection{u.map_id, u.epoch, u.version, u.publisher, reason};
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

std::vector<MapRejection> MapStore::recent_rejections() const {
  std::lock_guard lock(rejections_mutex_);
  return {rejections_.begin(), rejections_.end()};
}

void MapStore::apply_batch(std::deque<MapUpdateData> batch) {
  // Working copies per map id, in order of arrival; each is built into a snapshot once.
  std::map<std::string, Working> work;
  for (auto& u : batch) {
    auto it = work.find(u.map_id);
    if (it == work.end()) {
      Working w;
      std::lock_guard lock(maps_mutex_);
      if (auto m = maps_.find(u.map_id); m != maps_.end()) {
        w.owner = w.owner_at_start = m->second.owner;
        w.have_grid = !w.owner.empty();
        w.epoch = m->second.epoch;
        w.version = m->second.snapshot->version;
        // Copy on write: the copy is only made when a patch needs the current cells.
        if (u.is_patch && w.have_grid) w.grid = m->second.snapshot->grid;
      }
      it = work.emplace(u.map_id, std::move(w)).first;
    }
    Working& w = it->second;
    if (u.is_patch && w.have_grid && w.grid.empty()) {
      if (MapSnapshotPtr current = get(u.map_id)) w.grid = current->grid;
    }
    if (w.owner.empty()) {
      // A claim: the publisher's maps stay within limits.max_maps_per_owner.
      uint32_t owned = 0;
      {
        std::lock_guard lock(maps_mutex_);
        for (const auto& [id, e] : maps_) owned += e.owner == u.publisher && id != u.map_id ? 1 : 0;
      }
      for (const auto& [id, other] : work) owned += other.changed && other.owner == u.publisher && id != u.map_id ? 1 : 0;
      if (owned >= limits_.max_maps_per_owner) {
        reject(u, u.publisher + " already owns limits.max_maps_per_owner = " + std::to_string(limits_.max_maps_per_owner) + " maps");
        continue;
      }
    }
    const std::string why = apply_to(w, u);
    if (why.empty()) {
      w.changed = true;
      ++w.applied;
    } else if (why != kRepeat) {
      reject(u, why);
    }
  }
  for (auto& [id, w] : work) {
    if (!w.changed) continue;
    MapUpdateData as_rejected{id, w.owner, w.epoch, w.version, false, 0, {}, 0, 0};
    const uint64_t bytes = snapshot_bytes(static_cast<uint64_t>(w.grid.width), static_cast<uint64_t>(w.grid.height), w.grid.has_elevation(),
                                        w.grid.has_unknown());
    {
      std::lock_guard lock(maps_mutex_);
      if (!maps_.count(id) && maps_.size() >= limits_.max_maps) {
        reject(as_rejected, "the daemon already holds limits.max_maps = " + std::to_string(limits_.max_maps) + " maps");
        continue;
      }
      // The version it replaces stays charged until no plan uses it.
      const uint64_t charged = charged_bytes_locked();
      if (charged + bytes > limits_.max_charged_bytes) {
        reject(as_rejected, "its snapshot (" + megabytes(bytes) + ") with the maps held (" + megabytes(charged) +
                                ", older versions in use by plans included) exceeds the " + megabytes(limits_.max_charged_bytes) +
                                " limits.max_memory_mb leaves for maps");
        continue;
      }
    }
    MapSnapshotPtr snapshot;
    try {
      snapshot = MapSnapshot::build(std::move(w.grid), id, w.version);
    } catch (const std::exception& e) {
      reject(as_rejected, e.what());
      continue;
    }
    MapInfo info{id, w.epoch, snapshot->version, snapshot->grid.width, snapshot->grid.height, w.owner, bytes};
    {
      std::lock_guard lock(maps_mutex_);
      Entry& slot = maps_[id];
      remember_locked(snapshot);
      // An owner that left while its update was applied does not own the map again by it.
      const bool released = !w.owner_at_start.empty() && slot.owner.empty();
      slot.snapshot = std::move(snapshot);
      slot.epoch = w.epoch;
      if (!released) slot.owner = w.owner;
      info.owner = slot.owner;
    }
    spdlog::info("map '{}' epoch {} version {} installed for {} ({} x {} cells, {} update(s) applied)", id, info.epoch,
                 info.version, info.owner, info.width, info.height, w.applied);
    std::function<void(const MapInfo&)> callback;
    {
      std::lock_guard lock(queue_mutex_);
      callback = on_installed_;
    }
    if (callback) callback(info);
  }
}

}  // namespace bigha::service
