// Cancel and replace take effect at once, and no solution follows a terminal status.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <mutex>

#include "daemon_process.hpp"
#include "fault_support.hpp"

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

namespace {

// A walled-in goal (map "walled", published in SetUpTestSuite): runs to its deadline, however fast
// the planner is.
PlanRequest slow_request() { return unreachable_request("walled", 30000); }

}  // namespace

class CancelReplace : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Two clients of this one process stand for two processes: its limits as wide as the capacity.
    daemon_ = new DaemonProcess(test_config("cancel", 2, 4, false, "default", one_process_many_clients_limits(2, 4)));
    client_ = new Client(test_client_options());
    ASSERT_TRUE(wait_for_daemon(*client_, "cancel", 30));
    client_->publish_map("walled", walled_city_map(), 1);
    ASSERT_TRUE(client_->wait_for_map_version("walled", 1, 20));
  }
  static void TearDownTestSuite() {
    delete client_;
    EXPECT_EQ(daemon_->terminate(), 0);
    delete daemon_;
  }
  static DaemonProcess* daemon_;
  static Client* client_;
};
DaemonProcess* CancelReplace::daemon_ = nullptr;
Client* CancelReplace::client_ = nullptr;

TEST_F(CancelReplace, CancelEndsARunningRequestAtOnce) {
  std::atomic<bool> executing{false};
  std::atomic<int64_t> terminal_at_ns{0};
  PlanHandle h = client_->plan(slow_request(), {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kExecuting) executing = true;
    if (is_terminal(u.status)) terminal_at_ns = Clock::now().time_since_epoch().count();
  });
  for (int i = 0; i < 500 && !executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(executing.load());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto sent = Clock::now();
  client_->cancel(h.request_id());
  const PlanOutcome* outcome = h.wait_for(std::chrono::seconds(5));
  ASSERT_NE(outcome, nullptr);
  EXPECT_EQ(outcome->final_status.status, RequestStatus::kCanceled) << outcome->final_status.message;
  const auto round_trip = Clock::time_point(Clock::duration(terminal_at_ns.load())) - sent;
  std::printf("FIGURE cancel -> CANCELED round trip: %.1f ms\n",
              std::chrono::duration<double, std::milli>(round_trip).count());
  // The daemon acts within 10 ms, but the round trip is two DDS hops on a loaded (or sanitized)
  // machine, and a lost sample is repaired only after a 100 ms heartbeat. 3 s allows for that and is
  // still a tenth of the request's own 30 s: a cancel that is not acted on (the request would run to
  // its deadline) fails the wait and the status above, and one acted on only late fails here.
  EXPECT_LT(round_trip, std::chrono::seconds(3));
  EXPECT_EQ(outcome->solutions_after_terminal, 0u);
  EXPECT_EQ(outcome->solutions.size() + outcome->final_status.solutions_dropped, outcome->final_status.solutions);
}

TEST_F(CancelReplace, CancelOfAQueuedRequest) {
  // Two slots: fill them, queue a third, cancel it before it runs.
  PlanHandle a = client_->plan(slow_request());
  PlanHandle b = client_->plan(slow_request());
  std::atomic<int> executing{0};
  PlanHandle c = client_->plan(slow_request(), {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kExecuting) ++executing;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  client_->cancel(c.request_id());
  const PlanOutcome* outcome = c.wait_for(std::chrono::seconds(5));
  ASSERT_NE(outcome, nullptr);
  EXPECT_EQ(outcome->final_status.status, RequestStatus::kCanceled);
  EXPECT_EQ(executing.load(), 0);
  client_->cancel(a.request_id());
  client_->cancel(b.request_id());
  EXPECT_EQ(a.wait().final_status.status, RequestStatus::kCanceled);
  EXPECT_EQ(b.wait().final_status.status, RequestStatus::kCanceled);
}

TEST_F(CancelReplace, ReplaceStopsThePreviousRequestAndTakesItsSlot) {
  std::atomic<bool> executing{false};
  PlanHandle old_handle = client_->plan(slow_request(), {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kExecuting) executing = true;
  });
  for (int i = 0; i < 500 && !executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(executing.load());
  PlanRequest next = city_request();
  next.replaces = old_handle.request_id();
  PlanHandle new_handle = client_->plan(next);
  const PlanOutcome* old_outcome = old_handle.wait_for(std::chrono::seconds(5));
  ASSERT_NE(old_outcome, nullptr);
  EXPECT_EQ(old_outcome->final_status.status, RequestStatus::kCanceled);
  EXPECT_NE(old_outcome->final_status.message.find(new_handle.request_id()), std::string::npos)
      << old_outcome->final_status.message;
  EXPECT_EQ(old_outcome->solutions_after_terminal, 0u);
  const PlanOutcome* new_outcome = new_handle.wait_for(std::chrono::seconds(30));
  ASSERT_NE(new_outcome, nullptr);
  EXPECT_EQ(new_outcome->final_status.status, RequestStatus::kSucceeded) << new_outcome->final_status.message;
  EXPECT_GE(new_outcome->solutions.size(), 1u);
}

TEST_F(CancelReplace, ReplacingAnotherClientsRequestDoesNotStopIt) {
  Client other(test_client_options());
  ASSERT_TRUE(wait_for_daemon(other, "cancel", 30));
  PlanHandle theirs = other.plan(slow_request());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  PlanRequest mine = city_request();
  mine.replaces = theirs.request_id();
  const PlanOutcome& outcome = client_->plan(mine).wait();
  EXPECT_EQ(outcome.final_status.status, RequestStatus::kSucceeded) << outcome.final_status.message;
  EXPECT_EQ(theirs.wait_for(std::chrono::milliseconds(10)), nullptr) << "the other client's request must still run";
  other.cancel(theirs.request_id());
  EXPECT_EQ(theirs.wait().final_status.status, RequestStatus::kCanceled);
}

// Issue 24: a request that replaces one with warm_start begins from the replaced request's newest
// solution, also after that request ended: solution 0 is that path (kPrevious) at its cost before
// any expansion, and the plan never ends above it. Without warm_start, or replacing a request of
// which nothing is kept, it plans from scratch.
TEST_F(CancelReplace, AWarmStartReplacementBeginsFromTheReplacedRequestsPath) {
  PlanRequest first = city_request();
  first.options.planner = PlannerKind::kBidirectional;
  first.options.schedule = Schedule::kLockstep;
  first.options.max_expansions_per_direction = 20000;  // enough for a good path in a second
  const PlanOutcome a = client_->plan(first).wait();
  ASSERT_EQ(a.final_status.status, RequestStatus::kSucceeded) << a.final_status.message;
  const std::optional<Solution> best = a.best();
  ASSERT_TRUE(best.has_value());

  PlanRequest warm = first;
  warm.request_id.clear();
  warm.replaces = a.final_status.request_id;
  warm.warm_start = true;
  const PlanOutcome b = client_->plan(warm).wait();
  ASSERT_EQ(b.final_status.status, RequestStatus::kSucceeded) << b.final_status.message;
  ASSERT_FALSE(b.solutions.empty());
  EXPECT_EQ(b.solutions[0].source, SolutionSource::kPrevious);
  EXPECT_NEAR(b.solutions[0].cost, best->cost, 1e-6 * best->cost);
  EXPECT_EQ(b.solutions[0].expansions_forward + b.solutions[0].expansions_backward, 0u);
  EXPECT_LE(b.final_status.best_cost, best->cost + 1e-9);
  for (std::size_t i = 1; i < b.solutions.size(); ++i) EXPECT_NE(b.solutions[i].source, SolutionSource::kPrevious);

  PlanRequest cold = first;
  cold.request_id.clear();
  cold.replaces = b.final_status.request_id;  // warm_start left false
  const PlanOutcome c = client_->plan(cold).wait();
  ASSERT_FALSE(c.solutions.empty());
  EXPECT_NE(c.solutions[0].source, SolutionSource::kPrevious);

  PlanRequest unknown = warm;
  unknown.request_id.clear();
  unknown.replaces = "never-sent";
  const PlanOutcome d = client_->plan(unknown).wait();
  ASSERT_FALSE(d.solutions.empty());
  EXPECT_NE(d.solutions[0].source, SolutionSource::kPrevious);
  std::printf("FIGURE warm start through the daemon: solution 0 cost %.3f (the replaced request's best %.3f), final %.3f\n",
              b.solutions[0].cost, best->cost, b.final_status.best_cost);
}
