// Attack class 6: a reader that never takes. Before: status writes happened on the DDS receive
// thread and under the pool's lock; a reader with history depth 1 that never took made every write
// block about 100 ms until the writer's history filled, and live clients timed out for about 30 s.
// Now answers leave through the reply outbox's writer thread, the answer writers keep their last
// samples (KEEP_LAST) instead of blocking, and the normal clients' first solutions come about as fast
// as without the stalled reader (every one of them answered; medians compared, see below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;
using Clock = std::chrono::steady_clock;

namespace {

// First-solution latencies (ms) of `plans` plans from each of two clients at once.
std::vector<double> first_solution_ms(int plans) {
  std::vector<double> all;
  std::mutex mutex;
  std::vector<std::thread> clients;
  for (int c = 0; c < 2; ++c) {
    clients.emplace_back([&] {
      Client client(itest::test_client_options());
      if (!itest::wait_for_daemon(client, "stalled", 30)) return;
      for (int i = 0; i < plans; ++i) {
        const auto sent = Clock::now();
        std::atomic<double> first{-1};
        PlanRequest r = quick_request();
        r.options.max_expansions_per_direction = 4000;
        const PlanOutcome o = client.plan(r, [&](const Solution&) {
          if (first < 0) first = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
        }).wait();
        EXPECT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
        std::lock_guard lock(mutex);
        if (first >= 0) all.push_back(first);
      }
    });
  }
  for (auto& t : clients) t.join();
  return all;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}
double p99(const std::vector<double>& v) { return percentile(v, 0.99); }
double median(const std::vector<double>& v) { return percentile(v, 0.5); }

// How long each write to a full KEEP_ALL answer writer blocked before the fix: the writers'
// max_blocking_time (wire::writer_qos, idl/topics.cpp).
constexpr double kStallMs = 100;

}  // namespace

TEST(HostileReader, AStalledReaderSlowsNobody) {
  itest::DaemonProcess daemon(daemon_config("stalled", 2, 8));
  constexpr int kPlans = 25;
  const std::vector<double> without = first_solution_ms(kPlans);
  ASSERT_EQ(without.size(), 2u * kPlans);

  HostilePeer staller(itest::test_domain_id(), "staller");
  staller.stall(wire::kPlanStatusTopic);
  staller.stall(wire::kPlanSolutionTopic);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // matched
  const std::vector<double> with = first_solution_ms(kPlans);
  ASSERT_EQ(with.size(), 2u * kPlans) << "a normal client lost answers or timed out";

  std::printf("FIGURE first-solution p99: %.1f ms without a stalled reader, %.1f ms with one (%d plans x 2 clients)\n",
              p99(without), p99(with), kPlans);
  std::printf("FIGURE first-solution median: %.1f ms without a stalled reader, %.1f ms with one\n", median(without),
              median(with));
  // Medians, not p99s: the p99 of 50 samples is their maximum, i.e. one descheduling of a loaded (or
  // sanitized) machine, and the two phases run at different times. The defect delayed every answer,
  // not a few: each write blocked kStallMs on the one writer thread and a first solution follows at
  // least two answer writes (ACCEPTED, the solution), so the median rose by 2 x kStallMs or more
  // (and writes that timed out lost answers, which the size check above catches). Twice the median
  // without, plus one stall, leaves the load room and still fails that while the normal median is
  // under 100 ms (the FIGURE line says what it is).
  EXPECT_LE(median(with), 2 * median(without) + kStallMs) << "median without " << median(without) << " ms";
  // The daemon answered on; its answers to the stalled reader were the ones dropped, by DDS.
  Client observer(itest::test_client_options());
  EXPECT_TRUE(itest::wait_for_daemon(observer, "stalled", 10));
  EXPECT_EQ(daemon.terminate(std::chrono::seconds(5)), 0) << "the daemon stops cleanly, not stuck on the stalled reader";
}
