// Attack class 5b, and 7: maps at and beyond the limits. Before: 8 maps of 2048 x 2048 with
// elevation took 572 MB, versions pinned by plans 55 MB each more, a 6000 x 6000 map was decoded
// (1.6 GB peak) before the cell limit refused it, and a live client's request was cancelled as
// "liveliness lapsed" while large maps were published. Now every version in use is charged against
// limits.max_memory_mb and refused beyond it, a map with more cells than the daemon takes is refused
// from its header (its layers are never decoded), the daemon's RSS stays within the budget, and the
// client's participant lease survives the flood.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "fault_support.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

TEST(HostileMapsAtLimits, ChargedRefusedFromTheHeaderAndWithinTheBudget) {
  constexpr int kBudgetMb = 1024;
  itest::DaemonProcess daemon(daemon_config("big", 2, 8, "max_memory_mb: " + std::to_string(kBudgetMb)));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "big", 30));
  RssSampler rss(daemon.pid());
  const double baseline = rss.baseline();

  // A plan that runs through the flood and pins the walled map's version 1 (tests/integration).
  victim.publish_map("walled", itest::walled_city_map(), 1);
  ASSERT_TRUE(victim.wait_for_map_version("walled", 1, 20));
  PlanRequest slow = itest::unreachable_request("walled", 12000);
  PlanHandle pinned = victim.plan(slow);

  // Three peers publish maps at the cell limit with elevation, more than the maps' share of the
  // budget holds, then a map beyond the cell limit and a burst beyond what the intake queue holds.
  constexpr uint32_t kSide = 2048;
  auto at_limit = [](const std::string& id, uint64_t version) {
    RawMap map;
    map.map_id = id;
    map.version = version;
    map.width = map.height = kSide;
    map.cells = map.elevation_cells = kSide * kSide;
    return map.encode();
  };
  std::vector<std::unique_ptr<HostilePeer>> mappers;
  for (int p = 0; p < 3; ++p) {
    mappers.push_back(std::make_unique<HostilePeer>(itest::test_domain_id(), "big-" + std::to_string(p)));
    ASSERT_TRUE(mappers.back()->wait_matched(wire::kMapUpdateTopic, 1, std::chrono::seconds(10)));
  }
  // One map at a time, each taken (listed) or refused before the next: six maps of 53 MB pass the
  // 248 MB this budget leaves for maps.
  auto settled = [&](const std::string& id) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < until) {
      for (const auto& d : victim.daemons(0.2)) {
        for (const auto& m : d.maps) if (m.id == id) return;
        for (const auto& r : d.map_rejections) if (r.map_id == id) return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "map " << id << " was neither taken nor refused";
  };
  for (int m = 0; m < 2; ++m) {
    for (int p = 0; p < 3; ++p) {
      const std::string id = "big-" + std::to_string(p) + "-" + std::to_string(m);
      mappers[p]->send(wire::kMapUpdateTopic, at_limit(id, 1));
      settled(id);
      if (m == 0 && p == 0) {
        // Meanwhile the plan's version 1 of the walled map stays pinned while version 2 replaces it.
        victim.publish_map("walled", itest::walled_city_map());
      }
    }
  }
  for (int p = 0; p < 3; ++p) {
    RawMap over;
    over.map_id = "over-" + std::to_string(p);
    over.width = over.height = 6000;
    over.cells = kSide * kSide + 1;  // one cell past the daemon's limit: read from its header only
    mappers[p]->send(wire::kMapUpdateTopic, over.encode());
    // A burst of new versions (what the budget cannot hold is refused; DDS may deliver only the last).
    for (uint64_t v = 2; v <= 5; ++v) mappers[p]->send(wire::kMapUpdateTopic, at_limit("big-" + std::to_string(p) + "-0", v));
  }
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const PlanOutcome& outcome = pinned.wait();
  const double peak = rss.stop();

  std::printf("FIGURE maps at the limits (3 peers x 2 maps of 2048 x 2048 with elevation, bursts of new versions, a pinned "
              "version, maps over the cell limit): RSS %.0f MB before, %.0f MB peak; budget %d MB\n",
              baseline, peak, kBudgetMb);
  EXPECT_LT(peak, kBudgetMb);
  EXPECT_NE(outcome.final_status.status, RequestStatus::kCanceled) << "a live client was taken for dead: " << outcome.final_status.message;
  EXPECT_EQ(outcome.final_status.map_version, 1u);

  const DaemonInfo seen = fresh_status(victim, "big");
  EXPECT_LE(seen.maps_charged_bytes, seen.memory_budget_bytes);
  EXPECT_LE(seen.memory_charged_bytes, seen.memory_budget_bytes);
  EXPECT_TRUE(lists_map_rejection(seen, "over-0", "6000 x 6000 cells exceeds limits.max_map_cells") ||
              lists_map_rejection(seen, "over-1", "6000 x 6000 cells exceeds limits.max_map_cells") ||
              lists_map_rejection(seen, "over-2", "6000 x 6000 cells exceeds limits.max_map_cells"))
      << "a map beyond the cell limit is refused by name";
  bool memory_refused = false;
  for (const auto& r : seen.map_rejections) memory_refused |= r.reason.find("limits.max_memory_mb leaves for maps") != std::string::npos;

  // The three peers' six maps (53 MB each) pass the maps' share of a 1024 MB budget (269 MB).
  EXPECT_TRUE(memory_refused) << "what the budget cannot hold is refused, not stored";
  expect_served_once(victim.plan(quick_request()).wait());
  EXPECT_EQ(daemon.terminate(), 0);
}
