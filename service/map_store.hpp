#pragma once
// Versioned, immutable map snapshots per map id, each owned by one identity.
//
// Readers get a MapSnapshotPtr and keep it as long as they plan: an update never changes a snapshot,
// it installs a new one (a patch copies the current grid, writes the patch, and builds a new
// snapshot). Building a snapshot (validation and the distance field) happens once per version on the
// store's own worker thread, never on the thread that submits the update (a DDS listener).
// Updates queued for one map while the worker is busy are applied in order and built once.
//
// Ownership: a map id belongs to the identity that first published it, or to the one the daemon's
// configuration names; built-in maps are read-only. Versions only advance: within an epoch a patch
// is exactly one above the version held (it applies to it), a full map any later version (it needs
// no predecessor, and DDS's keep-last histories may not deliver every version of a fast publisher:
// the ones it supersedes), the version held again is ignored (a re-sent sample); a full map with a
// higher epoch starts that epoch at any version; a map the daemon does not hold starts at the
// version its first full map says. So a publisher that sees its version v, or a later one of its
// own in the same epoch, reported knows that its map is in place.
//
// Memory: every version still in use (the current ones and those running plans pin) is charged;
// an update whose snapshot would pass the maps' budget is refused, as is one that does not fit the
// bounded intake queue.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bigha/core/map_snapshot.hpp"

namespace bigha::service {

inline constexpr const char* kBuiltinOwner = "builtin";

struct MapUpdateData {
  std::string map_id;
  std::string publisher;      // the identity that sent it (from the transport)
  uint32_t epoch = 0;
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
  uint32_t epoch = 0;
  uint64_t version = 0;
  std::string publisher;
  std::string reason;
};

struct MapInfo {
  std::string id;
  uint32_t epoch = 0;
  uint64_t version = 0;
  int width = 0, height = 0;
  std::string owner;     // kBuiltinOwner for read-only maps; empty: free to claim (its owner left)
  uint64_t bytes = 0;    // the current version's snapshot
};

struct MapStoreLimits {
  uint32_t max_maps = 16;
  uint64_t max_map_cells = 4194304;
  uint32_t max_maps_per_owner = 4;
  uint64_t max_charged_bytes = UINT64_MAX;  // maps: current and pinned versions together
  uint64_t max_queued_bytes = UINT64_MAX;   // the intake queue, as cells x 5 bytes
  std::map<std::string, std::string> reserved_owners;  // map id -> the only identity that may publish it
};

class MapStore {
 public:
  explicit MapStore(MapStoreLimits limits);
  ~MapStore();
  MapStore(const MapStore&) = delete;
  MapStore& operator=(const MapStore&) = delete;

  // The current snapshot of a map, or null.
  MapSnapshotPtr get(const std::string& map_id) const;
  std::vector<MapInfo> list() const;

  // Installs a prepared, read-only snapshot (built-in maps at start). Throws std::invalid_argument
  // beyond max_maps or the maps' memory budget.
  void install(MapSnapshotPtr snapshot);

  // Queues an update for the worker. Cheap: the grid is moved, nothing is built here. Updates that
  // cannot apply (stale version, patch on an unknown base, too big, invalid, another owner's map,
  // a full intake queue) are dropped with a warning and listed in recent_rejections().
  void submit(MapUpdateData update);

  // Every map version still held (current, or pinned by a plan), in bytes.
  uint64_t charged_bytes() const;

  // A publisher identity left (plain mode: its participant is gone): the maps it owned stay, free
  // for the next publisher to claim.
  void release_owner(const std::string& identity);

  // The last kRecentRejections updates the store dropped, oldest first.
  static constexpr std::size_t kRecentRejections = 16;
  std::vector<MapRejection> recent_rejections() const;

  // Called on the worker thread after a new version is installed.
  void set_on_installed(std::function<void(const MapInfo&)> callback);
  // Called after an update was dropped (on the worker thread, or on the submitting one).
  void set_on_rejected(std::function<void(const MapRejection&)> callback);

  // Stops the worker; pending updates are dropped.
  void stop();

 private:
  struct Entry {
    MapSnapshotPtr snapshot;
    uint32_t epoch = 0;
    std::string owner;
  };
  struct Working;
  void worker_loop();
  void apply_batch(std::deque<MapUpdateData> batch);
  // Applies one update to its map's working copy; returns why it must be dropped, or an empty
  // string when it applied ("-" when it was a repeat of the version held, ignored silently).
  std::string apply_to(Working& w, MapUpdateData& update) const;
  std::string ownership_refusal(const MapUpdateData& update) const;
  void reject(const MapUpdateData& update, const std::string& reason);
  uint64_t charged_bytes_locked() const;
  void remember_locked(const MapSnapshotPtr& snapshot);

  const MapStoreLimits limits_;

  mutable std::mutex maps_mutex_;
  std::map<std::string, Entry> maps_;
  // Every snapshot installed and not yet freed: what charged_bytes() adds up.
  mutable std::vector<std::pair<std::weak_ptr<const MapSnapshot>, uint64_t>> held_;

  mutable std::mutex rejections_mutex_;
  std::deque<MapRejection> rejections_;

  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<MapUpdateData> queue_;
  uint64_t queued_bytes_ = 0;
  bool stopping_ = false;
  std::function<void(const MapInfo&)> on_installed_;
  std::function<void(const MapRejection&)> on_rejected_;
  std::thread worker_;
};

}  // namespace bigha::service
