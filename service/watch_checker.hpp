#pragma once
// Re-validates watched paths (path_watches.hpp) when a map version is installed, on a thread of its
// own: the map store's worker only queues the snapshot, so watches never delay map application.
// For each watch on that map with a kept solution, core's check_solution (planner.hpp) on the new
// snapshot gives valid / the first invalid state, written as a wire::PathValidity whose check_ms is
// the time from the version's installation to the write (queueing and validation; docs/WIRE.md).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "bigha/core/map_snapshot.hpp"
#include "bigha/wire/bigha.h"
#include "session_pool.hpp"

namespace bigha::service {

class WatchChecker {
 public:
  using Clock = std::chrono::steady_clock;
  // Writes one sample to the requester (false: it could not be written). Called on the checker's thread.
  using Publish = std::function<bool(const ReplyRoute&, wire::PathValidity&)>;
  // Versions waiting to be checked at most, one per map (a newer version of a waiting map replaces it);
  // beyond, the oldest waiting one is skipped (and logged).
  static constexpr std::size_t kMaxQueued = 64;

  WatchChecker(std::string daemon, SessionPool& pool, Publish publish);
  ~WatchChecker();
  WatchChecker(const WatchChecker&) = delete;
  WatchChecker& operator=(const WatchChecker&) = delete;

  // A version was installed (the map store's worker): queued, checked on the checker's thread.
  void installed(MapSnapshotPtr snapshot, Clock::time_point at);
  // Stops the thread; what is queued is dropped. Idempotent.
  void stop();
  uint64_t written() const;

 private:
  struct Item {
    MapSnapshotPtr snapshot;
    Clock::time_point at;
  };
  void loop();
  void check(const Item& item);

  const std::string daemon_;
  SessionPool& pool_;
  Publish publish_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool stopping_ = false;
  uint64_t written_ = 0;
  std::thread thread_;
};

}  // namespace bigha::service
