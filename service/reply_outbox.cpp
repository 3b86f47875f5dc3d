#include "reply_outbox.hpp"

#include <algorithm>
#include <tuple>

#include <spdlog/spdlog.h>

namespace bigha::service {

namespace {
bool is_terminal(wire::StatusKind s) { return s != wire::ACCEPTED && s != wire::EXECUTING; }
}  // namespace

ReplyOutbox::ReplyOutbox(ReplyWriters& writers, Options options, OnUnmatched on_unmatched, OnOverflow on_overflow)
    : writers_(writers), options_(options), on_unmatched_(std::move(on_unmatched)), on_overflow_(std::move(on_overflow)),
      thread_([this] { loop(); }) {}

ReplyOutbox::~ReplyOutbox() { stop(); }

void ReplyOutbox::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  boxes_.clear();
  queued_ = 0;
  drained_cv_.notify_all();
}

ReplyOutbox::Box* ReplyOutbox::box_locked(const ReplyRoute& route) {
  const Key key{route.identity, route.request_id};
  auto it = boxes_.find(key);
  if (it != boxes_.end()) return &it->second;
  auto count = per_account_.find(route.account);
  if (boxes_.size() >= options_.max_outboxes ||
      (count != per_account_.end() && count->second >= options_.max_outboxes_per_account)) {
    ++answers_dropped_;
    ++overflow_[overflow_.size() < 64 || overflow_.count(route.identity) ? route.identity : "<others>"];
    return nullptr;
  }
  ++per_account_[route.account];
  Box& box = boxes_[key];
  box.route = route;
  box.created = Clock::now();
  return &box;
}

void ReplyOutbox::status(const ReplyRoute& route, wire::PlanStatus sample) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    Box* box = box_locked(route);
    if (box == nullptr) return;
    box->messages.emplace_back(std::move(sample));
    ++queued_;
    work_ = true;
  }
  cv_.notify_one();
}

void ReplyOutbox::solution(const ReplyRoute& route, wire::PlanSolution sample) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    Box* box = box_locked(route);
    if (box == nullptr) return;
    if (box->pending_solutions >= options_.max_pending_solutions) {
      // Superseded while waiting: the oldest waiting intermediate solution gives way to this better
      // one. Solution 0 stays: for a vehicle the first path is the one that matters most.
      for (auto m = box->messages.begin(); m != box->messages.end(); ++m) {
        if (const auto* s = std::get_if<wire::PlanSolution>(&*m); s != nullptr && s->sequence_number() != 0) {
          box->messages.erase(m);
          --box->pending_solutions;
          --queued_;
          ++box->dropped;
          ++solutions_dropped_;
          break;
        }
      }
    }
    box->messages.emplace_back(std::move(sample));
    ++box->pending_solutions;
    ++queued_;
    work_ = true;
  }
  cv_.notify_one();
}

void ReplyOutbox::wake() {
  {
    std::lock_guard lock(mutex_);
    work_ = true;
  }
  cv_.notify_one();
}

void ReplyOutbox::post(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    tasks_.push_back(std::move(task));
    work_ = true;
  }
  cv_.notify_one();
}

bool ReplyOutbox::drain(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return drained_cv_.wait_for(lock, timeout, [&] { return queued_ == 0 || stopping_; }) && queued_ == 0;
}

uint64_t ReplyOutbox::solutions_dropped() const {
  std::lock_guard lock(mutex_);
  return solutions_dropped_;
}

uint64_t ReplyOutbox::answers_dropped() const {
  std::lock_guard lock(mutex_);
  return answers_dropped_;
}

std::size_t ReplyOutbox::outboxes() const {
  std::lock_guard lock(mutex_);
  return boxes_.size();
}

bool ReplyOutbox::take_solution_token_locked(const ReplyRoute& route, Clock::time_point now) {
  const std::string key = options_.writer_per_identity ? route.identity : std::string();
  auto [it, fresh] = buckets_.try_emplace(key);
  Bucket& b = it->second;
  if (fresh) b = {static_cast<double>(options_.solution_burst), now};
  b.tokens = std::min<double>(options_.solution_burst,
                              b.tokens + std::chrono::duration<double>(now - b.updated).count() * options_.solutions_per_s);
  b.updated = now;
  if (b.tokens < 1.0) return false;
  b.tokens -= 1.0;
  return true;
}

void ReplyOutbox::forget(const wire::GuidPrefix& participant) {
  std::lock_guard lock(mutex_);
  answered_.erase(participant);
}

bool ReplyOutbox::gate_open_locked(Box& b, bool is_status, Clock::time_point now, std::vector<ReplyRoute>& unmatched) {
  // The settle runs from the later of the request's arrival (the box) and the match, for a
  // participant's first answers only.
  const Clock::time_point since = is_status ? b.status_since : b.solution_since;
  const bool open = since != Clock::time_point::max() &&
                    (b.route.readers_first || answered_.count(b.route.participant) > 0 ||
                     now - std::max(since, b.created) >= options_.first_contact_settle);
  if (open || now - b.created < options_.match_timeout) return open;
  if (is_status && !b.unmatched_reported) {
    b.unmatched_reported = true;
    unmatched.push_back(b.route);
  }
  return is_status;  // statuses go out anyway; solutions are dropped by the caller
}

void ReplyOutbox::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    while (!tasks_.empty()) {
      auto task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      try {
        task();
      } catch (const std::exception& e) {
        spdlog::error("reply writer task: {}", e.what());
      }
      lock.lock();
    }
    // The gates: asked of the writers without this lock held (asking may make DDS writers, and a
    // DDS thread reporting a match calls wake(), which takes this lock).
    std::vector<std::pair<Key, bool>> closed;  // (box, gate of its first message is the status one)
    for (auto& [key, b] : boxes_) {
      if (b.messages.empty()) continue;
      const bool is_status = std::holds_alternative<wire::PlanStatus>(b.messages.front());
      if ((is_status ? b.status_since : b.solution_since) == Clock::time_point::max()) closed.emplace_back(key, is_status);
    }
    if (!closed.empty()) {
      // One question per writer, requesting participant and gate, however many of its requests
      // wait: a peer with thousands of unanswered requests (a burst, a flood) costs one each.
      using Ask = std::tuple<std::string, wire::GuidPrefix, bool>;  // (identity's writer, participant, status gate)
      std::map<Ask, std::pair<ReplyRoute, std::optional<Clock::time_point>>> asks;
      for (const auto& [key, is_status] : closed) {
        const ReplyRoute& r = boxes_.at(key).route;
        asks.try_emplace(Ask{options_.writer_per_identity ? r.identity : std::string(), r.participant, is_status}, r, std::nullopt);
      }
      lock.unlock();
      for (auto& [ask, answer] : asks) {
        answer.second = std::get<2>(ask) ? writers_.status_matched(answer.first) : writers_.solution_matched(answer.first);
      }
      lock.lock();
      for (const auto& [key, is_status] : closed) {
        auto it = boxes_.find(key);
        if (it == boxes_.end()) continue;
        const ReplyRoute& r = it->second.route;
        const auto& since = asks.at(Ask{options_.writer_per_identity ? r.identity : std::string(), r.participant, is_status}).second;
        if (!since) continue;
        (is_status ? it->second.status_since : it->second.solution_since) = *since;
        const double held_ms = std::chrono::duration<double, std::milli>(Clock::now() - it->second.created).count();
        if (held_ms > 1.0) {
          spdlog::debug("request {}: the {} writer matched {}'s reader {:.1f} ms after its first answer was queued",
                        r.request_id, is_status ? "status" : "solution", r.requester, held_ms);
        }
      }
    }
    bool wrote = false, gated = false;
    std::vector<ReplyRoute> unmatched;
    const Clock::time_point now = Clock::now();
    // One message per request and pass: requests take turns, whatever their number of answers.
    for (auto it = boxes_.begin(); it != boxes_.end() && !stopping_;) {
      Box& b = it->second;
      if (b.messages.empty()) {
        ++it;
        continue;
      }
      const bool is_status = std::holds_alternative<wire::PlanStatus>(b.messages.front());
      if (!gate_open_locked(b, is_status, now, unmatched)) {
        if (!is_status && now - b.created >= options_.match_timeout) {
          b.messages.pop_front();  // no solution reader of the requester: this solution cannot arrive
          --b.pending_solutions;
          --queued_;
          ++b.dropped;
          ++solutions_dropped_;
          continue;
        }
        gated = true;
        ++it;
        continue;
      }
      if (!is_status && !take_solution_token_locked(b.route, now)) {
        gated = true;  // paced: looked at again in a few milliseconds
        ++it;
        continue;
      }
      Message message = std::move(b.messages.front());
      b.messages.pop_front();
      --queued_;
      const ReplyRoute route = b.route;
      // Bounded by the participants live at once (forget() on leaving); a flood of short-lived
      // participants only costs them the settle again.
      if (answered_.size() >= 4096) answered_.clear();
      answered_.insert(route.participant);
      auto next = std::next(it);
      if (is_status) {
        auto& status = std::get<wire::PlanStatus>(message);
        if (is_terminal(status.status())) {
          status.statistics().solutions_dropped(b.dropped);
          if (b.messages.empty()) {
            if (--per_account_[route.account] == 0) per_account_.erase(route.account);
            boxes_.erase(it);
          }
        }
      } else {
        --b.pending_solutions;
      }
      lock.unlock();
      bool ok = false;
      try {
        ok = is_status ? writers_.write_status(route, std::get<wire::PlanStatus>(message))
                       : writers_.write_solution(route, std::get<wire::PlanSolution>(message));
      } catch (const std::exception& e) {
        spdlog::error("request {}: writing an answer failed: {}", route.request_id, e.what());
      }
      if (!ok) spdlog::error("request {}: {} could not be written", route.request_id, is_status ? "a status" : "a solution");
      lock.lock();
      if (!ok) ++answers_dropped_;
      wrote = true;
      it = next;
    }
    std::map<std::string, uint64_t> overflow;
    overflow.swap(overflow_);
    if (!unmatched.empty() || (!overflow.empty() && on_overflow_)) {
      lock.unlock();
      for (const auto& route : unmatched) on_unmatched_(route);
      if (on_overflow_) {
        for (const auto& [identity, n] : overflow) on_overflow_(identity, n);
      }
      lock.lock();
    }
    if (queued_ == 0) {
      drained_cv_.notify_all();
      // Buckets of writers without waiting answers are full again soon: forget them.
      if (buckets_.size() > 64) buckets_.clear();
    }
    if (!wrote && tasks_.empty()) {
      // Gated answers are looked at again soon: matches are also reported through wake().
      cv_.wait_for(lock, gated ? std::chrono::milliseconds(5) : std::chrono::milliseconds(500),
                   [&] { return stopping_ || work_; });
      work_ = false;
    }
  }
}

}  // namespace bigha::service
