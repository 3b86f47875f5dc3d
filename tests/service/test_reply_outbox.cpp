// The reply outbox without DDS: a writer double that records when each answer was written and
// reports its readers matched (or not) as the test says.
#include "reply_outbox.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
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
  // Participant p's readers matched at `since` (default: an hour ago), or not at all.
  void match(uint8_t participant, Clock::time_point since) {
    std::lock_guard lock(mutex_);
    since_[participant] = since;
  }
  void unmatch(uint8_t participant) {
    std::lock_guard lock(mutex_);
    since_[participant] = std::nullopt;
  }
  std::optional<Clock::time_point> status_matched(const ReplyRoute& r) override { return since(r); }
  std::optional<Clock::time_point> solution_matched(const ReplyRoute& r) override { return since(r); }
  bool write_status(const ReplyRoute& route, wire::PlanStatus& s) override {
    std::lock_guard lock(mutex_);
    written_.push_back({route.request_id, s.status(), Clock::now()});
    return true;
  }
  bool write_solution(const ReplyRoute& route, wire::PlanSolution& s) override {
    std::lock_guard lock(mutex_);
    written_.push_back({route.request_id, wire::EXECUTING, Clock::now(), true, s.sequence_number()});
    return true;
  }
  struct Written {
    std::string request_id;
    wire::StatusKind status;
    Clock::time_point at;
    bool solution = false;
    uint32_t sequence_number = 0;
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
  std::optional<Clock::time_point> since(const ReplyRoute& r) {
    std::lock_guard lock(mutex_);
    auto it = since_.find(r.participant.value[0]);
    return it == since_.end() ? std::optional<Clock::time_point>(Clock::now() - 1h) : it->second;
  }
  mutable std::mutex mutex_;
  std::vector<Written> written_;
  std::map<uint8_t, std::optional<Clock::time_point>> since_;
};

ReplyRoute route(const std::string& id, uint8_t participant) {
  ReplyRoute r;
  r.request_id = id;
  r.identity = "guid:p" + std::to_string(participant);
  r.account = r.identity;
  r.participant.value[0] = participant;
  return r;
}

wire::PlanStatus status(wire::StatusKind kind) {
  wire::PlanStatus s;
  s.status(kind);
  return s;
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

wire::PlanSolution solution(uint32_t sequence_number) {
  wire::PlanSolution s;
  s.sequence_number(sequence_number);
  return s;
}

TEST(ReplyOutbox, FirstAnswersSettleUnlessTheRequesterDeclaresReadersFirst) {
  RecordingWriters writers;
  ReplyOutbox::Options options;
  // A settle long against any stall of a loaded (or sanitized) machine: "settled" is a lower bound
  // that oversleeping cannot break, and "did not settle" is then "written before the settle was
  // over", which an outbox that settles again cannot be. The match timeout stays above it, or the
  // statuses would leave at the timeout instead.
  options.first_contact_settle = 2s;
  options.match_timeout = 20s;
  ReplyOutbox outbox(writers, options, [](const ReplyRoute&) {});
  // Participant 1's readers matched just now: its answers wait for the settle, from the match.
  const auto matched = Clock::now();
  writers.match(1, matched);
  outbox.status(route("a", 1), status(wire::ACCEPTED));
  outbox.solution(route("a", 1), solution(0));
  outbox.status(route("a", 1), status(wire::SUCCEEDED));
  std::vector<RecordingWriters::Written> w = writers.written(3);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].status, wire::ACCEPTED);
  EXPECT_GE(w[0].at - matched, options.first_contact_settle) << "a reader matched just now: its first answer settles";
  EXPECT_TRUE(w[1].solution);
  EXPECT_EQ(w[2].status, wire::SUCCEEDED);

  // The same participant's next request: at once (it was answered already).
  const auto again = Clock::now();
  outbox.status(route("b", 1), status(wire::ACCEPTED));
  w = writers.written(4);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_LT(w[3].at - again, options.first_contact_settle) << "a participant already answered does not settle again";

  // A participant whose readers matched long before its first request, without declaring it: the
  // settle runs from the request's arrival (the reader's side of the handshake is unknown).
  const auto first = Clock::now();
  outbox.status(route("c", 2), status(wire::ACCEPTED));
  outbox.solution(route("c", 2), solution(0));
  w = writers.written(6);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_GE(w[5].at - first, options.first_contact_settle) << "an undeclared first contact settles from its arrival";
  // Once gone, its next first contact settles again.
  outbox.forget(route("c", 2).participant);
  // A requester that declared it sends only after its readers matched (bigha's client): no settle,
  // even for a reader matched just now.
  writers.match(5, Clock::now());
  ReplyRoute declared = route("d", 5);
  declared.readers_first = true;
  const auto fresh = Clock::now();
  outbox.status(declared, status(wire::ACCEPTED));
  outbox.solution(declared, solution(0));
  w = writers.written(8);
  ASSERT_EQ(w.size(), 8u);
  EXPECT_LT(w[7].at - fresh, options.first_contact_settle) << "readers first: solution 0 leaves at once";
  std::printf("FIGURE outbox: a reader matched just now: first answer %.1f ms after the match; the next request "
              "%.1f ms; a participant matched earlier, undeclared: solution 0 %.1f ms after it was queued; readers first, "
              "matched just now: %.1f ms (settle %.0f ms)\n",
              ms(w[0].at - matched), ms(w[3].at - again), ms(w[5].at - first), ms(w[7].at - fresh),
              ms(options.first_contact_settle));
}

TEST(ReplyOutbox, UnderBackPressureSolutionZeroAndTheNewestStay) {
  RecordingWriters writers;
  writers.unmatch(3);  // back-pressure: the requester's readers have not matched yet
  ReplyOutbox::Options options;
  options.first_contact_settle = 0ms;
  options.match_timeout = 20s;
  ReplyOutbox outbox(writers, options, [](const ReplyRoute&) {});
  outbox.status(route("s", 3), status(wire::ACCEPTED));
  for (uint32_t k = 0; k < 10; ++k) outbox.solution(route("s", 3), solution(k));
  outbox.status(route("s", 3), status(wire::SUCCEEDED));
  writers.match(3, Clock::now() - 1h);
  outbox.wake();
  const std::vector<RecordingWriters::Written> w = writers.written(2 + options.max_pending_solutions);
  std::vector<uint32_t> kept;
  for (const auto& x : w) {
    if (x.solution) kept.push_back(x.sequence_number);
  }
  const std::vector<uint32_t> expected = {0, 7, 8, 9};  // 4 waiting at most: 0, then the newest
  EXPECT_EQ(kept, expected);
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w.back().status, wire::SUCCEEDED);
  EXPECT_EQ(outbox.solutions_dropped(), 6u) << "coalesced intermediate solutions are counted";
}

TEST(ReplyOutbox, AFullOutboxCountsAndReportsWhatItCouldNotQueue) {
  RecordingWriters writers;
  writers.unmatch(4);
  ReplyOutbox::Options options;
  options.max_outboxes_per_account = 3;
  options.match_timeout = 20s;
  std::mutex mutex;
  std::map<std::string, uint64_t> reported;
  ReplyOutbox outbox(writers, options, [](const ReplyRoute&) {}, [&](const std::string& identity, uint64_t n) {
    std::lock_guard lock(mutex);
    reported[identity] += n;
  });
  for (int i = 0; i < 5; ++i) {
    std::string id = std::to_string(i);  // built in place: GCC 12's false -Wstringop-overflow on "q" + string
    id.insert(id.begin(), 'q');
    outbox.status(route(id, 4), status(wire::REJECTED));
  }
  EXPECT_EQ(outbox.outboxes(), 3u);
  EXPECT_EQ(outbox.answers_dropped(), 2u);
  // Reported from the writer thread's next pass (it wakes at least every 500 ms).
  const auto until = Clock::now() + 20s;
  while (Clock::now() < until) {
    {
      std::lock_guard lock(mutex);
      if (reported["guid:p4"] == 2) break;
    }
    std::this_thread::sleep_for(5ms);
  }
  std::lock_guard lock(mutex);
  EXPECT_EQ(reported["guid:p4"], 2u);
}

TEST(ReplyOutbox, UnmatchedAnswersWaitThenTheDaemonIsTold) {
  RecordingWriters writers;
  writers.unmatch(2);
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
