#pragma once
// What the soak knows about every request it sent, filled from the monitor's samples.
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bigha/core/planner.hpp"
#include "bigha/wire/bigha.h"
#include "soak_options.hpp"

namespace bigha::soak {

// What the soak knows about every request it sent.
struct Track {
  std::string client;
  Clock::time_point sent;
  bool invalid = false;
  wire::ErrorCode expected_code = wire::ERROR_NONE;  // invalid requests: the code the validator must give
  std::string kind;                                  // invalid requests: which check
  int terminal_count = 0;
  wire::StatusKind terminal = wire::ACCEPTED;
  wire::ErrorCode code = wire::ERROR_NONE;
  std::string message;
  uint32_t final_solutions = 0;
  uint64_t expansions = 0;
  double accepted_ms = -1, first_solution_ms = -1;
  std::vector<uint32_t> solution_sequences;
  bool status_after_terminal = false;
  bool client_timed_out = false;
  PlanProblem problem;  // what was asked: the validator checks every solution against it
};

class Tracker {
 public:
  void sent(const std::string& id, Track t) {
    std::lock_guard lock(mutex_);
    tracks_[id] = std::move(t);
  }
  void unsent(const std::string& id) {
    std::lock_guard lock(mutex_);
    tracks_.erase(id);
  }
  void on_status(const wire::PlanStatus& s, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    Track* found = track_of_locked(s.request_id().to_string());
    if (found == nullptr) return;
    Track& t = *found;
    const bool terminal = s.status() != wire::ACCEPTED && s.status() != wire::EXECUTING;
    if (t.terminal_count > 0) t.status_after_terminal = true;
    if (s.status() == wire::ACCEPTED && t.accepted_ms < 0) t.accepted_ms = ms_between(t.sent, now);
    if (terminal) {
      if (++t.terminal_count == 1) {
        t.terminal = s.status();
        t.code = s.error_code();
        t.message = s.message();
        t.final_solutions = s.statistics().solutions();
        t.expansions = s.statistics().expansions_forward() + s.statistics().expansions_backward();
        if (s.status() == wire::REJECTED && t.accepted_ms < 0) t.accepted_ms = ms_between(t.sent, now);
      }
    }
  }
  void on_solution(const wire::PlanSolution& s, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    Track* found = track_of_locked(s.request_id().to_string());
    if (found == nullptr) return;
    Track& t = *found;
    if (t.first_solution_ms < 0) t.first_solution_ms = ms_between(t.sent, now);
    t.solution_sequences.push_back(s.sequence_number());
  }
  void client_timed_out(const std::string& id) {
    std::lock_guard lock(mutex_);
    auto it = tracks_.find(id);
    if (it != tracks_.end()) it->second.client_timed_out = true;
  }
  std::optional<PlanProblem> problem_of(const std::string& id) const {
    std::lock_guard lock(mutex_);
    const auto it = tracks_.find(id);
    if (it == tracks_.end()) return std::nullopt;
    return it->second.problem;
  }
  std::size_t pending() const {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const auto& [id, t] : tracks_) n += t.terminal_count == 0;
    return n;
  }
  std::map<std::string, Track> snapshot() const {
    std::lock_guard lock(mutex_);
    return tracks_;
  }
  uint64_t unknown() const {
    std::lock_guard lock(mutex_);
    return unknown_;
  }

 private:
  // The track of request `id`; null, counted as unknown, when the soak never sent it.
  Track* track_of_locked(const std::string& id) {
    auto it = tracks_.find(id);
    if (it != tracks_.end()) return &it->second;
    ++unknown_;
    return nullptr;
  }

  mutable std::mutex mutex_;
  std::map<std::string, Track> tracks_;
  uint64_t unknown_ = 0;
};

}  // namespace bigha::soak
