// Attack class 2b: squatted and reused request ids, and one writer rotating ids. Before: request ids
// were global, so a peer that sent "alice-0" first made Alice's next request REJECTED "already in
// use"; reusing a running id sent its owner a REJECTED while the request ran on (two terminal
// statuses); client ids were guessable, and fairness was keyed on them, so one writer rotating ids
// filled both slots and the queue. Now ids are per identity, bigha's client draws them from 128
// random bits, a duplicate of an active id is ignored (and reported to its sender), and fairness and
// the rate limit follow the sending process (issue 28) whatever ids it writes.
#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

TEST(HostileIds, SquattedReusedAndRotatedIdsHarmNobodyElse) {
  itest::DaemonProcess daemon(daemon_config("ids", 2, 8));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "ids", 30));
  HostilePeer attacker(itest::test_domain_id(), "squatter");
  ASSERT_TRUE(attacker.wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(10)));

  // The client's ids are 128 random bits: nothing to predict from the last one.
  std::set<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    PlanHandle h = victim.plan(quick_request());
    EXPECT_EQ(h.request_id().size(), 32u);
    EXPECT_EQ(h.request_id().find_first_not_of("0123456789abcdef"), std::string::npos);
    ids.insert(h.request_id());
    h.wait();
  }
  EXPECT_EQ(ids.size(), 3u);

  // Squatting: the attacker takes the id the victim will use (even one a user chose) first. (The
  // attacker shares this process's account with the victim, so the victim's request waits, ACCEPTED,
  // for the account's one slot: a long squat, surely still running when its reuse arrives.)
  RawRequest squat;
  squat.request_id = "alice-0";
  squat.target_daemon = "ids";
  squat.start = itest::city_request().problem.start;
  squat.goal = itest::city_request().problem.goal;
  squat.max_expansions_per_direction = 200000;
  attacker.send(wire::kPlanRequestTopic, squat.encode());
  // Reuse: the same id again while it runs, from the same (attacking) identity.
  attacker.send(wire::kPlanRequestTopic, squat.encode());
  PlanRequest mine = quick_request();
  mine.request_id = "alice-0";
  expect_served_once(victim.plan(mine).wait());

  // Rotating ids: 200 requests with fresh ids at once from one writer of another process. The rate
  // limit (50/s, burst 25) and the queue limit of its process hold them, whatever the ids; the
  // victim still gets a slot.
  itest::FloodProcess rotator({"participants", "ids", "1", "200"});
  const std::string account = rotator.wait_line("ACCOUNT ", std::chrono::seconds(60)).substr(8);
  ASSERT_NE(rotator.wait_line("FLOODED", std::chrono::seconds(60)), "") << rotator.log();
  expect_served_once(victim.plan(quick_request()).wait());

  const DaemonInfo seen = fresh_status(victim, "ids");
  EXPECT_TRUE(lists_refusal(seen, "request 'alice-0' ignored: you already have an active request of this id", attacker.identity()));
  const std::string log = daemon.log();
  EXPECT_NE(log.find(account + ": "), std::string::npos) << account;
  EXPECT_NE(log.find("REJECTED (OVER_CAPACITY) by limits.max_requests_per_s_per_client"), std::string::npos)
      << "the rotating writer is rate limited as one process";
  EXPECT_EQ(rotator.stop(), 0);
  EXPECT_EQ(daemon.terminate(), 0);
}
