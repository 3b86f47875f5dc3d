// Attack class 5a: floods of distinct ids. Before: 900 requests with distinct 1 MB client ids grew
// the daemon's RSS from 137 MB to 1.4 GB, never released (the rate limiter stored each id before any
// length check), and the table of daemon names was never pruned. Now every id is bounded on the
// wire, the rate limiter and fairness count identities from the transport, and the names are
// pruned: the daemon's RSS stays within limits.max_memory_mb and comes back.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {

constexpr int kBudgetMb = 768;

// 3 hostile peers send 2000 distinct-id requests, 2000 cancels and 200 daemon names each, while the
// victim plans 3 times through the flood.
void flood_while_victim_plans(Client& victim) {
  std::vector<std::thread> floods;
  for (int p = 0; p < 3; ++p) {
    floods.emplace_back([&, p] {
      HostilePeer attacker(itest::test_domain_id(), "flood-" + std::to_string(p));
      attacker.wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(10));
      attacker.wait_matched(wire::kDaemonStatusTopic, 1, std::chrono::seconds(10));
      for (int i = 0; i < 2000; ++i) {
        RawRequest r;
        r.request_id = std::to_string(p) + "-" + std::to_string(i) + std::string(50, 'i');  // 64 characters at most
        r.request_id.resize(std::min<std::size_t>(r.request_id.size(), 64));
        r.target_daemon = "flood";
        r.start = r.goal = {1, 1, 0};
        if (i % 2) r.model = std::string(600, 'x');  // refused by its bound
        attacker.send(wire::kPlanRequestTopic, r.encode());
        CdrBuilder cancel;
        // Unknown ids of 62-65 characters: 'c', the index, 60 'c's; from i = 1000 on they exceed
        // BIGHA_MAX_ID_LENGTH (64) and the guard refuses them, counted in samples_refused. (Built in
        // place: GCC 12 at -O3 reports a false -Wstringop-overflow on `"c" + std::string`, bug 105651.)
        std::string cancel_id = std::to_string(i);
        cancel_id.insert(cancel_id.begin(), 'c');
        cancel_id.append(60, 'c');
        cancel.string(cancel_id);
        attacker.send(wire::kPlanCancelTopic, cancel.bytes());
        if (i % 10 == 0) attacker.send(wire::kDaemonStatusTopic, raw_daemon_status("name-" + std::to_string(p) + "-" + std::to_string(i)));
      }
      std::this_thread::sleep_for(std::chrono::seconds(2));  // delivered before the peer leaves
    });
  }
  // The victim plans through the flood.
  for (int i = 0; i < 3; ++i) expect_served_once(victim.plan(quick_request()).wait());
  for (auto& t : floods) t.join();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the flood's answers time out of the outbox
}

// The victim waits for its answers as long as the flood may take to pass on a loaded (or sanitized)
// host: the defects this file found left it unanswered for ever, not late, and that still fails.
ClientOptions victim_options() {
  ClientOptions o = itest::test_client_options();
  o.answer_timeout_s = 60;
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
