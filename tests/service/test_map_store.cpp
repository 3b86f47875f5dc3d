// MapStore: updates that queue up while the worker builds are applied in order and built once; a
// bad update in such a batch is dropped alone, never together with the valid updates around it.
// Maps are owned, versions advance one by one within an epoch, and every version still in use is
// charged against the memory the budget leaves for maps.
#include "map_store.hpp"
#include "memory_budget.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "bigha/core/map_generator.hpp"

namespace {

using namespace bigha;
using namespace bigha::service;
using namespace std::chrono_literals;

// Declared after the store it watches, so destroyed first: it stops the store's worker (which calls
// it) before its own members go.
class Installed {
 public:
  explicit Installed(MapStore& store) : store_(store) {
    store.set_on_installed([this](const MapInfo& info) {
      std::lock_guard lock(mutex_);
      seen_.insert(info.id);
      cv_.notify_all();
    });
  }
  ~Installed() { store_.stop(); }
  Installed(const Installed&) = delete;
  Installed& operator=(const Installed&) = delete;
  bool wait_for(const std::string& id, std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return seen_.count(id) > 0; });
  }

 private:
  MapStore& store_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::set<std::string> seen_;
};

MapUpdateData full(const std::string& id, uint64_t version, GridMap grid, const std::string& publisher = "mapper",
                   uint32_t epoch = 1) {
  MapUpdateData u;
  u.map_id = id;
  u.publisher = publisher;
  u.epoch = epoch;
  u.version = version;
  u.grid = std::move(grid);
  return u;
}

MapStoreLimits limits(uint32_t max_maps, uint64_t max_cells) {
  MapStoreLimits l;
  l.max_maps = max_maps;
  l.max_map_cells = max_cells;
  return l;
}

// The reason of the last rejection of `id`, waiting up to 10 s for one.
std::string rejection_of(const MapStore& store, const std::string& id, uint64_t version) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& r : store.recent_rejections()) {
      if (r.map_id == id && r.version == version) return r.reason;
    }
    std::this_thread::sleep_for(5ms);
  }
  return {};
}

GridMap flat(int side, bool with_elevation) {
  GridMap g;
  g.width = g.height = side;
  g.resolution_m = 0.1;
  g.traversability.assign(static_cast<std::size_t>(side) * side, 255);
  if (with_elevation) g.elevation_m.assign(g.traversability.size(), 0.0f);
  return g;
}

// Keeps the worker busy building a large map, so that what follows queues into one batch. (If the
// machine is so fast that it does not, the expectations hold all the same: they are what must
// happen whatever the batching.)
void occupy_worker(MapStore& store) { store.submit(full("big", 1, generate_city_map(3, 2000, 2000, 0.1))); }

TEST(MapStore, BadFullMapInABatchDropsOnlyItself) {
  MapStore store(limits(8, 4'000'000));
  Installed installed(store);
  occupy_worker(store);
  store.submit(full("m", 1, flat(100, true)));
  GridMap bad = flat(100, true);
  bad.elevation_m[5] = std::numeric_limits<float>::quiet_NaN();
  store.submit(full("m", 2, std::move(bad)));
  GridMap coarse = flat(100, false);
  coarse.resolution_m = 0.0;  // refused by GridMap::validate
  store.submit(full("m", 3, std::move(coarse)));
  store.submit(full("sentinel", 1, flat(10, false)));
  ASSERT_TRUE(installed.wait_for("sentinel", 60s));
  const MapSnapshotPtr m = store.get("m");
  ASSERT_NE(m, nullptr) << "the valid version 1 was lost with the bad updates after it";
  EXPECT_EQ(m->version, 1u);
}

TEST(MapStore, BadPatchInABatchDropsOnlyItself) {
  MapStore store(limits(8, 4'000'000));
  Installed installed(store);
  occupy_worker(store);
  store.submit(full("m", 1, flat(100, true)));
  MapUpdateData good;
  good.map_id = "m";
  good.publisher = "mapper";
  good.epoch = 1;
  good.version = 2;
  good.is_patch = true;
  good.grid = flat(4, true);
  good.grid.traversability.assign(16, 0);  // a 4 x 4 obstacle
  good.patch_col = 10;
  good.patch_row = 20;
  store.submit(good);
  MapUpdateData nan_patch = good;
  nan_patch.version = 3;
  nan_patch.grid.elevation_m[0] = std::numeric_limits<float>::infinity();
  store.submit(nan_patch);
  MapUpdateData outside = good;
  outside.version = 4;
  outside.patch_col = std::numeric_limits<int>::max() - 1;  // col + width overflows int
  store.submit(outside);
  store.submit(full("sentinel", 1, flat(10, false)));
  ASSERT_TRUE(installed.wait_for("sentinel", 60s));
  const MapSnapshotPtr m = store.get("m");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->version, 2u);
  EXPECT_FALSE(m->grid.is_free_cell(11, 21)) << "the good patch was applied";
  EXPECT_TRUE(m->grid.is_free_cell(30, 30));
}

TEST(MapStore, AMapBelongsToItsFirstPublisher) {
  MapStore store(limits(8, 4'000'000));
  Installed installed(store);
  store.submit(full("yard", 1, flat(50, false), "guid:alice"));
  ASSERT_TRUE(installed.wait_for("yard", 20s));
  store.submit(full("yard", 2, flat(50, false), "guid:mallory"));
  EXPECT_NE(rejection_of(store, "yard", 2).find("belongs to guid:alice"), std::string::npos);
  EXPECT_EQ(store.recent_rejections().back().publisher, "guid:mallory");
  store.submit(full("yard", 2, flat(50, false), "guid:alice"));
  const auto v2 = std::chrono::steady_clock::now() + 20s;
  while (store.get("yard")->version != 2 && std::chrono::steady_clock::now() < v2) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(store.get("yard")->version, 2u);
  EXPECT_EQ(store.list().front().owner, "guid:alice");
  // Once its owner left, the map is the next publisher's, at whatever version it starts.
  store.release_owner("guid:alice");
  store.submit(full("yard", 7, flat(50, false), "guid:bob"));
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (store.get("yard")->version != 7 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(store.get("yard")->version, 7u);
}

TEST(MapStore, BuiltInAndReservedMapsAreReadOnly) {
  MapStoreLimits l = limits(8, 4'000'000);
  l.reserved_owners["survey"] = "subject:CN=mapper";
  MapStore store(l);
  store.install(MapSnapshot::build(flat(20, false), "city", 1));
  store.submit(full("city", 2, flat(20, false), "guid:mallory"));
  EXPECT_NE(rejection_of(store, "city", 2).find("read-only"), std::string::npos);
  store.submit(full("survey", 1, flat(20, false), "subject:CN=planner"));
  EXPECT_NE(rejection_of(store, "survey", 1).find("reserved for subject:CN=mapper"), std::string::npos);
  EXPECT_EQ(store.get("survey"), nullptr);
}

TEST(MapStore, VersionsOnlyAdvanceWithinAnEpoch) {
  MapStore store(limits(8, 4'000'000));
  Installed installed(store);
  store.submit(full("m", 5, flat(20, false)));  // a map the daemon does not hold starts anywhere
  ASSERT_TRUE(installed.wait_for("m", 20s));
  store.submit(full("m", 4, flat(20, false)));
  EXPECT_NE(rejection_of(store, "m", 4).find("is older than the version 5"), std::string::npos);
  store.submit(full("m", 3, flat(20, false), "mapper", 0));
  EXPECT_NE(rejection_of(store, "m", 3).find("epoch 0 is older"), std::string::npos);
  MapUpdateData patch = full("m", 7, flat(2, false));  // a patch must be the next version
  patch.is_patch = true;
  store.submit(patch);
  EXPECT_NE(rejection_of(store, "m", 7).find("does not follow the version 5"), std::string::npos);
  store.submit(full("m", 5, flat(20, false)));  // the version held, sent again: ignored, not refused
  store.submit(full("m", 9, flat(20, false)));  // a full map supersedes the versions between
  store.submit(full("m", 1, flat(20, false), "mapper", 2));  // a new epoch renumbers
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (store.list().front().epoch != 2 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(store.list().front().epoch, 2u);
  EXPECT_EQ(store.get("m")->version, 1u);
  for (const auto& r : store.recent_rejections()) EXPECT_NE(r.version, 9u) << r.reason;
  EXPECT_EQ(store.recent_rejections().size(), 3u) << "the repeat of version 5 is not a rejection";
}

TEST(MapStore, ChargesEveryVersionInUse) {
  const uint64_t one = snapshot_bytes(200, 200, true);
  MapStoreLimits l = limits(8, 4'000'000);
  l.max_charged_bytes = 2 * one + one / 2;  // two versions, not three
  MapStore store(l);
  Installed installed(store);
  store.submit(full("m", 1, flat(200, true)));
  ASSERT_TRUE(installed.wait_for("m", 20s));
  MapSnapshotPtr pinned = store.get("m");  // a plan holds version 1
  store.submit(full("m", 2, flat(200, true)));
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (store.get("m")->version != 2 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(store.get("m")->version, 2u);
  EXPECT_EQ(store.charged_bytes(), 2 * one) << "version 1 stays charged while a plan uses it";
  store.submit(full("m", 3, flat(200, true)));
  EXPECT_NE(rejection_of(store, "m", 3).find("limits.max_memory_mb"), std::string::npos);
  pinned.reset();  // the plan ended: version 1 is freed
  EXPECT_EQ(store.charged_bytes(), one);
  store.submit(full("m", 3, flat(200, true)));
  const auto later = std::chrono::steady_clock::now() + 20s;
  while (store.get("m")->version != 3 && std::chrono::steady_clock::now() < later) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(store.get("m")->version, 3u);
}

TEST(MapStore, TheIntakeQueueIsBounded) {
  MapStoreLimits l = limits(8, 4'000'000);
  l.max_queued_bytes = 2 * map_sample_bytes(1000 * 1000);
  MapStore store(l);
  occupy_worker(store);  // a 2000 x 2000 map building: what follows waits in the queue
  for (const char* id : {"q0", "q1", "q2", "q3", "q4", "q5"}) store.submit(full(id, 1, flat(1000, false)));
  bool refused = false;
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!refused && std::chrono::steady_clock::now() < until) {
    for (const auto& r : store.recent_rejections()) refused |= r.reason.find("map intake queue is full") != std::string::npos;
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(refused) << "six 1000 x 1000 maps behind a build do not fit a queue of two";
}

TEST(MapStore, RefusesFromTheHeaderWhatCannotFit) {
  MapStoreLimits l = limits(8, 1'000'000);
  l.max_queued_bytes = map_sample_bytes(1'000'000);
  MapStore store(l);
  MapUpdateData huge = full("huge", 1, {});
  huge.grid.width = huge.grid.height = 6000;  // no layers at all: refused by its header alone
  store.submit(std::move(huge));
  EXPECT_NE(rejection_of(store, "huge", 1).find("exceeds limits.max_map_cells"), std::string::npos);
}

// A patch's unknown layer replaces the map's over its cells; a patch without one makes them known.
TEST(MapStore, PatchesCarryUnknownCellsAndTheMapsPolicyStays) {
  MapStore store(limits(8, 4'000'000));
  Installed installed(store);
  GridMap base = flat(20, false);
  base.unknown.assign(base.traversability.size(), 0);
  base.unknown[base.index(5, 5)] = 1;
  store.submit(full("m", 1, base));
  ASSERT_TRUE(installed.wait_for("m", 60s));
  EXPECT_FALSE(store.get("m")->grid.is_free_cell(5, 5)) << "unknown, not allowed";
  MapUpdateData patch = full("m", 2, flat(2, false));
  patch.is_patch = true;
  patch.grid.unknown = {0, 1, 0, 0};  // its south-east cell, (11, 10) in the map, becomes unknown
  patch.patch_col = 10;
  patch.patch_row = 10;
  store.submit(patch);
  MapUpdateData known = patch;
  known.version = 3;
  known.grid.unknown.clear();  // (4, 4)..(5, 5) now known and free
  known.patch_col = 4;
  known.patch_row = 4;
  store.submit(known);
  store.submit(full("sentinel", 1, flat(10, false)));
  ASSERT_TRUE(installed.wait_for("sentinel", 60s));
  const MapSnapshotPtr m = store.get("m");
  ASSERT_EQ(m->version, 3u);
  EXPECT_TRUE(m->grid.is_free_cell(5, 5));
  EXPECT_FALSE(m->grid.is_unknown_cell(5, 5));
  EXPECT_TRUE(m->grid.is_unknown_cell(11, 10));
  EXPECT_FALSE(m->grid.is_free_cell(11, 10));
  EXPECT_TRUE(m->grid.is_free_cell(10, 10));
}

}  // namespace
