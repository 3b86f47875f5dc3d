#include "session_pool.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "bigha/wire/status_names.hpp"
#include "error_codes.hpp"

namespace bigha::service {

namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

struct SessionPool::Session {
  PoolJob job;
  std::atomic<bool> stop{false};
  std::mutex mutex;        // orders solutions before the terminal status
  bool terminal = false;
  uint32_t published = 0;  // solutions sent
  double best_cost = 0;
};

SessionPool::SessionPool(uint32_t slots, uint32_t queue_bound, SessionSink& sink, PlanFunction plan_function,
                         uint32_t max_queued_per_client, uint32_t max_running_per_client)
    : sink_(sink), plan_(plan_function ? std::move(plan_function) : PlanFunction(&bigha::plan)), slots_(slots),
      queue_bound_(queue_bound), max_queued_per_client_(max_queued_per_client),
      max_running_per_client_(std::max<uint32_t>(max_running_per_client, 1)) {
  for (uint32_t i = 0; i < slots_; ++i) workers_.emplace_back([this] { worker_loop(); });
}

SessionPool::~SessionPool() { shutdown("the daemon is shutting down"); }

void SessionPool::publish_status(Session& s, wire::StatusKind status, std::string message) {
  StatusEvent e;
  e.route = s.job.route;
  e.status = status;
  e.message = std::move(message);
  e.map_version = s.job.request.map ? s.job.request.map->version : 0;
  if (s.job.request.map) e.map_id = s.job.request.map->id;
  e.total_ms = ms_since(s.job.received);  // EXECUTING: from the request's arrival to the search's start
  std::lock_guard lock(s.mutex);
  if (s.terminal) return;
  spdlog::info("request {} {} ({}, map '{}' v{}){}{}", e.route.request_id, wire::status_kind_name(status), e.route.identity,
               s.job.request.map ? s.job.request.map->id : "", e.map_version, e.message.empty() ? "" : ": ", e.message);
  sink_.on_status(e);
}

bool SessionPool::finish(Session& s, StatusEvent e) {
  e.route = s.job.route;
  e.map_version = s.job.request.map ? s.job.request.map->version : 0;
  if (s.job.request.map) e.map_id = s.job.request.map->id;
  e.total_ms = ms_since(s.job.received);
  // Map updates never touch a running plan: it ends on the snapshot it started with, and says so when
  // the map has moved on meanwhile.
  if (map_version_lookup_ && !e.map_id.empty()) {
    const uint64_t current = map_version_lookup_(e.map_id);
    if (current > e.map_version) {
      e.message += (e.message.empty() ? "" : "; ") + std::string("planned on the snapshot of map '") + e.map_id +
                   "' version " + std::to_string(e.map_version) + "; the map is now at version " + std::to_string(current);
    }
  }
  std::lock_guard lock(s.mutex);
  if (s.terminal) return false;
  s.terminal = true;
  // A watch outlives SUCCEEDED only: the vehicle drives that path.
  if (e.status != wire::SUCCEEDED) watches_.remove(s.job.route.identity, s.job.route.request_id);
  e.solutions = s.published;
  if (e.best_cost == 0) e.best_cost = s.best_cost;
  if (e.code == wire::ERROR_NONE) {
    spdlog::info("request {} {} after {:.1f} ms: {} solution(s), best cost {:.3f}{}{}", e.route.request_id,
                 wire::status_kind_name(e.status), e.total_ms, e.solutions, e.best_cost, e.message.empty() ? "" : "; ",
                 e.message);
  } else {
    spdlog::info("request {} {} (error {}) after {:.1f} ms: {}", e.route.request_id, wire::status_kind_name(e.status),
                 static_cast<int>(e.code), e.total_ms, e.message);
  }
  sink_.on_status(e);
  return true;
}

void SessionPool::reject(const ReplyRoute& route, wire::ErrorCode code, std::string message, bool log) {
  {
    std::lock_guard lock(mutex_);
    ++requests_total_;
  }
  StatusEvent e;
  e.route = route;
  e.status = wire::REJECTED;
  e.code = code;
  e.message = std::move(message);
  if (log) spdlog::info("request {} REJECTED ({}, error {}): {}", route.request_id, route.identity, static_cast<int>(code), e.message);
  sink_.on_status(e);
}

bool SessionPool::submit(PoolJob job) {
  auto session = std::make_shared<Session>();
  session->job = std::move(job);
  // A warm start: the replaced request's newest solution (running or ended), which plan() joins,
  // re-validates on this request's map and emits as solution 0 when it is still drivable.
  std::string warm_note;
  if (PoolJob& j = session->job; j.warm_start && !j.replaces.empty()) {
    if (auto previous = recent_.find(j.route.identity, j.replaces, j.request.problem.model)) {
      j.request.problem.previous = std::move(*previous);
    } else {
      warm_note = "warm_start: no solution of request '" + j.replaces + "' of yours is kept; planned from scratch";
    }
  }
  const ReplyRoute& route = session->job.route;
  const std::string& id = route.request_id;
  const std::string& client = route.identity;   // owns the request id
  const std::string& account = route.account;  // whose queue share it takes
  std::shared_ptr<Session> replaced;
  std::string accepted_note;
  {
    std::unique_lock lock(mutex_);
    if (stopping_) {
      lock.unlock();
      reject(route, wire::INTERNAL, "the daemon is shutting down");
      return true;
    }
    if (active_.count({client, id})) {
      ++duplicates_;
      lock.unlock();
      spdlog::warn("request {} of {} ignored: that identity already has an active request of this id", id, client);
      return false;
    }
    if (!session->job.replaces.empty()) {
      auto it = active_.find({client, session->job.replaces});
      if (it != active_.end()) {
        replaced = it->second;
      } else {
        accepted_note = "replaces names no active request '" + session->job.replaces + "' of yours; planned as a new request";
      }
    }
    // Queued jobs a worker has not picked up yet count against the slots first, then the queue.
    if (!replaced && running_ + queue_.size() >= static_cast<std::size_t>(slots_) + queue_bound_) {
      lock.unlock();
      reject(route, wire::OVER_CAPACITY,
             "all " + std::to_string(slots_) + " planning slots are busy and " + std::to_string(queue_bound_) +
                 " requests are queued; retry later or raise slots / queue_bound in the daemon's configuration");
      return true;
    }
    if (!replaced && queued_of_account_locked(account) >= max_queued_per_client_) {
      lock.unlock();
      reject(route, wire::OVER_CAPACITY,
             "'" + account + "' already has " + std::to_string(max_queued_per_client_) +
                 " requests waiting for a slot (limits.max_queued_per_client, counted per process in plain mode, per "
                 "subject in secure mode); send `replaces` to supersede one, or wait for them");
      return true;
    }
    if (session->job.watch) {
      Watch w{route, session->job.request.map->id, session->job.request.problem,
              session->job.request.options.near_meet == NearMeetMode::kPaper};
      if (std::string why = watches_.add(std::move(w), session->job.replaces); !why.empty()) {
        lock.unlock();
        reject(route, wire::OVER_CAPACITY, why);
        return true;
      }
    } else if (!session->job.replaces.empty()) {
      watches_.remove(client, session->job.replaces);  // replaced: the vehicle no longer drives that path
    }
    ++requests_total_;
    active_[{client, id}] = session;
    if (replaced) {
      // The old request's slot (or queue place) goes to its replacement: ahead of the queue.
      active_.erase({client, replaced->job.route.request_id});
      for (auto q = queue_.begin(); q != queue_.end(); ++q) {
        if (*q == replaced) {
          queue_.erase(q);
          break;
        }
      }
      queue_.push_front(session);
    } else {
      queue_.push_back(session);
    }
    // ACCEPTED goes out before a worker can publish EXECUTING.
    if (!warm_note.empty()) accepted_note += (accepted_note.empty() ? "" : "; ") + warm_note;
    publish_status(*session, wire::ACCEPTED, accepted_note);
  }
  if (replaced) {
    replaced->stop.store(true);
    StatusEvent e;
    e.status = wire::CANCELED;
    e.message = "replaced by request " + id;
    finish(*replaced, e);
  }
  cv_.notify_one();
  return true;
}

bool SessionPool::cancel(const std::string& identity, const std::string& request_id, const std::string& message) {
  std::shared_ptr<Session> session;
  {
    std::lock_guard lock(mutex_);
    auto it = active_.find({identity, request_id});
    if (it != active_.end()) session = it->second;
  }
  if (!session) return watches_.remove(identity, request_id);  // ended: only its watch was left
  return cancel_session(session, message);
}

bool SessionPool::cancel_session(const std::shared_ptr<Session>& session, const std::string& message) {
  {
    std::lock_guard lock(mutex_);
    auto it = active_.find({session->job.route.identity, session->job.route.request_id});
    if (it == active_.end() || it->second != session) return false;
    active_.erase(it);
    for (auto q = queue_.begin(); q != queue_.end(); ++q) {
      if (*q == session) {
        queue_.erase(q);
        break;
      }
    }
    const std::string& account = session->job.route.account;
    if (!running_by_account_.count(account) && queued_of_account_locked(account) == 0) last_start_of_account_.erase(account);
  }
  // CANCELED first, then stop: a search that sees the stop flag ends at once, and its own terminal
  // status (ABORTED "stopped", or SUCCEEDED with what it found) must not overtake the cancel's.
  StatusEvent e;
  e.status = wire::CANCELED;
  e.message = message;
  finish(*session, e);
  session->stop.store(true);
  return true;
}

bool SessionPool::active_for_another(const std::string& identity, const std::string& request_id) const {
  std::lock_guard lock(mutex_);
  for (const auto& [key, session] : active_) {
    if (key.second == request_id && key.first != identity) return true;
  }
  return false;
}

std::size_t SessionPool::cancel_from(const wire::GuidPrefix& participant, const std::string& message) {
  std::vector<std::shared_ptr<Session>> sessions;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [key, session] : active_) {
      if (session->job.route.participant == participant) sessions.push_back(session);
    }
  }
  std::size_t n = 0;
  for (const auto& s : sessions) n += cancel_session(s, message) ? 1 : 0;
  watches_.remove_participant(participant);
  return n;
}

std::size_t SessionPool::active_from(const wire::GuidPrefix& participant) const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [key, session] : active_) n += session->job.route.participant == participant ? 1 : 0;
  return n;
}

void SessionPool::shutdown(const std::string& message) {
  std::vector<std::shared_ptr<Session>> sessions;
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    for (auto& [id, s] : active_) sessions.push_back(s);
    active_.clear();
    queue_.clear();
  }
  cv_.notify_all();
  for (auto& s : sessions) {
    s->stop.store(true);
    StatusEvent e;
    e.status = wire::ABORTED;
    e.code = wire::INTERNAL;
    e.message = message;
    finish(*s, e);
  }
  for (auto& w : workers_) {
    if (w.joinable()) w.join();
  }
  workers_.clear();
}

PoolStats SessionPool::stats() const {
  std::lock_guard lock(mutex_);
  PoolStats s;
  s.slots = slots_;
  s.active = running_;
  s.queued = static_cast<uint32_t>(queue_.size());
  s.requests_total = requests_total_;
  s.duplicates = duplicates_;
  s.expansions_total = expansions_total_.load();
  return s;
}

uint32_t SessionPool::queued_of_account_locked(const std::string& account) const {
  uint32_t n = 0;
  for (const auto& q : queue_) n += q->job.route.account == account ? 1 : 0;
  return n;
}

std::shared_ptr<SessionPool::Session> SessionPool::take_next_locked() {
  // Fewest running jobs first, then the account served least recently (never: 0), then queue order;
  // accounts already at max_running_per_client wait. Round robin across accounts, not participants.
  auto best = queue_.end();
  std::pair<uint32_t, uint64_t> best_key{UINT32_MAX, UINT64_MAX};
  for (auto q = queue_.begin(); q != queue_.end(); ++q) {
    const std::string& account = (*q)->job.route.account;
    auto r = running_by_account_.find(account);
    auto l = last_start_of_account_.find(account);
    const std::pair<uint32_t, uint64_t> key{r == running_by_account_.end() ? 0 : r->second,
                                            l == last_start_of_account_.end() ? 0 : l->second};
    if (key.first < max_running_per_client_ && key < best_key) {
      best = q;
      best_key = key;
    }
  }
  if (best == queue_.end()) return nullptr;
  std::shared_ptr<Session> session = *best;
  queue_.erase(best);
  last_start_of_account_[session->job.route.account] = ++starts_;
  return session;
}

void SessionPool::worker_loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    std::shared_ptr<Session> session;
    cv_.wait(lock, [&] { return stopping_ || (!queue_.empty() && (session = take_next_locked()) != nullptr); });
    if (stopping_) return;  // checked first in the predicate: nothing was taken
    const std::string account = session->job.route.account;
    ++running_;
    ++running_by_account_[account];
    lock.unlock();
    run(session);
    lock.lock();
    --running_;
    if (auto r = running_by_account_.find(account); r != running_by_account_.end() && --r->second == 0) {
      running_by_account_.erase(r);
      // An account with nothing running or queued needs no history: the tables stay as small as the queue.
      if (queued_of_account_locked(account) == 0) last_start_of_account_.erase(account);
    }
    // This account's waiting jobs may have become eligible for another worker.
    if (!queue_.empty()) cv_.notify_all();
    auto it = active_.find({session->job.route.identity, session->job.route.request_id});
    if (it != active_.end() && it->second == session) active_.erase(it);
  }
}

void SessionPool::run(const std::shared_ptr<Session>& session) {
  Session& s = *session;
  if (s.stop.load()) return;  // canceled or replaced while queued: already terminal
  publish_status(s, wire::EXECUTING);
  const uint64_t map_version = s.job.request.map->version;
  auto on_solution = [&s, this, map_version](const PlanSolutionEvent& event) {
    std::lock_guard lock(s.mutex);
    if (s.terminal) return;
    s.best_cost = event.cost;
    recent_.remember(s.job.route.identity, s.job.route.account, s.job.route.request_id, s.job.request.problem.model, event,
                     s.published);
    sink_.on_solution(s.job.route, s.published, map_version, event);
    ++s.published;
  };
  StatusEvent e;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult result = plan_(s.job.request.map, s.job.request.problem, s.job.request.options, on_solution, &s.stop);
    e.planning_ms = ms_since(t0);
    e.expansions_forward = result.expansions_forward;
    e.expansions_backward = result.expansions_backward;
    e.vertices = result.vertices;
    e.tree = std::move(result.tree);  // empty unless the request asked (options.record_tree)
    if (result.best) e.best_cost = result.best->cost;
    if (result.partial && !result.best) {
      std::lock_guard lock(s.mutex);
      if (!s.terminal) {
        sink_.on_partial(s.job.route, s.published, map_version, *result.partial);
        e.partial_sent = true;
      }
    }
    expansions_total_ += result.expansions_forward + result.expansions_backward;
    switch (result.status) {
      case PlanStatus::kSolved:
        e.status = wire::SUCCEEDED;
        e.message = result.message;
        break;
      case PlanStatus::kStopped:
        if (result.best) {
          e.status = wire::SUCCEEDED;
          e.message = "stopped early; the best solution found is final";
        } else {
          e.status = wire::ABORTED;
          e.code = wire::NO_PATH_IN_BUDGET;
          e.message = "the search was stopped before it found a path";
        }
        break;
      case PlanStatus::kNoPathInBudget:
        e.status = wire::ABORTED;
        e.code = wire::NO_PATH_IN_BUDGET;
        e.message = "no path found within the budget (" +
                    std::to_string(result.expansions_forward + result.expansions_backward) +
                    " expansions); raise max expansions or the deadline, or relax the goal tolerance" +
                    (result.message.empty() ? "" : ": " + result.message);
        break;
      case PlanStatus::kExhausted:
        e.status = wire::ABORTED;
        e.code = wire::NO_PATH_IN_BUDGET;
        e.message = "the search space is exhausted: no path exists at the finest level for this model and footprint" +
                    (result.message.empty() ? "" : std::string(": ") + result.message);
        break;
      case PlanStatus::kVertexCap:  // the memory part of the budget (limits.max_memory_mb)
        e.status = wire::ABORTED;
        e.code = wire::NO_PATH_IN_BUDGET;
        e.message = result.message + "; the daemon's memory budget (limits.max_memory_mb) sets this cap";
        break;
      case PlanStatus::kInvalidInput:  // validate_request ran the same check: a map changed under it, say
        e.status = wire::ABORTED;
        e.code = to_wire(result.error);
        e.message = result.message;
        break;
    }
  } catch (const std::exception& ex) {
    e.status = wire::ABORTED;
    e.code = wire::INTERNAL;
    e.message = std::string("internal error while planning: ") + ex.what();
  }
  finish(s, e);
}

}  // namespace bigha::service
