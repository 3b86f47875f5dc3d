// Attack class 4: map takeover and version edge values. Before: any participant could overwrite
// any map id, the built-in `city` included, and a version of 2^64-1 froze a map (later updates
// "not newer") while wait_for_map_version still returned true. Now a map id belongs to its first
// publisher, built-in maps are read-only, versions only advance within an epoch (patches one by
// one), and a publisher waits for its own version.
#include <functional>
#include <gtest/gtest.h>

#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {
GridMap open_map(int side) {
  GridMap m;
  m.width = m.height = side;
  m.resolution_m = 0.1;
  m.traversability.assign(static_cast<std::size_t>(side) * side, 255);
  return m;
}
}  // namespace

TEST(HostileMaps, MapsCannotBeTakenOverOrFrozen) {
  itest::DaemonProcess daemon(daemon_config("maps"));
  Client mapper(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(mapper, "maps", 30));
  HostilePeer attacker(itest::test_domain_id(), "taker");
  ASSERT_TRUE(attacker.wait_matched(wire::kMapUpdateTopic, 1, std::chrono::seconds(10)));

  ASSERT_TRUE(mapper.wait_for_map_version("yard", mapper.publish_map("yard", open_map(40), 1), 20));
  // The next version of someone else's map, the built-in city, and the freezing version.
  RawMap take;
  take.map_id = "yard";
  take.version = 2;
  attacker.send(wire::kMapUpdateTopic, take.encode());
  RawMap city = take;
  city.map_id = "city";
  attacker.send(wire::kMapUpdateTopic, city.encode());
  RawMap freeze = take;
  freeze.version = UINT64_MAX;
  freeze.epoch = 9;
  attacker.send(wire::kMapUpdateTopic, freeze.encode());
  // Edge values on a map of its own: version 0, then a start, then a jump and an older epoch. The map
  // update topic keeps the last sample per map id (a state topic), so samples written back to back to
  // one id may replace each other before the daemon takes them (seen: only the last of the four
  // arrived): each one waits for its outcome before the next is sent.
  const std::string a = attacker.identity();
  auto seen_within_10s = [&](const std::function<bool(const DaemonInfo&)>& outcome) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < until) {
      if (outcome(fresh_status(mapper, "maps"))) return true;
    }
    return false;
  };
  auto rejected = [&](const std::string& why) {
    return seen_within_10s([&](const DaemonInfo& d) { return lists_map_rejection(d, "own", why, a); });
  };
  RawMap own = take;
  own.map_id = "own";
  own.version = 0;
  attacker.send(wire::kMapUpdateTopic, own.encode());
  EXPECT_TRUE(rejected("versions start at 1"));
  own.version = UINT64_MAX - 1;
  attacker.send(wire::kMapUpdateTopic, own.encode());
  EXPECT_TRUE(seen_within_10s([](const DaemonInfo& d) {
    for (const auto& m : d.maps) {
      if (m.id == "own") return m.version == UINT64_MAX - 1;
    }
    return false;
  }));
  own.version = 5;
  attacker.send(wire::kMapUpdateTopic, own.encode());
  EXPECT_TRUE(rejected("is older than the version"));
  own.epoch = 0;
  own.version = UINT64_MAX;
  attacker.send(wire::kMapUpdateTopic, own.encode());
  EXPECT_TRUE(rejected("epoch 0 is older than the epoch 1"));

  // The owner goes on, one version at a time, and waits for exactly its version.
  const uint64_t v2 = mapper.publish_map("yard", open_map(40));
  EXPECT_EQ(v2, 2u);
  EXPECT_TRUE(mapper.wait_for_map_version("yard", v2, 20));
  const uint64_t v3 = mapper.publish_map("yard", open_map(40));
  EXPECT_TRUE(mapper.wait_for_map_version("yard", v3, 20));
  std::string why;
  EXPECT_FALSE(mapper.wait_for_map_version("yard", 4, 1.5, &why)) << "version 4 was never sent";

  const DaemonInfo seen = fresh_status(mapper, "maps");
  EXPECT_TRUE(lists_map_rejection(seen, "yard", "belongs to " + mapper.identity(), a));
  EXPECT_TRUE(lists_map_rejection(seen, "city", "read-only", a));
  EXPECT_TRUE(lists_map_rejection(seen, "own", "versions start at 1", a));
  EXPECT_TRUE(lists_map_rejection(seen, "own", "is older than the version", a));
  EXPECT_TRUE(lists_map_rejection(seen, "own", "epoch 0 is older than the epoch 1", a));
  for (const auto& m : seen.maps) {
    if (m.id == "yard") {
      EXPECT_EQ(m.owner, mapper.identity());
      EXPECT_EQ(m.version, 3u);
      EXPECT_EQ(m.epoch, 1u);
    }
    if (m.id == "city") {
      EXPECT_EQ(m.owner, "builtin");
    }
    if (m.id == "own") {
      EXPECT_EQ(m.version, UINT64_MAX - 1) << "its own map, frozen by itself only";
    }
  }
  expect_served_once(mapper.plan(quick_request()).wait());
  EXPECT_EQ(daemon.terminate(), 0);
}
