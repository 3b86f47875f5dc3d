// The reply outbox without DDS: a writer double that records when each answer was written and
// reports its readers matched (or not) as the test says.
#include "reply_outbox.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace bigha;
using namespace bigha::service;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class RecordingWriters : public ReplyWriters {
 public:
  std::atomic<bool> matched{true};
  bool status_matched(const ReplyRoute&) override { return matched; }
  bool solution_matched(const ReplyRoute&) override { return matched; }
  bool write_status(const ReplyRoute& route, wire::PlanStatus& s) override {
    std::lock_guard lock(mutex_);
    written_.push_back({route.request_id, s.status(), Clock::now()});
    return true;
  }
  bool write_solution(const ReplyRoute& route, wire::PlanSolution&) override {
    std::lock_guard lock(mutex_);
    written_.push_back({route.request_id, wire::EXECUTING, Clock::now(), true});
    return true;
  }
  struct Written {
    std::string request_id;
    wire::StatusKind status;
    Clock::time_point at;
    bool solution = false;
  };
  std::vector<Written> written() const {
    std::lock_guard lock(mutex_);
    return written_;
  }
  // What was written once `n` answers were (drain() returns when the last left the queue, a moment
  // before it is written), or at a 20 s timeout: several times the longest wait the tests set up (a
  // 2 s settle), so that only an outbox that never writes reaches it, however loaded the machine.
  std::vector<Written> written(std::size_t n) const {
    const auto until = Clock::now() + 20s;
    while (written().size() < n && Clock::now() < until) std::this_thread::sleep_for(5ms);
    return written();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Written> written_;
};

ReplyRoute route(const std::string& id, uint8_t participant) {
  ReplyRoute r;
  r.request_id = id;
  r.identity = "guid:p" + std::to_string(participant);
  r.participant.value[0] = participant;
  return r;
}

wire::PlanStatus status(wire::StatusKind kind) {
  wire::PlanStatus s;
  s.status(kind);
  return s;
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

TEST(ReplyOutbox, TheFirstAnswersToAParticipantSettleLaterOnesDoNot) {
  RecordingWriters writers;
  ReplyOutbox::Options options;
  // A settle long against any stall of a loaded (or sanitized) machine: "settled" is a lower bound
  // that oversleeping cannot break, and "did not settle" is then "written before the settle was
  // over", which an outbox that settles again cannot be. The match timeout stays above it, or the
  // statuses would leave at the timeout instead.
  options.first_contact_settle = 2s;
  options.match_timeout = 20s;
  ReplyOutbox outbox(writers, options, [](const ReplyRoute&) {});
  const auto sent = Clock::now();
  outbox.status(route("a", 1), status(wire::ACCEPTED));
  outbox.solution(route("a", 1), wire::PlanSolution{});
  outbox.status(route("a", 1), status(wire::SUCCEEDED));
  std::vector<RecordingWriters::Written> w = writers.written(3);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].status, wire::ACCEPTED);
  EXPECT_GE(w[0].at - sent, options.first_contact_settle) << "a new participant's first answer waits for the settle";
  EXPECT_TRUE(w[1].solution);
  EXPECT_EQ(w[2].status, wire::SUCCEEDED);

  // The same participant's next request: at once.
  const auto again = Clock::now();
  outbox.status(route("b", 1), status(wire::ACCEPTED));
  w = writers.written(4);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_LT(w[3].at - again, options.first_contact_settle) << "a participant already answered does not settle again";

  // Once it is gone, its next first contact settles again.
  outbox.forget(route("c", 1).participant);
  const auto after_gone = Clock::now();
  outbox.status(route("c", 1), status(wire::ACCEPTED));
  w = writers.written(5);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_GE(w[4].at - after_gone, options.first_contact_settle);
  std::printf("FIGURE outbox: first contact written %.1f ms after it was queued, the next request %.1f ms, after "
              "forget %.1f ms (settle %.0f ms)\n",
              ms(w[0].at - sent), ms(w[3].at - again), ms(w[4].at - after_gone), ms(options.first_contact_settle));
}

TEST(ReplyOutbox, UnmatchedAnswersWaitThenTheDaemonIsTold) {
  RecordingWriters writers;
  writers.matched = false;
  ReplyOutbox::Options options;
  options.match_timeout = 300ms;
  options.first_contact_settle = 10ms;
  std::atomic<int> unmatched{0};
  ReplyOutbox outbox(writers, options, [&](const ReplyRoute& r) { unmatched += r.request_id == "x" ? 1 : 0; });
  const auto sent = Clock::now();
  outbox.status(route("x", 2), status(wire::ACCEPTED));
  outbox.solution(route("x", 2), wire::PlanSolution{});
  // 10 s: only an outbox that never gives up on the match reaches it, not a slow one.
  ASSERT_TRUE(outbox.drain(10s));
  const std::vector<RecordingWriters::Written> w = writers.written(1);
  // "Nothing before the timeout" from the writes' own time stamps, not from a look after a sleep
  // (a sleep that overran the timeout would see the status and fail a correct outbox).
  for (const auto& x : w) {
    EXPECT_GE(x.at - sent, options.match_timeout) << "nothing is written before a reader of the requester matched";
  }
  ASSERT_EQ(w.size(), 1u) << "the status goes out at the timeout, the solution that cannot arrive is dropped";
  EXPECT_EQ(w[0].status, wire::ACCEPTED);
  EXPECT_FALSE(w[0].solution);
  std::printf("FIGURE outbox: unmatched status written %.1f ms after it was queued (match timeout %.0f ms)\n",
              ms(w[0].at - sent), ms(options.match_timeout));
  EXPECT_EQ(unmatched.load(), 1);
  EXPECT_EQ(outbox.solutions_dropped(), 1u);
}

}  // namespace
