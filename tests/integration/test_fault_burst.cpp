// Fault: a burst of 1,000 requests in one second. The excess is REJECTED with OVER_CAPACITY, none
// hangs, and the daemon serves again as soon as the admitted ones are done.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "daemon_process.hpp"
#include "fault_support.hpp"

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

TEST(FaultBurst, ThousandRequestsInOneSecond) {
  // The ten senders below share this process's limits: as wide as the daemon's capacity.
  DaemonProcess daemon(test_config("burst", 2, 8, false, "default", one_process_many_clients_limits(2, 8)));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "burst", 30));
  client.publish_map("walled", walled_city_map(), 1);
  ASSERT_TRUE(client.wait_for_map_version("walled", 1, 20));
  // The request that measures recovery, timed first on the idle daemon: recovery is judged against
  // what this machine (its load, its sanitizer) takes for it, not against a fixed time.
  PlanRequest quick = city_request();
  quick.options.max_expansions_per_direction = 20000;
  const auto b0 = Clock::now();
  const PlanOutcome& before = client.plan(quick).wait();
  const double before_ms = std::chrono::duration<double, std::milli>(Clock::now() - b0).count();
  ASSERT_EQ(before.final_status.status, RequestStatus::kSucceeded) << before.final_status.message;
  // Ten clients send 100 each: the daemon's capacity (2 slots, a queue of 8) decides who is refused.
  std::vector<std::unique_ptr<Client>> senders;
  for (int k = 0; k < 10; ++k) {
    senders.push_back(std::make_unique<Client>(test_client_options()));
    ASSERT_TRUE(wait_for_daemon(*senders.back(), "burst", 30));
  }

  constexpr int kBurst = 1000;
  std::vector<PlanHandle> handles;
  handles.reserve(kBurst);
  const auto t0 = Clock::now();
  for (int i = 0; i < kBurst; ++i) {
    handles.push_back(senders[i % senders.size()]->plan(unreachable_request("walled", 200)));
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(1000 * (i + 1)));
  }
  const double send_s = std::chrono::duration<double>(Clock::now() - t0).count();
  int over = 0, other_rejected = 0, ended = 0, timed_out = 0, hung = 0;
  for (auto& h : handles) {
    const PlanOutcome* o = h.wait_for(std::chrono::seconds(30));
    if (o == nullptr) {
      ++hung;
      continue;
    }
    const StatusUpdate& f = o->final_status;
    if (f.status == RequestStatus::kTimedOut) {
      ++timed_out;
    } else if (f.status == RequestStatus::kRejected) {
      (f.code == ErrorCode::kOverCapacity ? over : other_rejected)++;
    } else {
      ++ended;
    }
  }
  const double all_answered_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(hung, 0);
  EXPECT_EQ(timed_out, 0);
  EXPECT_EQ(other_rejected, 0);
  EXPECT_EQ(over + ended, kBurst);
  EXPECT_GE(over, kBurst / 2) << "2 slots and a queue of 8 cannot take most of a burst of 1,000";
  EXPECT_GE(ended, 10) << "the slots and the queue were used";

  // Recovery: the next request is served at once.
  const auto r0 = Clock::now();
  const PlanOutcome& o = client.plan(quick).wait();
  const double recover_ms = std::chrono::duration<double, std::milli>(Clock::now() - r0).count();
  EXPECT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
  std::printf("RECOVERY burst: %d requests sent in %.2f s; %d OVER_CAPACITY, %d admitted and ended, 0 hung; all answered "
              "%.2f s after the first; next request answered in %.0f ms (%.0f ms before the burst)\n",
              kBurst, send_s, over, ended, all_answered_s, recover_ms, before_ms);
  // Every admitted request has ended by now, so the daemon owes nothing to the burst: the same request
  // takes about what it took before. 3x that plus 3 s absorbs a loaded machine's swings; a daemon
  // still busy with the burst (a backlog of refusals, a slot or queue entry never freed, which would
  // refuse or hold this request until its 20 s deadline or the 10 s answer time-out) does not make it.
  EXPECT_LT(recover_ms, 3 * before_ms + 3000) << "the daemon did not serve again once the burst was over";
}
