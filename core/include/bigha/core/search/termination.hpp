#pragma once
// When one search direction must stop, in one place (like OMPL's PlannerTerminationCondition): its
// expansion budget, its memory cap, its deadline and the two stop tokens. IGHA* asks it before every
// expansion; its linear passes (Bound, Project, Activate) ask only the tokens.
#include <atomic>
#include <chrono>
#include <cstdint>

namespace bigha {

// How a search direction ended; kRunning while it runs.
enum class IghaEnd : uint8_t { kRunning, kExhausted, kBudget, kDeadline, kStopped, kExternal, kVertexCap };

struct SearchTermination {
  uint64_t max_expansions = 0;  // 0 = unlimited
  // Vertices this direction may store (0 = unlimited): a memory cap. The search ends with kVertexCap
  // before the expansion that would pass it (one expansion may add its successors beyond it).
  uint64_t max_vertices = 0;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  const std::atomic<bool>* caller_stop = nullptr;  // the caller's stop request (plan()'s `stop`)
  const std::atomic<bool>* driver_stop = nullptr;  // the driver's (Bi-IGHA*: the total budget is spent)

  bool stop_requested() const {
    return (caller_stop && caller_stop->load(std::memory_order_relaxed)) ||
           (driver_stop && driver_stop->load(std::memory_order_relaxed));
  }

  // Why the search must end before its next expansion, or kRunning. Reading the clock costs more
  // than an expansion's bookkeeping, so the caller says when to (IGHA*: every 32 steps).
  IghaEnd reason(uint64_t expansions, uint64_t vertices, bool read_clock) const {
    if (stop_requested()) return IghaEnd::kStopped;
    if (max_expansions && expansions >= max_expansions) return IghaEnd::kBudget;
    if (max_vertices && vertices >= max_vertices) return IghaEnd::kVertexCap;
    if (read_clock && std::chrono::steady_clock::now() >= deadline) return IghaEnd::kDeadline;
    return IghaEnd::kRunning;
  }
};

}  // namespace bigha
