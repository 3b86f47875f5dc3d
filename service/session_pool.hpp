#pragma once
// A bounded pool of planning slots with a bounded queue, cancel and replace.
//
// Every submitted request ends in exactly one terminal status (finish() is first-wins under the
// session's mutex), and no solution leaves after it: solutions and the terminal status are published
// under the same mutex, and a solution arriving after the terminal status is dropped.
#include <atomic>
#include <chrono>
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

#include "bigha/core/planner.hpp"
#include "bigha/wire/bigha.h"
#include "reply_route.hpp"
#include "path_watches.hpp"
#include "recent_paths.hpp"
#include "request_validation.hpp"

namespace bigha::service {

struct StatusEvent {
  ReplyRoute route;    // the request and where its answers go
  std::string map_id;  // the map the request plans on (empty when rejected before validation)
  wire::StatusKind status = wire::ACCEPTED;
  wire::ErrorCode code = wire::ERROR_NONE;
  std::string message;
  uint64_t map_version = 0;
  // Final statistics (terminal statuses only).
  uint32_t solutions = 0;  // solutions found for this request
  uint32_t solutions_dropped = 0;  // of those, dropped by the outbox (filled in where it drops them)
  double best_cost = 0;
  uint64_t expansions_forward = 0, expansions_backward = 0, vertices = 0;
  double planning_ms = 0, total_ms = 0;
  std::vector<TreeVertex> tree;  // a sample of both search trees, when the request asked (terminal only)
  bool partial_sent = false;     // a partial path went out before this (terminal) status
};

// Where the pool's events go (the DDS publishers, or a test double). Called from pool and search
// threads; implementations must be thread safe and must not call back into the pool.
class SessionSink {
 public:
  virtual ~SessionSink() = default;
  virtual void on_status(const StatusEvent& event) = 0;
  virtual void on_solution(const ReplyRoute& route, uint32_t sequence, uint64_t map_version,
                           const PlanSolutionEvent& solution) = 0;
  // A partial path (PlanOptions::partial_path) of a plan that found no solution, before its terminal
  // status; `sequence` is the number of solutions (0).
  virtual void on_partial(const ReplyRoute& route, uint32_t sequence, uint64_t map_version, const PlanPartialPath& partial) = 0;
};

// The planning call, replaceable in tests.
using PlanFunction = std::function<PlanResult(const MapSnapshotPtr&, const PlanProblem&, const PlanOptions&,
                                              const std::function<void(const PlanSolutionEvent&)>&,
                                              const std::atomic<bool>*)>;

struct PoolJob {
  ReplyRoute route;      // request id and requester; requests are keyed by (route.identity, route.request_id)
  std::string replaces;  // a request of the same identity
  bool warm_start = false;  // with replaces: plan from the replaced request's newest solution (recent_paths.hpp)
  bool watch = false;       // re-validate its newest solution on every map version (path_watches.hpp)
  ValidatedRequest request;
  std::chrono::steady_clock::time_point received;
};

struct PoolStats {
  uint32_t slots = 0;
  uint32_t active = 0;
  uint32_t queued = 0;
  uint64_t requests_total = 0;     // accepted or rejected by the pool since start
  uint64_t expansions_total = 0;   // of finished requests
  uint64_t duplicates = 0;         // requests ignored: their identity already had an active request of that id
};

// Requests belong to identities (reply_route.hpp): request ids are unique per identity, and only
// the same identity cancels or replaces its requests. Limits and scheduling count accounts (a
// process in plain mode, a subject in secure mode: ReplyRoute::account), so a process that opens
// more participants gets no more. A free slot takes the queued job whose account runs the fewest
// jobs at that moment; among those, the account whose last job started longest ago (or never),
// then the oldest job of that account (a replacement takes its predecessor's place at the head).
// Accounts are served in turn, so one that floods the queue waits behind every other account's next
// job; with `max_queued_per_client` it cannot fill the queue either, and with
// `max_running_per_client` below the number of slots it cannot hold every slot: another account's
// request always finds one free.
class SessionPool {
 public:
  SessionPool(uint32_t slots, uint32_t queue_bound, SessionSink& sink, PlanFunction plan_function = {},
              uint32_t max_queued_per_client = UINT32_MAX, uint32_t max_running_per_client = UINT32_MAX);
  ~SessionPool();
  SessionPool(const SessionPool&) = delete;
  SessionPool& operator=(const SessionPool&) = delete;

  // Publishes ACCEPTED and runs or queues the job, or publishes REJECTED (OVER_CAPACITY when the
  // slots and the queue are full or the account already has max_queued_per_client jobs waiting).
  // A job whose identity already has an active request of that id is ignored (counted in
  // PoolStats::duplicates): answering it would give that request a second terminal status. A job
  // that replaces a request of the same identity cancels it (CANCELED) and takes its place ahead of
  // the queue; one whose `replaces` names no active request of its identity runs as a new request,
  // and its ACCEPTED says so. Returns false for an ignored duplicate.
  bool submit(PoolJob job);
  // Publishes a rejection of a request that never reached the pool (failed validation).
  // With log = false the caller logs (the daemon summarises rate-limit refusals).
  void reject(const ReplyRoute& route, wire::ErrorCode code, std::string message, bool log = true);
  // Cancels a queued or running request of `identity`: CANCELED at once; the search stops within
  // about a millisecond; its watch ends. A request that already ended only has its watch ended.
  // Returns false when that identity has no such active or watched request.
  bool cancel(const std::string& identity, const std::string& request_id,
              const std::string& message = "canceled by the client");
  // Whether an identity other than `identity` has an active request of that id.
  bool active_for_another(const std::string& identity, const std::string& request_id) const;
  // Cancels every request sent by `participant` (its client is gone) and ends its watches; returns
  // how many requests it canceled.
  std::size_t cancel_from(const wire::GuidPrefix& participant, const std::string& message);
  // The requests still active (queued or running) of one participant.
  std::size_t active_from(const wire::GuidPrefix& participant) const;
  // Ends every request as ABORTED with `message` and joins the slots. Idempotent.
  void shutdown(const std::string& message);

  PoolStats stats() const;

  // Watched requests (PlanRequest.watch) and their newest solutions. A job with `watch` beyond the
  // watch limits is REJECTED (OVER_CAPACITY); a replacement without it ends the replaced one's
  // watch, as does every terminal status but SUCCEEDED.
  PathWatches& watches() { return watches_; }
  std::optional<PlanSolutionEvent> newest_solution(const std::string& identity, const std::string& request_id) const {
    return recent_.solution(identity, request_id);
  }

  // Where finish() learns the current version of a map, to say so when a request ends on an older
  // snapshot than the map's current one. Set before the first submit.
  void set_map_version_lookup(std::function<uint64_t(const std::string&)> lookup) { map_version_lookup_ = std::move(lookup); }

 private:
  struct Session;
  void worker_loop();
  void run(const std::shared_ptr<Session>& session);
  // First terminal status wins; returns false when the session had already ended.
  bool finish(Session& session, StatusEvent event);
  void publish_status(Session& session, wire::StatusKind status, std::string message = {});
  // Under mutex_: removes and returns the job the next free slot runs (see the class comment), or
  // null when every queued job's client already runs max_running_per_client jobs.
  std::shared_ptr<Session> take_next_locked();
  uint32_t queued_of_account_locked(const std::string& account) const;
  bool cancel_session(const std::shared_ptr<Session>& session, const std::string& message);
  using Key = std::pair<std::string, std::string>;  // (identity, request id)

  SessionSink& sink_;
  PlanFunction plan_;
  std::function<uint64_t(const std::string&)> map_version_lookup_;
  const uint32_t slots_;
  const uint32_t queue_bound_;
  const uint32_t max_queued_per_client_;
  const uint32_t max_running_per_client_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Session>> queue_;
  std::map<Key, std::shared_ptr<Session>> active_;  // queued or running
  uint32_t running_ = 0;
  std::map<std::string, uint32_t> running_by_account_;  // accounts with at least one running job
  std::map<std::string, uint64_t> last_start_of_account_;  // accounts with a running or queued job: when one last started
  uint64_t starts_ = 0;
  uint64_t requests_total_ = 0;
  uint64_t duplicates_ = 0;
  std::atomic<uint64_t> expansions_total_{0};
  RecentPaths recent_;  // every request's newest solution, for warm starts and watches (its own lock)
  PathWatches watches_{recent_, 0, 0};  // set_limits before the first submit
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace bigha::service
