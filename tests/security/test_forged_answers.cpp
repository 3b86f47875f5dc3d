// Attack class 3: forged solutions and statuses. Before: a client accepted any plan_solution or
// plan_status naming its client id, from any writer: a forged 2-state "SUCCEEDED" path was printed
// by `bigha plan --daemon` with exit 0. Now a client accepts answers only from the participant of
// the daemon it sent the request to, and counts what it ignores.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "bigha/wire/identity.hpp"
#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {

std::vector<uint8_t> forged_status(const std::string& request_id, const std::string& requester, uint32_t status) {
  CdrBuilder b;
  b.string(request_id).string(requester).string("forged").u32(status).u32(0).string("forged by the attacker").u64(1);
  b.u32(1).u32(0).f64(1.0).u64(1).u64(1).u64(1).f64(1).f64(1).u8(0);  // statistics: one solution, no partial path
  b.u32(0).u32(0);  // no search trees (tree_xy_m, tree_flags)
  return b.bytes();
}

std::vector<uint8_t> forged_solution(const std::string& request_id, const std::string& requester) {
  CdrBuilder b;
  b.string(request_id).string(requester).string("forged").u32(0).f64(1.0);
  b.u32(2).doubles({0, 0, 0}).f64(0).doubles({1, 1, 0}).f64(1);  // a 2-state path
  b.u32(0).u32(0).u32(0).u64(1).u64(1).f64(1).u64(1).u32(2);
  b.u8(1).u32(0).u8(1);  // executable, no pieces, reaches the goal
  return b.bytes();
}

}  // namespace

TEST(HostileAnswers, ForgedSolutionsAndStatusesAreIgnored) {
  itest::DaemonProcess daemon(daemon_config("answers"));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "answers", 30));
  HostilePeer attacker(itest::test_domain_id(), "forger");
  RequestSpy spy(attacker);
  ASSERT_TRUE(attacker.wait_matched(wire::kPlanSolutionTopic, 1, std::chrono::seconds(10)));
  ASSERT_TRUE(attacker.wait_matched(wire::kPlanStatusTopic, 1, std::chrono::seconds(10)));
  reach_spy(victim, spy);

  PlanRequest slow = quick_request();
  slow.options.max_expansions_per_direction = 60000;
  std::atomic<bool> accepted{false};
  PlanHandle handle = victim.plan(slow, {}, [&](const StatusUpdate& u) { accepted = accepted || u.status == RequestStatus::kAccepted; });
  for (int i = 0; i < 500 && !accepted; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const SeenRequest target = spy.await(handle.request_id(), std::chrono::seconds(10));
  // Precisely forged: the request id and the requester exactly as the daemon would write them.
  const std::string requester = wire::participant_identity(target.participant);
  for (int i = 0; i < 5; ++i) {
    attacker.send(wire::kPlanSolutionTopic, forged_solution(target.request_id, requester));
    attacker.send(wire::kPlanStatusTopic, forged_status(target.request_id, requester, 2 /*SUCCEEDED*/));
  }

  const PlanOutcome& outcome = handle.wait();
  expect_served_once(outcome);
  EXPECT_EQ(outcome.final_status.daemon, "answers");
  EXPECT_NE(outcome.final_status.message, "forged by the attacker");
  for (const auto& s : outcome.solutions) EXPECT_EQ(s.daemon, "answers");
  EXPECT_GE(victim.ignored_answers(), 10u) << "the client saw the forgeries and ignored them";
  EXPECT_EQ(daemon.terminate(), 0);
}
