// Attack class 1: strings and sequences at and beyond their bounds. Before: a map update with a
// 300-character map id, or a daemon status with a 256-character name, aborted bighad (and every
// client reading daemon statuses) when Fast DDS rebuilt the key. Now every such sample is refused
// where it arrives and counted, the daemon keeps serving, and at the bound it is taken.
#include <gtest/gtest.h>

#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

TEST(HostileStrings, SamplesBeyondABoundAreRefusedAndTheDaemonKeepsServing) {
  itest::DaemonProcess daemon(daemon_config("keys"));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "keys", 30));
  HostilePeer attacker(itest::test_domain_id(), "long-strings");
  ASSERT_TRUE(attacker.wait_matched(wire::kMapUpdateTopic, 1, std::chrono::seconds(10)));
  ASSERT_TRUE(attacker.wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(10)));
  ASSERT_TRUE(attacker.wait_matched(wire::kDaemonStatusTopic, 1, std::chrono::seconds(10)));
  const uint64_t refused_before = fresh_status(victim, "keys").samples_refused;

  // The victim's request runs while the attack goes on.
  PlanHandle handle = victim.plan(quick_request());

  RawMap map;
  map.map_id = std::string(300, 'm');
  attacker.send(wire::kMapUpdateTopic, map.encode());
  attacker.send(wire::kDaemonStatusTopic, raw_daemon_status(std::string(256, 'd')));
  RawRequest request;
  request.request_id = std::string(65, 'r');  // one past MAX_ID_LENGTH
  request.start = request.goal = {1, 1, 0};
  attacker.send(wire::kPlanRequestTopic, request.encode());
  RawRequest long_model = request;
  long_model.request_id = "m";
  long_model.model = std::string(600, 'x');
  attacker.send(wire::kPlanRequestTopic, long_model.encode());
  // Far beyond any bound: dropped by DDS as it arrives (larger than any request can be), uncounted.
  // A 1 MB model name once reached the daemon's log lines.
  RawRequest huge_model = long_model;
  huge_model.model = std::string(1 << 20, 'x');
  attacker.send(wire::kPlanRequestTopic, huge_model.encode());
  RawRequest long_state = request;
  long_state.request_id = "s";
  long_state.start.assign(9, 1.0);  // one past MAX_STATE_DIM
  attacker.send(wire::kPlanRequestTopic, long_state.encode());
  std::vector<uint8_t> xcdr2 = RawRequest{}.encode();
  xcdr2[1] = 0x07;  // another encoding
  attacker.send(wire::kPlanRequestTopic, xcdr2);
  const int sent_beyond = 6;

  // At the bound: taken (a 64-character map id is a map id).
  RawMap at_bound;
  at_bound.map_id = std::string(64, 'k');
  attacker.send(wire::kMapUpdateTopic, at_bound.encode());

  expect_served_once(handle.wait());
  const DaemonInfo seen = fresh_status(victim, "keys");
  std::string listed;
  for (const auto& r : seen.refusals) listed += "\n  " + r.topic + ": " + r.reason;
  // A keyed sample (map update, daemon status) may be counted twice: once when its key is read.
  EXPECT_GE(seen.samples_refused - refused_before, static_cast<uint64_t>(sent_beyond)) << listed;
  EXPECT_LE(seen.samples_refused - refused_before, static_cast<uint64_t>(sent_beyond + 2)) << listed;
  EXPECT_TRUE(lists_refusal(seen, "MapUpdate.map_id: 300 characters, more than the bound 64"));
  EXPECT_TRUE(lists_refusal(seen, "DaemonStatus.daemon: 256 characters"));
  EXPECT_TRUE(lists_refusal(seen, "PlanRequest.request_id: 65 characters"));
  EXPECT_TRUE(lists_refusal(seen, "PlanRequest.model: 600 characters"));
  EXPECT_EQ(daemon.log().find(std::string(1000, 'x')), std::string::npos) << "no peer's string reaches the log unbounded";
  EXPECT_TRUE(lists_refusal(seen, "PlanRequest.start: 9 elements"));
  EXPECT_TRUE(lists_refusal(seen, "not XCDR1"));
  bool has_bound_map = false;
  for (const auto& m : seen.maps) has_bound_map |= m.id == at_bound.map_id && m.owner == attacker.identity();
  EXPECT_TRUE(has_bound_map) << "a map id of exactly 64 characters is taken, owned by its sender";
  for (const auto& d : victim.daemons(0.5)) EXPECT_LE(d.name.size(), 64u) << "a client never lists a name beyond the bound";

  // Still serving after the attack, and a daemon started now is not hurt by the transient-local
  // status with the long name (that once crashed a daemon at start-up).
  expect_served_once(victim.plan(quick_request()).wait());
  itest::DaemonProcess late(daemon_config("keys-late"));
  ASSERT_TRUE(itest::wait_for_daemon(victim, "keys-late", 30));
  EXPECT_TRUE(late.running());
  EXPECT_EQ(daemon.terminate(), 0) << "the daemon ends cleanly";
}
