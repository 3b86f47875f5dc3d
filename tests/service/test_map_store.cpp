// MapStore: updates that queue up while the worker builds are applied in order and built once; a
// bad update in such a batch is dropped alone, never together with the valid updates around it.
#include "map_store.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <limits>
#include <mutex>
#include <set>

#include "bigha/core/map_generator.hpp"

namespace {

using namespace bigha;
using namespace bigha::service;
using namespace std::chrono_literals;

class Installed {
 public:
  explicit Installed(MapStore& store) {
    store.set_on_installed([this](const MapInfo& info) {
      std::lock_guard lock(mutex_);
      seen_.insert(info.id);
      cv_.notify_all();
    });
  }
  bool wait_for(const std::string& id, std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return seen_.count(id) > 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::set<std::string> seen_;
};

MapUpdateData full(const std::string& id, uint64_t version, GridMap grid) {
  MapUpdateData u;
  u.map_id = id;
  u.version = version;
  u.grid = std::move(grid);
  return u;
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
  MapStore store(8, 4'000'000);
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
  MapStore store(8, 4'000'000);
  Installed installed(store);
  occupy_worker(store);
  store.submit(full("m", 1, flat(100, true)));
  MapUpdateData good;
  good.map_id = "m";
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

// A patch's unknown layer replaces the map's over its cells; a patch without one makes them known.
TEST(MapStore, PatchesCarryUnknownCellsAndTheMapsPolicyStays) {
  MapStore store(8, 4'000'000);
  Installed installed(store);
  GridMap base = flat(20, false);
  base.unknown.assign(base.traversability.size(), 0);
  base.unknown[base.index(5, 5)] = 1;
  store.submit(full("m", 1, base));
  ASSERT_TRUE(installed.wait_for("m", 60s));
  EXPECT_FALSE(store.get("m")->grid.is_free_cell(5, 5)) << "unknown, not allowed";
  MapUpdateData patch;
  patch.map_id = "m";
  patch.version = 2;
  patch.is_patch = true;
  patch.grid = flat(2, false);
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
