#include "watch_checker.hpp"

#include <spdlog/spdlog.h>

#include "wire_convert.hpp"

namespace bigha::service {

WatchChecker::WatchChecker(std::string daemon, SessionPool& pool, Publish publish)
    : daemon_(std::move(daemon)), pool_(pool), publish_(std::move(publish)), thread_([this] { loop(); }) {}

WatchChecker::~WatchChecker() { stop(); }

void WatchChecker::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

uint64_t WatchChecker::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

void WatchChecker::installed(MapSnapshotPtr snapshot, Clock::time_point at) {
  if (!snapshot || pool_.watches().size() == 0) return;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    // A newer version of a map still waiting replaces it: only the newest is worth checking, and each
    // queued snapshot pins its version's memory (charged to the maps' budget by the map store).
    for (Item& waiting : queue_) {
      if (waiting.snapshot->id != snapshot->id) continue;
      spdlog::debug("watches: map '{}' version {} not checked: version {} came before the checker reached it",
                    waiting.snapshot->id, waiting.snapshot->version, snapshot->version);
      waiting = {std::move(snapshot), at};
      return;
    }
    if (queue_.size() >= kMaxQueued) {
      spdlog::warn("watches: map '{}' version {} not checked: {} versions already wait for the checker", queue_.front().snapshot->id,
                   queue_.front().snapshot->version, kMaxQueued);
      queue_.pop_front();
    }
    queue_.push_back({std::move(snapshot), at});
  }
  cv_.notify_one();
}

void WatchChecker::loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    Item item = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    try {
      check(item);
    } catch (const std::exception& e) {
      spdlog::error("watches: checking map '{}' version {}: {}", item.snapshot->id, item.snapshot->version, e.what());
    }
    lock.lock();
  }
}

void WatchChecker::check(const Item& item) {
  const MapSnapshotPtr& map = item.snapshot;
  for (const Watch& w : pool_.watches().on_map(map->id)) {
    const auto solution = pool_.newest_solution(w.route.identity, w.route.request_id);
    if (!solution) {
      spdlog::debug("watch of request {} ({}): no solution kept yet; map '{}' version {} not checked", w.route.request_id,
                    w.route.identity, map->id, map->version);
      continue;
    }
    const auto t0 = Clock::now();
    const SolutionCheck c = check_solution(map, w.problem, *solution, w.allow_bridges);
    const double validate_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    wire::PathValidity s;
    s.request_id(w.route.request_id);
    s.requester(bounded_text(w.route.requester, BIGHA_MAX_IDENTITY_LENGTH));
    s.daemon(daemon_);
    s.map_version(map->version);
    s.valid(c.ok);
    s.first_invalid_index(c.ok ? -1 : static_cast<int32_t>(std::min<int64_t>(c.first_invalid_index, INT32_MAX)));
    s.reason(bounded_text(c.message, BIGHA_MAX_MESSAGE_LENGTH));
    s.sequence_number(solution->sequence);
    const double check_ms = std::chrono::duration<double, std::milli>(Clock::now() - item.at).count();
    s.check_ms(check_ms);
    // A watch that ended while it was checked gets nothing more.
    if (!pool_.watches().watched(w.route.identity, w.route.request_id)) continue;
    const bool ok = publish_(w.route, s);
    {
      std::lock_guard lock(mutex_);
      written_ += ok ? 1 : 0;
    }
    // A path that became invalid is an event; a valid one is routine at 25 Hz of patches.
    spdlog::log(c.ok && ok ? spdlog::level::debug : spdlog::level::info,
                "watch of request {} ({}): map '{}' v{}: {}{}; {:.3f} ms from the version's installation to the write "
                "(validation {:.3f} ms){}",
                 w.route.request_id, w.route.identity, map->id, map->version, c.ok ? "valid" : "INVALID at state ",
                 c.ok ? std::string() : std::to_string(c.first_invalid_index), check_ms, validate_ms,
                 ok ? "" : "; the sample could not be written");
  }
}

}  // namespace bigha::service
