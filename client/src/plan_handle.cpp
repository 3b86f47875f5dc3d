#include <algorithm>
#include <cstdio>

#include "plan_state.hpp"

namespace bigha {

using Clock = std::chrono::steady_clock;

void PlanHandle::State::end_locked(RequestStatus status, std::string message) {
  outcome.final_status.request_id = request_id;
  outcome.final_status.daemon = daemon;
  outcome.final_status.status = status;
  outcome.final_status.code = ErrorCode::kInternal;
  outcome.final_status.message = std::move(message);
  outcome.statuses.push_back(status);
  terminal = true;
  terminal_at = Clock::now();
  done = true;
  cv.notify_all();
}

void PlanHandle::State::maybe_complete_locked() {
  if (done || !terminal) return;
  const uint32_t sent_solutions = outcome.final_status.solutions - std::min(outcome.final_status.solutions,
                                                                            outcome.final_status.solutions_dropped);
  const bool partial_in = !outcome.final_status.partial_sent || outcome.partial.has_value();
  if ((outcome.solutions.size() >= sent_solutions && partial_in) || Clock::now() - terminal_at > std::chrono::seconds(2)) {
    outcome.solutions_after_terminal = 0;
    for (const auto& s : outcome.solutions) {
      if (s.sequence >= outcome.final_status.solutions) ++outcome.solutions_after_terminal;
    }
    done = true;
    cv.notify_all();
  }
}

bool PlanHandle::State::take_resend_due_locked() {
  if (done || answered || !resend || resend_after <= Clock::duration::zero()) return false;
  const auto now = Clock::now();
  if (now < next_resend) return false;
  ++outcome.resends;
  next_resend = now + resend_after * (1 << std::min<uint32_t>(outcome.resends, 10));
  return true;
}

void PlanHandle::State::check_timeouts_locked() {
  if (done) return;
  if (!answered && Clock::now() - sent > answer_timeout) {
    end_locked(RequestStatus::kTimedOut, "daemon '" + daemon + "' did not answer request " + request_id + " within " +
                                             std::to_string(std::chrono::duration<double>(answer_timeout).count()) +
                                             " s; is bighad running on this DDS domain and pool?");
    return;
  }
  if (answered && !terminal && daemons) {
    if (const double silent = daemons->silent_for(daemon); silent > 0) {
      char seconds_text[32];
      std::snprintf(seconds_text, sizeof(seconds_text), "%.1f", silent);
      end_locked(RequestStatus::kTimedOut, "daemon '" + daemon + "' fell silent (no status for " + seconds_text +
                                               " s) while request " + request_id + " was running; it may have crashed: resend the request");
      return;
    }
  }
  maybe_complete_locked();
}

const std::string& PlanHandle::request_id() const {
  static const std::string empty;
  return state_ ? state_->request_id : empty;
}

bool PlanHandle::done() const {
  if (!state_) return true;
  std::lock_guard lock(state_->mutex);
  state_->check_timeouts_locked();
  return state_->done;
}

const PlanOutcome* PlanHandle::wait_for(std::chrono::milliseconds timeout) const {
  if (!state_) throw ClientError("wait on an empty PlanHandle");
  const auto until = Clock::now() + timeout;
  std::unique_lock lock(state_->mutex);
  while (true) {
    state_->check_timeouts_locked();
    if (state_->done) break;
    if (state_->take_resend_due_locked()) {
      const std::function<void()> resend = state_->resend;
      lock.unlock();
      resend();
      lock.lock();
      continue;
    }
    if (Clock::now() >= until) return nullptr;
    state_->cv.wait_until(lock, std::min(until, Clock::now() + std::chrono::milliseconds(50)));
  }
  std::function<void()> on_done = std::move(state_->on_done);
  state_->on_done = nullptr;
  lock.unlock();
  if (on_done) on_done();
  return &state_->outcome;
}

std::vector<PathValidity> PlanHandle::validities() const {
  if (!state_) return {};
  std::lock_guard lock(state_->mutex);
  return {state_->validities.begin(), state_->validities.end()};
}

std::size_t PlanHandle::wait_validities(std::size_t seen, std::chrono::milliseconds timeout) const {
  if (!state_) return 0;
  std::unique_lock lock(state_->mutex);
  state_->cv.wait_for(lock, timeout, [&] { return state_->validities_total > seen; });
  return state_->validities_total;
}

const PlanOutcome& PlanHandle::wait() const& { return *wait_for(std::chrono::hours(24 * 365)); }
PlanOutcome PlanHandle::wait() const&& { return *wait_for(std::chrono::hours(24 * 365)); }

}  // namespace bigha
