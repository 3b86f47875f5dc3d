#pragma once
// Versioned, immutable map snapshots per map id.
//
// Readers get a MapSnapshotPtr and keep it as long as they plan: an update never changes a snapshot,
// it installs a new one (a patch copies the current grid, writes the patch, and builds a new
// snapshot). Building a snapshot (validation and the distance field) happens once per version on the
// store's own worker thread, never on the thread that submits the update (a DDS listener).
// Updates queued for one map while the worker is busy are applied in order and built once.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bigha/core/map_snapshot.hpp"

namespace bigha::service {

struct MapUpdateData {
  std::string map_id;
  uint64_t version = 0;
  bool is_patch = false;
  uint64_t base_version = 0;  // patch: the version it applies to; 0 = the current one
  // Full: the whole map. Patch: the patch's cells (width x height, resolution and origin unused).
  GridMap grid;
  int patch_col = 0, patch_row = 0;
};

// An update the store dropped, and why (reported in the daemon's status so a publisher can tell).
struct MapRejection {
  std::string map_id;
  uint64_t version = 0;
  std::string reason;
};

struct MapInfo {
  std::string id;
  uint64_t version = 0;
  int width = 0, height = 0;
};

class MapStore {
 public:
  MapStore(uint32_t max_maps, uint64_t max_map_cells);
  ~MapStore();
  MapStore(const MapStore&) = delete;
  MapStore& operator=(const MapStore&) = delete;

  // The current snapshot of a map, or null.
  MapSnapshotPtr get(const std::string& map_id) const;
  std::vector<MapInfo> list() const;

  // Installs a prepared snapshot (built-in maps at start). Throws std::invalid_argument beyond max_maps.
  void install(MapSnapshotPtr snapshot);

  // Queues an update for the worker. Cheap: the grid is moved, nothing is built here. Updates that
  // cannot apply (stale version, patch on an unknown base, too big, invalid) are dropped with a
  // warning and listed in recent_rejections().
  void submit(MapUpdateData update);

  // The last kRecentRejections updates the store dropped, oldest first.
  static constexpr std::size_t kRecentRejections = 16;
  std::vector<MapRejection> recent_rejections() const;

  // Called on the worker thread after a new version is installed.
  void set_on_installed(std::function<void(const MapInfo&)> callback);
  // Called on the worker thread after an update was dropped.
  void set_on_rejected(std::function<void(const MapRejection&)> callback);

  // Stops the worker; pending updates are dropped.
  void stop();

 private:
  void worker_loop();
  void apply_batch(std::deque<MapUpdateData> batch);
  // Applies one update to `grid` (the working copy of map_id at `version`); returns why it must be
  // dropped, or an empty string when it applied.
  std::string apply_to(GridMap& grid, uint64_t& version, bool& have_grid, MapUpdateData& update) const;
  void reject(const std::string& map_id, uint64_t version, const std::string& reason);

  const uint32_t max_maps_;
  const uint64_t max_map_cells_;

  mutable std::mutex maps_mutex_;
  std::map<std::string, MapSnapshotPtr> maps_;

  mutable std::mutex rejections_mutex_;
  std::deque<MapRejection> rejections_;

  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<MapUpdateData> queue_;
  bool stopping_ = false;
  std::function<void(const MapInfo&)> on_installed_;
  std::function<void(const MapRejection&)> on_rejected_;
  std::thread worker_;
};

}  // namespace bigha::service
