#include "memory_budget.hpp"

#include "config_loader.hpp"
#include "path_watches.hpp"
#include "recent_paths.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bigha/core/models/model_info.hpp"
#include "bigha/wire/bigha.h"
#include "bigha/wire/topics.hpp"
#include "bigha/wire/wire_schemas.hpp"

namespace bigha::service {

namespace {

// bighad with its embedded configuration (two generated maps, no requests) holds 66 MB (VmRSS,
// measured); the rest is headroom for allocator slack and DDS's own threads and buffers.
constexpr uint64_t kProcessBytes = 128 * kMiB;
// A path state on the wire: a sequence of up to 6 doubles, its length and padding, and time_s.
constexpr uint64_t kPathStateBytes = 4 + 4 + 6 * 8 + 8;
constexpr uint64_t kPathPieceBytes = 4 + 4 + 4 + 4 + 8;  // at most one piece per state
constexpr uint64_t kSolutionHeaderBytes = 4096;
// Solutions a request's outbox keeps while its reader lags (reply_outbox.hpp), plus the one being written.
constexpr uint64_t kOutboxSolutions = 5;
// Map updates the intake queue holds at most, as largest samples.
constexpr uint64_t kIntakeQueueMaps = 2;
// Building a snapshot needs about 8 bytes per cell beyond the snapshot (measured: 31 MB for a
// 2048 x 2048 map with elevation, whose snapshot is 53 MB).
constexpr uint64_t kBuildBytesPerCell = 8;
constexpr uint64_t kMinPlanBytes = 16 * kMiB;

uint64_t solution_sample_bytes(uint32_t max_path_states) { return kSolutionHeaderBytes + uint64_t{max_path_states} * (kPathStateBytes + kPathPieceBytes); }

[[noreturn]] void too_small(const char* field, uint64_t need_bytes, const std::string& why) {
  throw std::invalid_argument(std::string("field '") + field + "': must be at least " +
                              std::to_string((need_bytes + kMiB - 1) / kMiB) + " MB (" + why + ")");
}

}  // namespace

uint64_t snapshot_bytes(uint64_t width, uint64_t height, bool elevation, bool unknown) {
  const uint64_t cells = width * height;
  // The obstacle mask: one bit per cell of the map and a 64-cell frame, rows padded to bytes.
  const uint64_t mask = (width + 128 + 7) / 8 * (height + 128) + 8;
  return cells * (1 + (elevation ? 4 : 0) + (unknown ? 1 : 0) + 8) + mask;
}

uint64_t snapshot_bytes(const MapSnapshot& s) {
  return snapshot_bytes(static_cast<uint64_t>(s.grid.width), static_cast<uint64_t>(s.grid.height), s.grid.has_elevation(),
                        s.grid.has_unknown());
}

// As accepted_payload_bytes() of the daemon's map type: the header, the three layers and 64 KiB.
uint64_t map_sample_bytes(uint64_t cells) { return 256 + cells * 6 + (64 << 10); }

uint64_t bytes_per_vertex(std::string_view model) {
  // Measured per model (model_info.hpp); an unknown name (refused later by validation) as the cars.
  const ModelInfo* m = find_model(model);
  return m ? m->plan_bytes_per_vertex : find_model("kinematic_car")->plan_bytes_per_vertex;
}

uint64_t vertex_cap(const MemoryBudget& b, std::string_view model) { return std::max<uint64_t>(b.plan_bytes / bytes_per_vertex(model), 1000); }

MemoryBudget plan_memory(const DaemonConfig& c, bool secure) {
  const Limits& l = c.limits();
  MemoryBudget b;
  b.slots = std::max<uint32_t>(c.slots(), 1);
  b.total_bytes = (l.max_memory_mb() ? l.max_memory_mb() : kDefaultMaxMemoryMb) * kMiB;

  const uint64_t max_cells = l.max_map_cells();
  const uint64_t max_maps = l.max_maps();
  const uint64_t largest_map_sample = map_sample_bytes(max_cells);
  // The daemon's DDS readers of peers' samples (topics.cpp) and its writers' histories, full.
  const uint64_t readers =
      uint64_t(wire::reader_max_samples(wire::TopicKind::kPlanRequest)) * wire::accepted_payload_bytes(wire::plan_request_schema()) +
      uint64_t(wire::reader_max_samples(wire::TopicKind::kPlanCancel)) * wire::accepted_payload_bytes(wire::plan_cancel_schema()) +
      uint64_t(wire::reader_max_samples(wire::TopicKind::kDaemonStatus)) * wire::accepted_payload_bytes(wire::daemon_status_schema());
  const uint64_t solution = solution_sample_bytes(l.max_path_states());
  // Plain mode: one writer of solutions and one of statuses; secure mode: a pair per identity.
  const uint64_t pairs = secure ? wire::kMaxReplyIdentities : 1;
  const uint64_t writers = pairs * (uint64_t(wire::writer_max_samples(wire::TopicKind::kPlanSolution, secure)) * solution +
                                    uint64_t(wire::writer_max_samples(wire::TopicKind::kPlanStatus, secure)) *
                                        wire::max_payload_bytes(wire::plan_status_schema_within(l.max_debug_tree_vertices())) +
                                    uint64_t(wire::writer_max_samples(wire::TopicKind::kPathValidity, secure)) *
                                        wire::max_payload_bytes(wire::path_validity_schema()));
  const uint64_t outboxes = uint64_t{b.slots} * kOutboxSolutions * solution;
  // The kept solutions warm starts begin from and watches check (session_pool.hpp, recent_paths.hpp),
  // at their bound, the watches' own state (path_watches.hpp) and the obstacle heuristics kept across
  // requests (core obstacle_heuristic_cache.hpp).
  const uint64_t watches = uint64_t{l.max_watches() ? l.max_watches() : kDefaultMaxWatches} * PathWatches::kBytesPerWatch;
  b.obstacle_cache_bytes = l.obstacle_heuristic_cache_mb() ? l.obstacle_heuristic_cache_mb() * kMiB
                                                           : std::min(b.total_bytes / 64, kMaxDefaultObstacleCacheMb * kMiB);
  b.reserve_bytes = kProcessBytes + readers + writers + outboxes + RecentPaths::kMaxBytes + watches + b.obstacle_cache_bytes;

  // The map reader keeps one sample per map id it may hold (topics.cpp: max_maps + 2 instances).
  b.intake_queue_bytes = kIntakeQueueMaps * largest_map_sample;
  b.intake_bytes = (max_maps + 2 + 1) * largest_map_sample + b.intake_queue_bytes + max_cells * kBuildBytesPerCell;

  const uint64_t fixed = b.reserve_bytes + b.intake_bytes;
  const uint64_t side = static_cast<uint64_t>(std::ceil(std::sqrt(static_cast<double>(max_cells))));
  const uint64_t one_map = snapshot_bytes(side, side, true, true);
  if (b.total_bytes < fixed + one_map + b.slots * kMinPlanBytes) {
    too_small("limits.max_memory_mb", fixed + one_map + b.slots * kMinPlanBytes,
              "reserves for the process and DDS " + std::to_string(b.reserve_bytes / kMiB) + " MB, map samples in flight " +
                  std::to_string(b.intake_bytes / kMiB) + " MB, one map of limits.max_map_cells " +
                  std::to_string(one_map / kMiB) + " MB and 16 MB per planning slot");
  }
  const uint64_t left = b.total_bytes - fixed;
  b.plan_bytes = l.max_plan_memory_mb() ? l.max_plan_memory_mb() * kMiB : left / 2 / b.slots;
  if (b.plan_bytes < kMinPlanBytes) too_small("limits.max_plan_memory_mb", kMinPlanBytes, "a plan needs room to search");
  if (b.plan_bytes * b.slots + one_map > left) {
    throw std::invalid_argument("field 'limits.max_plan_memory_mb': " + std::to_string(b.slots) + " slots of " +
                                std::to_string(b.plan_bytes / kMiB) + " MB leave less than one map of limits.max_map_cells (" +
                                std::to_string(one_map / kMiB) + " MB) within limits.max_memory_mb");
  }
  b.maps_bytes = left - b.plan_bytes * b.slots;
  return b;
}

}  // namespace bigha::service
