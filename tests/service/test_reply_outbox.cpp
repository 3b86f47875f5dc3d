// The reply outbox without DDS: a writer double that records when each answer was written and
// reports its readers matched (or not) as the test says.
#include "reply_outbox.hpp"

#include <gtest/gtest.h>

#include <atomic>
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
  // before it is written), or at a 2 s timeout.
  std::vector<Written> written(std::size_t n) const {
    for (int i = 0; i < 400 && written().size() < n; ++i) std::this_thread::sleep_for(5ms);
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

TEST(ReplyOutbox, TheFirstAnswersToAParticipantSettleLaterOnesDoNot) {
  RecordingWriters writers;
  ReplyOutbox::Options options;
  options.first_contact_settle = 150ms;
  ReplyOutbox outbox(writers, options, [](const ReplyRoute&) {});
  const auto sent = Clock::now();
  outbox.status(route("a", 1), status(wire::ACCEPTED));
  outbox.solution(route("a", 1), wire::PlanSolution{});
  outbox.status(route("a", 1), status(wire::SUCCEEDED));
  std::vector<RecordingWriters::Written> w = writers.written(3);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].status, wire::ACCEPTED);
  EXPECT_GE(w[0].at - sent, 150ms) << "a new participant's first answer waits for the settle";
  EXPECT_TRUE(w[1].solution);
  EXPECT_EQ(w[2].status, wire::SUCCEEDED);

  // The same participant's next request: at once.
  const auto again = Clock::now();
  outbox.status(route("b", 1), status(wire::ACCEPTED));
  w = writers.written(4);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_LT(w[3].at - again, 100ms) << "a participant already answered does not settle again";

  // Once it is gone, its next first contact settles again.
  outbox.forget(route("c", 1).participant);
  const auto after_gone = Clock::now();
  outbox.status(route("c", 1), status(wire::ACCEPTED));
  w = writers.written(5);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_GE(w[4].at - after_gone, 150ms);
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
  std::this_thread::sleep_for(150ms);
  EXPECT_TRUE(writers.written().empty()) << "nothing is written before a reader of the requester matched";
  ASSERT_TRUE(outbox.drain(2s));
  const std::vector<RecordingWriters::Written> w = writers.written(1);
  ASSERT_EQ(w.size(), 1u) << "the status goes out at the timeout, the solution that cannot arrive is dropped";
  EXPECT_GE(w[0].at - sent, 300ms);
  EXPECT_EQ(unmatched.load(), 1);
  EXPECT_EQ(outbox.solutions_dropped(), 1u);
}

}  // namespace
