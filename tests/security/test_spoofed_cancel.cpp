// Attack class 2a: cancel and replace for another client. Before: client_id was whatever the sender
// wrote, and a cancel with an empty client id cancelled anyone's request; a participant claiming a
// victim's id replaced and cancelled its requests. Now requests belong to the identity the
// transport gives (the sending participant), so a peer that reads the victim's request id off the
// wire can neither cancel nor replace it; the daemon tells it so.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

TEST(HostileCancel, AnotherPeerCannotCancelOrReplaceARequest) {
  itest::DaemonProcess daemon(daemon_config("cancel"));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "cancel", 30));
  HostilePeer attacker(itest::test_domain_id(), "canceller");
  // Plain mode: anyone in the pool reads requests, so the attacker learns the victim's request id.
  RequestSpy spy(attacker);
  ASSERT_TRUE(attacker.wait_matched(wire::kPlanCancelTopic, 1, std::chrono::seconds(10)));
  ASSERT_TRUE(attacker.wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(10)));
  reach_spy(victim, spy);

  // A request long enough to be attacked while it runs.
  PlanRequest slow = quick_request();
  slow.options.max_expansions_per_direction = 60000;
  std::atomic<bool> executing{false};
  PlanHandle handle = victim.plan(slow, {}, [&](const StatusUpdate& u) { executing = executing || u.status == RequestStatus::kExecuting; });
  for (int i = 0; i < 500 && !executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::string victim_id = spy.await(handle.request_id(), std::chrono::seconds(10)).request_id;

  CdrBuilder cancel;
  cancel.string(victim_id);
  attacker.send(wire::kPlanCancelTopic, cancel.bytes());
  RawRequest replacement;
  replacement.request_id = "takeover";
  replacement.replaces = victim_id;
  replacement.target_daemon = "cancel";
  replacement.start = itest::city_request().problem.start;
  replacement.goal = itest::city_request().problem.goal;
  replacement.max_expansions_per_direction = 2000;
  attacker.send(wire::kPlanRequestTopic, replacement.encode());

  expect_served_once(handle.wait());
  const DaemonInfo seen = fresh_status(victim, "cancel");
  EXPECT_TRUE(lists_refusal(seen, "cancel of request '" + victim_id + "' refused: it is another identity's", attacker.identity()))
      << "the attacker's cancel is refused, and the refusal names it";
  const std::string log = daemon.log();
  EXPECT_NE(log.find("replaces names no active request '" + victim_id + "' of yours"), std::string::npos)
      << "the attacker's replacement ran as its own new request, and its ACCEPTED says so";
  EXPECT_EQ(log.find("replaced by request takeover"), std::string::npos);
  EXPECT_EQ(daemon.terminate(), 0);
}
