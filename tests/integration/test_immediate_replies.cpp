// No reply lost at matching (issue 16), for bigha's own client: fresh clients that plan the moment
// they see the daemon (their reply readers are brand new, and the daemon's writers have not matched
// them yet) still get ACCEPTED and every solution: the daemon holds a request's answers until its
// writers matched a reader of the requesting participant. BIGHA_IMMEDIATE_PLANS sets how many
// (default 10; the figure in the report used 100).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;

TEST(ImmediateReplies, AFreshClientsFirstRequestLosesNoReply) {
  DaemonProcess daemon(test_config("immediate", 2, 8));
  {
    Client probe(test_client_options());
    ASSERT_TRUE(wait_for_daemon(probe, "immediate", 30));
  }
  const char* env = std::getenv("BIGHA_IMMEDIATE_PLANS");
  const int plans = env != nullptr ? std::atoi(env) : 10;
  int lost = 0, accepted = 0;
  for (int i = 0; i < plans; ++i) {
    Client client(test_client_options());
    PlanRequest r = city_request();
    r.options.max_expansions_per_direction = 3000;
    const PlanOutcome o = client.plan(r).wait();  // plan() returns as soon as a daemon is usable
    EXPECT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
    const bool got_accepted = !o.statuses.empty() && o.statuses.front() == RequestStatus::kAccepted;
    accepted += got_accepted;
    const uint32_t sent = o.final_status.solutions - o.final_status.solutions_dropped;
    const int missing = static_cast<int>(sent - std::min<uint32_t>(sent, static_cast<uint32_t>(o.solutions.size())));
    lost += !got_accepted + missing;
    if (missing > 0) {
      std::string seqs;
      for (const auto& s : o.solutions) seqs += std::to_string(s.sequence) + " ";
      std::printf("plan %d: %u solutions found, %u dropped, %zu received: %s\n", i, o.final_status.solutions,
                  o.final_status.solutions_dropped, o.solutions.size(), seqs.c_str());
    }
  }
  std::printf("FIGURE bigha client, %d immediate plans from fresh clients: %d saw ACCEPTED first, %d replies lost\n", plans,
              accepted, lost);
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(accepted, plans);
  EXPECT_EQ(daemon.terminate(), 0);
}
