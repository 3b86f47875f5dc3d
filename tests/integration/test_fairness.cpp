// Fairness under a flooding client (issues 7, 28): a client in another process sends plan requests as fast as it can while
// another replans at 10 Hz. The per-client rate limit and queue limit refuse most of the flood at
// the boundary (REJECTED, OVER_CAPACITY, naming the limit), the scheduler gives a free slot to the
// client running the fewest plans, and the normal client keeps its latency: none of its requests is
// refused and its median latency stays far from a starved one's (a bound on its latency alone).
#include <gtest/gtest.h>

#include "bigha/cli_support/stats.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

namespace {

struct Latencies {
  std::vector<double> ms;
  int not_succeeded = 0;
  std::string last_problem;
  double percentile(double p) const { return bigha::cli_support::percentile(ms, p); }
};

PlanRequest normal_request() {
  PlanRequest r = city_request();
  r.options.max_expansions_per_direction = 4000;
  return r;
}

// `n` requests at 10 Hz, each waited for; latency = request to terminal status.
Latencies replan_at_10_hz(Client& client, int n) {
  Latencies out;
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(100 * i));
    const auto sent = Clock::now();
    PlanHandle handle = client.plan(normal_request());
    const PlanOutcome& o = handle.wait();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
    const StatusUpdate& f = o.final_status;
    const bool ok = f.status == RequestStatus::kSucceeded ||
                    (f.status == RequestStatus::kAborted && f.code == ErrorCode::kNoPathInBudget);
    if (!ok) {
      ++out.not_succeeded;
      out.last_problem = std::string(to_string(f.status)) + " " + std::string(to_string(f.code)) + ": " + f.message;
    }
    out.ms.push_back(ms);
  }
  return out;
}

}  // namespace

TEST(Fairness, FloodingClientDoesNotStarveANormalOne) {
  DaemonProcess daemon(test_config("fair", 2, 16));
  ClientOptions normal_options = test_client_options();
  normal_options.client_id = "normal";
  Client normal(normal_options);
  ASSERT_TRUE(wait_for_daemon(normal, "fair", 30));

  constexpr int kRequests = 20;
  replan_at_10_hz(normal, 3);  // warm-up: models, caches, discovery of the answer topics
  const Latencies alone = replan_at_10_hz(normal, kRequests);
  ASSERT_EQ(alone.not_succeeded, 0) << alone.last_problem;

  // The flooder is another process (limits count processes): tests/security/flood_process.cpp, `client`.
  FloodProcess flood({"client", "fair"});
  ASSERT_NE(flood.wait_line("FLOODING", std::chrono::seconds(60)), "") << "the flooder never found the daemon";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the flood is in full swing
  const Latencies flooded = replan_at_10_hz(normal, kRequests);
  ASSERT_EQ(flood.stop(std::chrono::seconds(90)), 0);
  int sent = 0, refused = 0, rate_named = 0, other = 0, hung = 0;
  const std::string counts = flood.wait_line("FLOOD ", std::chrono::seconds(1));
  ASSERT_EQ(std::sscanf(counts.c_str(), "FLOOD sent=%d refused=%d rate_named=%d timed_out=%d hung=%d", &sent, &refused,
                        &rate_named, &other, &hung),
            5)
      << flood.log();
  std::printf("FAIRNESS normal client, latency request -> terminal: alone p50 %.1f ms p90 %.1f ms; with a flood of "
              "%d requests from another process (%d REJECTED OVER_CAPACITY, %d of them by the rate limit): p50 %.1f ms "
              "p90 %.1f ms, %d of %d not served\n",
              alone.percentile(0.5), alone.percentile(0.9), sent, refused, rate_named, flooded.percentile(0.5),
              flooded.percentile(0.9), flooded.not_succeeded, kRequests);
  EXPECT_EQ(hung, 0);
  EXPECT_EQ(other, 0);
  EXPECT_EQ(flooded.not_succeeded, 0) << "the normal client was refused: " << flooded.last_problem;
  EXPECT_GT(refused, sent / 2) << "most of the flood is refused";
  EXPECT_GT(rate_named, 0) << "the rate limit names itself";
  // The flood may take the slots between the normal client's requests, so a normal request can wait
  // for one flood plan to end and shares the two cores with it and with the daemon's refusals of the
  // flood. The two phases run at different times of a loaded (or sanitized) machine, so the bound is
  // wide: 10x the median alone plus 1 s. A client starved until its answer time-out (10 s) or the
  // request's deadline (20 s) still fails it, and a refused one fails the count above.
  EXPECT_LT(flooded.percentile(0.5), 10.0 * alone.percentile(0.5) + 1000.0);
  EXPECT_EQ(daemon.terminate(), 0);
}
