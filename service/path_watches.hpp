#pragma once
// The watched requests (PlanRequest.watch): on every map version the daemon applies, each watch on
// that map has its request's newest solution re-validated (watch_checker.hpp). A watch lasts while
// its request runs and after it SUCCEEDED (the vehicle drives the path), until the request is
// canceled (also after it ended), replaced (a replacement with `watch` takes the watch over, from its
// own newer start), ends otherwise, or its participant leaves. The path itself lives in RecentPaths,
// pinned while watched: one store of kept solutions. Bounded: `max_total` watches in all and
// `max_per_account` per account (a process in plain mode, a subject in secure mode). Thread-safe.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "bigha/core/planner.hpp"
#include "recent_paths.hpp"
#include "reply_route.hpp"

namespace bigha::service {

struct Watch {
  ReplyRoute route;
  std::string map_id;
  PlanProblem problem;  // what the path is checked against (start, goal region, model, footprint); no previous path
  bool allow_bridges = false;  // paper mode: its bridges are accepted (checked for collisions only)
};

class PathWatches {
 public:
  // What one watch costs the daemon beyond its path (which RecentPaths' bound holds): the request's
  // problem and route, and its share of the validity writer's history. Charged in memory_budget.cpp.
  static constexpr uint64_t kBytesPerWatch = 2048;

  PathWatches(RecentPaths& paths, uint32_t max_total, uint32_t max_per_account);

  // Watches `watch.route`'s request; the watch of `replaces` (same identity; empty: none) ends in the
  // same step, so a replacement at the limit keeps watching. Returns an empty string, or why it is
  // refused (nothing changes then).
  std::string add(Watch watch, const std::string& replaces = {});
  // Ends the watch of that request of that identity; false when there was none.
  bool remove(const std::string& identity, const std::string& request_id);
  // Ends every watch of requests sent by `participant`; returns how many.
  std::size_t remove_participant(const wire::GuidPrefix& participant);
  // The watches on `map_id`, copied (the checker works without the lock).
  std::vector<Watch> on_map(const std::string& map_id) const;
  bool watched(const std::string& identity, const std::string& request_id) const;
  std::size_t size() const;
  // Before the first add (the daemon's limits.max_watches, max_watches_per_client).
  void set_limits(uint32_t max_total, uint32_t max_per_account);

 private:
  using Key = std::pair<std::string, std::string>;  // identity, request id
  void erase_locked(std::map<Key, Watch>::iterator it);

  RecentPaths& paths_;
  mutable std::mutex mutex_;
  uint32_t max_total_;
  uint32_t max_per_account_;
  std::map<Key, Watch> watches_;
  std::map<std::string, uint32_t> per_account_;
};

}  // namespace bigha::service
