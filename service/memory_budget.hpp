#pragma once
// How limits.max_memory_mb is spent. Everything a peer can make the daemon hold is bounded and
// charged against the budget:
//   reserve  the process itself, the DDS histories and reader pools at their bounds, the answer
//            outboxes: fixed by the configuration;
//   intake   map samples in flight: the map reader's preallocated pool (one largest map sample per
//            map id it may hold), the intake queue and one snapshot being built;
//   plans    per planning slot, a vertex cap (PlanOptions::max_vertices) from the bytes a vertex
//            of that model costs;
//   maps     every byte of every map version still in use: current versions and the older ones
//            running or queued plans pin. A map update that would pass it is refused.
#include <cstdint>
#include <string>
#include <string_view>

#include "bigha/core/map_snapshot.hpp"
#include "config.pb.h"

namespace bigha::service {

struct MemoryBudget {
  uint64_t total_bytes = 0;
  uint64_t reserve_bytes = 0;
  uint64_t intake_bytes = 0;
  uint64_t plan_bytes = 0;   // per slot
  uint32_t slots = 0;
  uint64_t maps_bytes = 0;   // what maps may be charged
  uint64_t intake_queue_bytes = 0;  // map updates waiting for the map store's worker
  uint64_t obstacle_cache_bytes = 0;  // the obstacle heuristics kept across requests (in reserve_bytes)
};

inline constexpr uint64_t kDefaultMaxMemoryMb = 2048;
inline constexpr uint64_t kMaxDefaultObstacleCacheMb = 32;  // limits.obstacle_heuristic_cache_mb 0: budget / 64, at most this
inline constexpr uint64_t kMiB = 1024 * 1024;

// Splits the configured budget. Throws std::invalid_argument naming limits.max_memory_mb (or
// max_plan_memory_mb) and the least that works when the budget cannot hold the reserves, one map of
// limits.max_map_cells and a plan of at least 16 MB per slot.
// `secure`: the daemon keeps answer writers per identity (secure mode).
MemoryBudget plan_memory(const DaemonConfig& config, bool secure);

// Bytes of a snapshot: its layers, the distance field (two floats per cell) and the obstacle mask.
uint64_t snapshot_bytes(uint64_t width, uint64_t height, bool elevation, bool unknown = false);
uint64_t snapshot_bytes(const MapSnapshot& snapshot);
// The largest serialized map update of `cells` cells (both layers).
uint64_t map_sample_bytes(uint64_t cells);

// Peak memory per stored search vertex, both directions and the near-meet indexes included
// (measured, rounded up: see the .cpp).
uint64_t bytes_per_vertex(std::string_view model);
// The vertex cap of one plan of `model`.
uint64_t vertex_cap(const MemoryBudget& budget, std::string_view model);

}  // namespace bigha::service
