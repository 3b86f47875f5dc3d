// Issue 28: limits count processes, not participants. One process opens 8 DomainParticipants and
// floods 40 heavy requests from each (tests/security/flood_process.cpp, mode `participants`); a
// client of another process then plans 5 times. Counted per participant, the flood held both slots
// and the whole queue and the victim got OVER_CAPACITY 5 times in 5; counted per process
// (wire::process_account), the flood gets one running and four queued requests, like any process.
#include <gtest/gtest.h>

#include <cstdio>

#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

TEST(HostileProcess, EightParticipantsOfOneProcessDoNotStarveAnotherProcess) {
  itest::DaemonProcess daemon(daemon_config("many", 2, 16));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "many", 30));
  itest::FloodProcess flood({"participants", "many", "8", "40"});
  const std::string flooded = flood.wait_line("FLOODED", std::chrono::seconds(60));
  ASSERT_EQ(flooded, "FLOODED 320") << flood.log();
  // The victim plans once the daemon has taken in the whole flood (requests_total counts every
  // request it answered ACCEPTED or REJECTED): what the flood could hold, it holds.
  DaemonInfo seen;
  for (int i = 0; i < 40 && seen.requests_total < 320; ++i) seen = fresh_status(victim, "many");
  ASSERT_GE(seen.requests_total, 320u);
  int served = 0;
  for (int i = 0; i < 5; ++i) {
    const PlanOutcome& o = victim.plan(quick_request()).wait();
    served += o.final_status.status == RequestStatus::kSucceeded ? 1 : 0;
    EXPECT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
  }
  const DaemonInfo after = fresh_status(victim, "many");
  std::printf("FIGURE 8 participants of one process x 40 requests: the other process's client planned %d of 5; "
              "the daemon took in %llu requests in all (accepted or rejected), %u running and %u queued after the "
              "victim's\n",
              served, static_cast<unsigned long long>(after.requests_total), after.active_requests, after.queued_requests);
  EXPECT_EQ(served, 5);
  EXPECT_EQ(flood.stop(), 0);
  EXPECT_EQ(daemon.terminate(), 0);
}
