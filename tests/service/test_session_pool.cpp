// SessionPool scheduling without DDS: a plan function double that blocks until the test releases it,
// so which job runs when is under the test's control.
#include "session_pool.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "bigha/core/map_generator.hpp"

namespace {

// "<prefix><n>" (spelled out: GCC 12 warns falsely on "literal" + std::string at -O3).
std::string numbered(const char* prefix, int n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}

using namespace bigha;
using namespace bigha::service;
using namespace std::chrono_literals;

// Records the pool's events in order.
class RecordingSink : public SessionSink {
 public:
  void on_status(const StatusEvent& e) override {
    std::lock_guard lock(mutex_);
    events_.push_back(e);
    cv_.notify_all();
  }
  void on_solution(const ReplyRoute&, uint32_t, uint64_t, const PlanSolutionEvent&) override {}
  void on_partial(const ReplyRoute& route, uint32_t sequence, uint64_t, const PlanPartialPath&) override {
    std::lock_guard lock(mutex_);
    partials_.emplace_back(route.request_id, sequence);
  }
  std::vector<std::pair<std::string, uint32_t>> partials() const {
    std::lock_guard lock(mutex_);
    return partials_;
  }

  // The status events of one request.
  std::vector<StatusEvent> of(const std::string& request_id) const {
    std::lock_guard lock(mutex_);
    std::vector<StatusEvent> out;
    for (const auto& e : events_) {
      if (e.route.request_id == request_id) out.push_back(e);
    }
    return out;
  }
  // The request ids that reached EXECUTING, in order.
  std::vector<std::string> executing_order() const {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& e : events_) {
      if (e.status == wire::EXECUTING) out.push_back(e.route.request_id);
    }
    return out;
  }
  bool wait_for_executing(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      std::size_t k = 0;
      for (const auto& e : events_) k += e.status == wire::EXECUTING ? 1 : 0;
      return k >= n;
    });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<StatusEvent> events_;
  std::vector<std::pair<std::string, uint32_t>> partials_;  // request id, sequence
};

// Each plan call waits until release() lets one finish (or the stop flag is set).
class Gate {
 public:
  PlanFunction function() {
    return [this](const MapSnapshotPtr&, const PlanProblem&, const PlanOptions&,
                  const std::function<void(const PlanSolutionEvent&)>&, const std::atomic<bool>* stop) {
      std::unique_lock lock(mutex_);
      // The pool sets `stop` without notifying this gate: poll it.
      while (!cv_.wait_for(lock, 5ms, [&] { return releases_ > 0 || (stop && stop->load()); })) {
      }
      if (releases_ > 0) --releases_;
      PlanResult r;
      r.status = PlanStatus::kNoPathInBudget;
      return r;
    };
  }
  void release(int n = 1) {
    {
      std::lock_guard lock(mutex_);
      releases_ += n;
    }
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int releases_ = 0;
};

MapSnapshotPtr small_map() {
  static const MapSnapshotPtr map = MapSnapshot::build(generate_city_map(7, 400, 400, 0.1), "city", 1);
  return map;
}

PoolJob job(const std::string& id, const std::string& client, const std::string& replaces = "") {
  PoolJob j;
  j.route.request_id = id;
  j.route.identity = client;
  j.route.account = client;
  j.route.requester = "guid:" + client;
  j.replaces = replaces;
  j.request.map = small_map();
  j.received = std::chrono::steady_clock::now();
  return j;
}

bool rejected_over_capacity(const RecordingSink& sink, const std::string& id) {
  for (const auto& e : sink.of(id)) {
    if (e.status == wire::REJECTED && e.code == wire::OVER_CAPACITY) return true;
  }
  return false;
}

TEST(SessionPool, FreeSlotGoesToTheClientRunningFewest) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(1, 16, sink, gate.function());
  pool.submit(job("f0", "flood"));
  ASSERT_TRUE(sink.wait_for_executing(1, 5s));
  // The flooder queues three more, then a calm client one: the calm client's job runs next.
  pool.submit(job("f1", "flood"));
  pool.submit(job("f2", "flood"));
  pool.submit(job("f3", "flood"));
  pool.submit(job("c0", "calm"));
  gate.release();
  ASSERT_TRUE(sink.wait_for_executing(2, 5s));
  EXPECT_EQ(sink.executing_order()[1], "c0") << "FIFO would run f1 first";
  gate.release(4);
  ASSERT_TRUE(sink.wait_for_executing(5, 5s));
  const std::vector<std::string> expected = {"f0", "c0", "f1", "f2", "f3"};
  EXPECT_EQ(sink.executing_order(), expected) << "one client's own jobs keep their order";
  pool.shutdown("test over");
}

TEST(SessionPool, QueuedRequestsPerClientAreBounded) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(1, 16, sink, gate.function(), /*max_queued_per_client=*/2);
  pool.submit(job("r0", "a"));
  ASSERT_TRUE(sink.wait_for_executing(1, 5s));
  pool.submit(job("r1", "a"));
  pool.submit(job("r2", "a"));
  pool.submit(job("r3", "a"));  // a third waiting job of client a
  EXPECT_FALSE(rejected_over_capacity(sink, "r1"));
  EXPECT_FALSE(rejected_over_capacity(sink, "r2"));
  ASSERT_TRUE(rejected_over_capacity(sink, "r3"));
  EXPECT_NE(sink.of("r3").back().message.find("limits.max_queued_per_client"), std::string::npos)
      << sink.of("r3").back().message;
  // Another client still has room, and a replacement does not add a waiting job.
  pool.submit(job("b0", "b"));
  EXPECT_FALSE(rejected_over_capacity(sink, "b0"));
  pool.submit(job("r4", "a", /*replaces=*/"r2"));
  EXPECT_FALSE(rejected_over_capacity(sink, "r4"));
  ASSERT_FALSE(sink.of("r2").empty());
  EXPECT_EQ(sink.of("r2").back().status, wire::CANCELED);
  gate.release(10);
  pool.shutdown("test over");
}

TEST(SessionPool, OneClientCannotHoldEverySlot) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(2, 16, sink, gate.function(), /*max_queued_per_client=*/4, /*max_running_per_client=*/1);
  pool.submit(job("f0", "flood"));
  pool.submit(job("f1", "flood"));
  ASSERT_TRUE(sink.wait_for_executing(1, 5s));
  EXPECT_FALSE(sink.wait_for_executing(2, 200ms)) << "f1 must wait although a slot is free";
  pool.submit(job("c0", "calm"));
  ASSERT_TRUE(sink.wait_for_executing(2, 5s)) << "the free slot goes to another client at once";
  EXPECT_EQ(sink.executing_order()[1], "c0");
  gate.release(3);
  ASSERT_TRUE(sink.wait_for_executing(3, 5s)) << "f1 runs once f0 is done";
  pool.shutdown("test over");
}

// Eight participants ("identities") of one process ("account") share one account's limits and one
// turn of the round robin: another process's request finds the free slot and queue room at once.
TEST(SessionPool, ParticipantsOfOneProcessShareItsLimits) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(2, 16, sink, gate.function(), /*max_queued_per_client=*/4, /*max_running_per_client=*/1);
  auto of_process = [](const std::string& id, int participant) {
    PoolJob j = job(id, numbered("guid:p", participant));
    j.route.account = "process:flood";
    return j;
  };
  // The first job runs before the others come (the queue limit counts jobs no worker has taken).
  pool.submit(of_process("f0", 0));
  ASSERT_TRUE(sink.wait_for_executing(1, 5s));
  int refused = 0;
  for (int p = 0; p < 8; ++p) {
    for (int i = p == 0 ? 1 : 0; i < 5; ++i) {
      const std::string id = numbered("f", p * 5 + i);
      pool.submit(of_process(id, p));
      refused += rejected_over_capacity(sink, id) ? 1 : 0;
    }
  }
  EXPECT_EQ(refused, 40 - 1 - 4) << "one running and four queued for the whole process, whatever its participants";
  EXPECT_FALSE(sink.wait_for_executing(2, 200ms)) << "the process may not take the second slot";
  PoolJob calm = job("c0", "guid:calm");
  calm.route.account = "process:calm";
  pool.submit(std::move(calm));
  EXPECT_FALSE(rejected_over_capacity(sink, "c0"));
  ASSERT_TRUE(sink.wait_for_executing(2, 5s)) << "the free slot goes to the other process at once";
  EXPECT_EQ(sink.executing_order()[1], "c0");
  gate.release(10);
  pool.shutdown("test over");
}

TEST(SessionPool, EveryRequestEndsOnceUnderShutdown) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(2, 4, sink, gate.function(), 2);
  std::vector<std::string> ids;
  for (int i = 0; i < 12; ++i) {
    ids.push_back(numbered("q", i));
    pool.submit(job(ids.back(), numbered("c", i % 3)));
  }
  pool.shutdown("test over");
  for (const auto& id : ids) {
    int terminal = 0;
    for (const auto& e : sink.of(id)) terminal += (e.status != wire::ACCEPTED && e.status != wire::EXECUTING) ? 1 : 0;
    EXPECT_EQ(terminal, 1) << id;
  }
}

bool wait_terminal(const RecordingSink& sink, const std::string& id) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& e : sink.of(id)) {
      if (e.status != wire::ACCEPTED && e.status != wire::EXECUTING) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// A plan without a solution that has a partial path (PlanOptions::partial_path): the sink gets it
// once, numbered after the (no) solutions, before a terminal status that says it was sent and is
// still ABORTED with NO_PATH_IN_BUDGET; a plan with a solution sends none, whatever it holds.
TEST(SessionPool, APartialPathGoesOutBeforeItsTerminalStatusAndIsNoSolution) {
  RecordingSink sink;
  const PlanFunction partial_only = [](const MapSnapshotPtr&, const PlanProblem&, const PlanOptions&,
                                       const std::function<void(const PlanSolutionEvent&)>& on_solution,
                                       const std::atomic<bool>*) {
    PlanResult r;
    r.status = PlanStatus::kNoPathInBudget;
    r.partial = PlanPartialPath{};
    r.partial->path = {{1, 1, 0}, {2, 1, 0}};
    r.partial->times_s = {0, 1};
    if (false) on_solution(PlanSolutionEvent{});
    return r;
  };
  {
    SessionPool pool(1, 4, sink, partial_only, 4);
    ASSERT_TRUE(pool.submit(job("p0", "c0")));
    ASSERT_TRUE(wait_terminal(sink, "p0"));
  }
  const auto events = sink.of("p0");
  ASSERT_FALSE(events.empty());
  const StatusEvent& last = events.back();
  EXPECT_EQ(last.status, wire::ABORTED);
  EXPECT_EQ(last.code, wire::NO_PATH_IN_BUDGET);
  EXPECT_EQ(last.solutions, 0u);
  EXPECT_TRUE(last.partial_sent);
  ASSERT_EQ(sink.partials().size(), 1u);
  EXPECT_EQ(sink.partials()[0], std::make_pair(std::string("p0"), 0u));

  RecordingSink solved_sink;
  const PlanFunction solved = [](const MapSnapshotPtr&, const PlanProblem&, const PlanOptions&,
                                 const std::function<void(const PlanSolutionEvent&)>& on_solution, const std::atomic<bool>*) {
    PlanResult r;
    PlanSolutionEvent e;
    e.cost = 3;
    on_solution(e);
    r.status = PlanStatus::kSolved;
    r.best = e;
    r.solutions = 1;
    r.partial = PlanPartialPath{};  // a planner bug would not leak out as a partial path
    return r;
  };
  {
    SessionPool pool(1, 4, solved_sink, solved, 4);
    ASSERT_TRUE(pool.submit(job("s0", "c0")));
    ASSERT_TRUE(wait_terminal(solved_sink, "s0"));
  }
  EXPECT_TRUE(solved_sink.partials().empty());
  ASSERT_FALSE(solved_sink.of("s0").empty());
  EXPECT_FALSE(solved_sink.of("s0").back().partial_sent);
  EXPECT_EQ(solved_sink.of("s0").back().status, wire::SUCCEEDED);
}

TEST(SessionPool, RequestsBelongToTheirIdentity) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(2, 16, sink, gate.function());
  // The same request id from two identities: two requests.
  ASSERT_TRUE(pool.submit(job("alice-0", "guid:mallory")));
  ASSERT_TRUE(pool.submit(job("alice-0", "guid:alice")));
  ASSERT_TRUE(sink.wait_for_executing(2, 5s));
  // Another identity can neither cancel nor replace it; its replacement runs as its own request.
  EXPECT_FALSE(pool.cancel("guid:mallory-2", "alice-0"));
  EXPECT_TRUE(pool.active_for_another("guid:mallory-2", "alice-0"));
  ASSERT_TRUE(pool.submit(job("take", "guid:mallory", /*replaces=*/"nothing-of-mine")));
  // A duplicate of an active id is ignored: no second status for that request.
  EXPECT_FALSE(pool.submit(job("alice-0", "guid:alice")));
  EXPECT_EQ(pool.stats().duplicates, 1u);
  std::size_t alice_statuses = 0;
  for (const auto& e : sink.of("alice-0")) alice_statuses += e.route.identity == "guid:alice" ? 1 : 0;
  EXPECT_EQ(alice_statuses, 2u) << "ACCEPTED and EXECUTING only";
  bool noted = false;
  for (const auto& e : sink.of("take")) noted |= e.message.find("replaces names no active request 'nothing-of-mine'") != std::string::npos;
  EXPECT_TRUE(noted) << "the ACCEPTED of a replacement of nothing says so";
  // Its owner cancels it.
  EXPECT_TRUE(pool.cancel("guid:alice", "alice-0"));
  for (const auto& e : sink.of("alice-0")) {
    if (e.route.identity == "guid:alice" && e.status == wire::CANCELED) return pool.shutdown("test over");
  }
  ADD_FAILURE() << "the owner's cancel did not end its request";
  pool.shutdown("test over");
}

TEST(SessionPool, ADeadParticipantsRequestsEnd) {
  RecordingSink sink;
  Gate gate;
  SessionPool pool(1, 16, sink, gate.function());
  PoolJob a = job("a", "subject:CN=planner"), b = job("b", "subject:CN=planner"), c = job("c", "subject:CN=planner");
  a.route.participant.value[0] = b.route.participant.value[0] = 1;  // two processes with one certificate
  c.route.participant.value[0] = 2;
  pool.submit(a);
  pool.submit(b);
  pool.submit(c);
  EXPECT_EQ(pool.active_from(a.route.participant), 2u);
  EXPECT_EQ(pool.cancel_from(a.route.participant, "its client is gone"), 2u);
  EXPECT_EQ(sink.of("a").back().status, wire::CANCELED);
  EXPECT_EQ(sink.of("b").back().status, wire::CANCELED);
  EXPECT_EQ(pool.active_from(c.route.participant), 1u) << "the other process of the same identity goes on";
  gate.release(3);
  pool.shutdown("test over");
}

}  // namespace
