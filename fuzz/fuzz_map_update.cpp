// libFuzzer target: the daemon's map update path with every field of wire::MapUpdate decoded from
// the input: to_map_update (wire -> MapUpdateData) and MapStore::submit, whose worker checks each
// update (versions, sizes against limits.max_map_cells, layer lengths, patch bounds, base versions)
// before building a snapshot (GridMap::validate, std::invalid_argument). Up to five updates per
// input, optionally after a valid base map so that patches apply. Whatever the updates hold, the
// store must neither crash nor hang, and every snapshot it ends up holding must be valid and within
// the limits.
#include <fuzzer/FuzzedDataProvider.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "fuzz_support.hpp"
#include "map_store.hpp"
#include "wire_convert.hpp"

namespace {

using namespace bigha;
using namespace bigha::service;

constexpr uint32_t kMaxMaps = 8;  // room for every id of one input: "a", five fuzzed ones and the sentinel
constexpr uint64_t kMaxMapCells = 1000000;  // the smallest limits.max_map_cells a configuration may set
const std::string kSentinel = "fuzz-sentinel";

uint32_t pick_u32(FuzzedDataProvider& in) {
  const uint32_t usual[] = {0, 1, 2, 3, 7, 16, 1000, 1000000, 1u << 30, (1u << 30) + 1, 1u << 31,
                            std::numeric_limits<uint32_t>::max()};
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: return usual[in.ConsumeIntegralInRange<std::size_t>(0, std::size(usual) - 1)];
    case 1: return in.ConsumeIntegralInRange<uint32_t>(0, 24);
    default: return in.ConsumeIntegral<uint32_t>();
  }
}

uint64_t pick_u64(FuzzedDataProvider& in) {
  const uint64_t usual[] = {0, 1, 2, 3, 1000, std::numeric_limits<uint64_t>::max() - 1, std::numeric_limits<uint64_t>::max()};
  if (in.ConsumeBool()) return usual[in.ConsumeIntegralInRange<std::size_t>(0, std::size(usual) - 1)];
  return in.ConsumeIntegral<uint64_t>();
}

double pick_double(FuzzedDataProvider& in) {
  const double usual[] = {0.1, 1.0, 0.0, -0.0, -0.1, 1e-300, 1e300, std::numeric_limits<double>::denorm_min(),
                          std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()};
  if (in.ConsumeBool()) return usual[in.ConsumeIntegralInRange<std::size_t>(0, std::size(usual) - 1)];
  return in.ConsumeFloatingPoint<double>();
}

float pick_float(FuzzedDataProvider& in) {
  const float usual[] = {0.0f, 1.5f, -3.0f, std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(),
                         -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
  if (in.ConsumeBool()) return usual[in.ConsumeIntegralInRange<std::size_t>(0, std::size(usual) - 1)];
  return in.ConsumeFloatingPoint<float>();
}

wire::MapUpdate full_map(const std::string& id, uint64_t version, uint32_t side) {
  wire::MapUpdate m;
  m.map_id(id);
  m.epoch(1);
  m.version(version);
  m.kind(wire::MAP_FULL);
  m.resolution_m(0.1);
  m.width(side);
  m.height(side);
  m.traversability(std::vector<uint8_t>(static_cast<std::size_t>(side) * side, 255));
  return m;
}

wire::MapUpdate fuzzed_update(FuzzedDataProvider& in) {
  wire::MapUpdate m;
  const std::string ids[] = {"a", "b", "c", "d", ""};
  std::string id = in.ConsumeBool() ? ids[in.ConsumeIntegralInRange<std::size_t>(0, std::size(ids) - 1)] : in.ConsumeRandomLengthString(40);
  // The sentinel's id stays the harness's own, also where a NUL ends the fuzzed id early (the wire's
  // strings stop at the first NUL: "fuzz-sentinel\0..." was installed as the sentinel's id).
  if (std::string(id.c_str()) == kSentinel) id = "x" + id;
  m.map_id(id);
  m.epoch(in.ConsumeIntegralInRange<uint32_t>(0, 3));
  m.version(pick_u64(in));
  m.kind(in.ConsumeBool() ? wire::MAP_PATCH : wire::MAP_FULL);
  m.base_version(pick_u64(in));
  m.resolution_m(pick_double(in));
  m.origin_x_m(pick_double(in));
  m.origin_y_m(pick_double(in));
  m.width(pick_u32(in));
  m.height(pick_u32(in));
  m.patch_col(pick_u32(in));
  m.patch_row(pick_u32(in));
  // Layers: usually exactly width x height (when that is small), else any length.
  const uint64_t cells = static_cast<uint64_t>(m.width()) * m.height();
  std::size_t n = in.ConsumeIntegralInRange<std::size_t>(0, 64);
  if (in.ConsumeBool() && cells <= 4096) n = static_cast<std::size_t>(cells);
  std::vector<uint8_t> trav = in.ConsumeBytes<uint8_t>(n);
  trav.resize(n, static_cast<uint8_t>(in.ConsumeIntegral<uint8_t>()));
  m.traversability(std::move(trav));
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: break;  // no elevation
    case 1: m.elevation_m(std::vector<float>(n, pick_float(in))); break;
    default: {
      std::vector<float> e(in.ConsumeIntegralInRange<std::size_t>(0, 64));
      for (float& v : e) v = pick_float(in);
      m.elevation_m(std::move(e));
    }
  }
  // Unknown cells (drawn last, so older seeds keep their meaning): none, one per cell, or any length.
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: break;
    case 1: {
      std::vector<uint8_t> unknown = in.ConsumeBytes<uint8_t>(n);
      unknown.resize(n, 1);
      m.unknown(std::move(unknown));
      break;
    }
    default: m.unknown(in.ConsumeBytes<uint8_t>(in.ConsumeIntegralInRange<std::size_t>(0, 64)));
  }
  m.allow_unknown(in.ConsumeBool());
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);  // every dropped update logs a warning
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using bigha::fuzz::bug;
  FuzzedDataProvider in(data, size);
  std::mutex mutex;
  std::condition_variable cv;
  bool sentinel_seen = false;
  MapStoreLimits limits;
  limits.max_maps = kMaxMaps;
  limits.max_map_cells = kMaxMapCells;
  limits.max_maps_per_owner = kMaxMaps;
  MapStore store(limits);
  const std::string publishers[] = {"guid:a", "guid:b", "builtin"};
  store.set_on_installed([&](const MapInfo& info) {
    if (info.id != kSentinel || info.version != std::numeric_limits<uint64_t>::max()) return;
    std::lock_guard lock(mutex);
    sentinel_seen = true;
    cv.notify_all();
  });
  if (in.ConsumeBool()) store.submit(to_map_update(full_map("a", 1, 16), "guid:a"));
  const int updates = in.ConsumeIntegralInRange<int>(1, 5);
  for (int i = 0; i < updates && in.remaining_bytes() > 0; ++i) {
    const std::string& publisher = publishers[in.ConsumeIntegralInRange<std::size_t>(0, std::size(publishers) - 1)];
    store.submit(to_map_update(fuzzed_update(in), publisher));
  }
  // The sentinel is a new map id of a publisher of its own, so no fuzzed update can make the store
  // drop it; when it is installed every update submitted before it has been handled (in order).
  store.submit(to_map_update(full_map(kSentinel, std::numeric_limits<uint64_t>::max(), 2), "guid:sentinel"));
  {
    std::unique_lock lock(mutex);
    // No fuzzed update uses the sentinel's id and kMaxMaps leaves room for it, so it always installs.
    if (!cv.wait_for(lock, std::chrono::seconds(5), [&] { return sentinel_seen; })) {
      bug("the map store did not install the sentinel within 5 s");
    }
  }
  store.stop();
  for (const MapInfo& info : store.list()) {
    const MapSnapshotPtr snapshot = store.get(info.id);
    if (!snapshot || snapshot->id != info.id) bug("map store: snapshot id mismatch for '" + info.id + "'");
    try {
      snapshot->grid.validate();
    } catch (const std::invalid_argument& e) {
      bug("map store holds an invalid map '" + info.id + "': " + e.what());
    }
    if (static_cast<uint64_t>(snapshot->grid.width) * snapshot->grid.height > kMaxMapCells) {
      bug("map store holds map '" + info.id + "' above limits.max_map_cells");
    }
  }
  if (store.list().size() > kMaxMaps) bug("map store holds more maps than limits.max_maps");
  return 0;
}
