#pragma once
// What a PlanHandle shares with the Client: one request's answers as they arrive, and the time-outs
// judged by whoever waits on it.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "bigha/client/client.hpp"
#include "bigha/wire/identity.hpp"
#include "daemon_directory.hpp"

namespace bigha {

struct PlanHandle::State {
  using Clock = std::chrono::steady_clock;
  std::string request_id;
  std::string daemon;
  wire::GuidPrefix daemon_participant;  // answers from any other participant are ignored
  std::function<void(const Solution&)> on_solution;
  std::function<void(const StatusUpdate&)> on_status;
  std::function<void(const PathValidity&)> on_validity;
  static constexpr std::size_t kMaxValidities = 1024;
  std::deque<PathValidity> validities;  // a watched request's, the last kMaxValidities (under mutex)
  std::size_t validities_total = 0;     // received in all
  Clock::time_point sent;
  Clock::duration answer_timeout{};
  // ClientOptions::resend_after_s: writes the request again (outside the lock; the Client's writer).
  std::function<void()> resend;
  Clock::duration resend_after{};  // zero: never
  Clock::time_point next_resend;

  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  PlanOutcome outcome;
  bool answered = false;
  bool terminal = false;
  bool done = false;
  Clock::time_point terminal_at;
  std::function<void()> on_done;  // lets the Client forget the request
  std::shared_ptr<const client_detail::DaemonDirectory> daemons;

  void end_locked(RequestStatus status, std::string message);
  // Solutions and statuses travel on different topics, so the terminal status may overtake the last
  // solutions; it says how many were sent, and the handle completes once they all arrived (or 2 s on).
  void maybe_complete_locked();
  void check_timeouts_locked();
  // True (and the next resend scheduled, twice as far) when the request should be written again.
  bool take_resend_due_locked();
};

}  // namespace bigha
