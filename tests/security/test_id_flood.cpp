// Attack class 5a: floods of distinct ids. Before: 900 requests with distinct 1 MB client ids grew
// the daemon's RSS from 137 MB to 1.4 GB, never released (the rate limiter stored each id before any
// length check), and the table of daemon names was never pruned. Now every id is bounded on the
// wire, the rate limiter and fairness count identities from the transport, and the names are
// pruned: the daemon's RSS stays within limits.max_memory_mb and comes back.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <memory>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {

constexpr int kBudgetMb = 800;  // a little above the least for 2 slots and the reserves (obstacle-heuristic cache included)

// 3 hostile peers, each in a process of its own (limits count processes: the victim's are its
// own), send 2000 distinct-id requests, 2000 cancels and 200 daemon names each, while the victim
// plans 3 times through the flood (tests/security/flood_process.cpp, mode `ids`).
void flood_while_victim_plans(Client& victim) {
  std::vector<std::unique_ptr<itest::FloodProcess>> floods;
  for (int p = 0; p < 3; ++p) {
    floods.push_back(std::make_unique<itest::FloodProcess>(std::vector<std::string>{"ids", std::to_string(p), "flood"}));
  }
  for (auto& f : floods) ASSERT_NE(f->wait_line("FLOODING", std::chrono::seconds(60)), "") << f->log();
  // The victim plans through the flood.
  for (int i = 0; i < 3; ++i) expect_served_once(victim.plan(quick_request()).wait());
  for (auto& f : floods) EXPECT_EQ(f->wait_exit(std::chrono::seconds(120)), 0) << f->log();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the flood's answers time out of the outbox
}

// The victim waits for its answers as long as the flood may take to pass on a loaded (or sanitized)
// host: the defects this file found left it unanswered for ever, not late, and that still fails.
// Its lease is 10 s: a flood that stalls the daemon's receive threads past a 2 s lease makes the
// daemon drop the live victim, and Fast DDS 2.9.1 never matches their endpoints again (docs/WIRE.md,
// "A client dropped by a stalled daemon stays deaf"): 2 of 2 clean full-suite runs on 2026-12-25.
// That defect is not this test's subject; the flood's is.
ClientOptions victim_options() {
  ClientOptions o = itest::test_client_options();
  o.answer_timeout_s = 60;
  o.lease_s = 10;
  return o;
}

}  // namespace

TEST(HostileFlood, DistinctIdsKeepTheDaemonWithinItsBudget) {
  itest::DaemonProcess daemon(daemon_config("flood", 2, 8, "max_memory_mb: " + std::to_string(kBudgetMb)));
  Client victim(victim_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "flood", 30));
  expect_served_once(victim.plan(quick_request()).wait());
  RssSampler rss(daemon.pid());
  const double baseline = rss.baseline();
  flood_while_victim_plans(victim);
  const double after = rss_mib(daemon.pid());
  const double peak = rss.stop();

  std::printf("FIGURE distinct-id flood (6000 requests, 6000 cancels, 600 daemon names from 3 peers): RSS %.0f MB before, "
              "%.0f MB peak, %.0f MB after; budget %d MB\n", baseline, peak, after, kBudgetMb);
  EXPECT_LT(peak, kBudgetMb);
  EXPECT_LT(after - baseline, 64) << "what the flood made the daemon hold is released";
  const DaemonInfo seen = fresh_status(victim, "flood");
  EXPECT_GE(seen.samples_refused, 1000u) << "the requests with 600-character models, refused and counted";
  EXPECT_LE(seen.memory_charged_bytes, seen.memory_budget_bytes);
  EXPECT_EQ(daemon.terminate(), 0);
}

// Right after the flood the victim is served at once. This test found two hangs (2 runs in 18 on a
// loaded host; 3 in 4 in full-suite runs on 2026-12-18):
// - a flood peer leaving with unacknowledged samples hung in Fast DDS 2.9.1's writer destructor (the
//   periodic heartbeat looping over released samples), so the victim's next request was never sent;
//   wire::delete_publisher() (participant.hpp) empties each writer's history before deleting it;
// - the daemon's KEEP_ALL request and cancel readers filled with samples waiting behind a lost one
//   and then refused its repair for ever: nobody's request was taken again; they are KEEP_LAST now
//   (idl/topics.cpp, reader_side).
TEST(HostileFlood, TheVictimIsServedRightAfterTheFlood) {
  itest::DaemonProcess daemon(daemon_config("flood", 2, 8, "max_memory_mb: " + std::to_string(kBudgetMb)));
  Client victim(victim_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "flood", 30));
  flood_while_victim_plans(victim);
  (void)fresh_status(victim, "flood");
  expect_served_once(victim.plan(quick_request()).wait());
  EXPECT_EQ(daemon.terminate(), 0);
}
