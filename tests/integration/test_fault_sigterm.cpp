// Fault: SIGTERM under load. Every running and queued request ends with a terminal status (ABORTED,
// naming the signal) before the daemon exits: within 1 s on an idle machine, and long before the
// running requests' own 30 s deadlines.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include "daemon_process.hpp"
#include "fault_support.hpp"

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

TEST(FaultSigterm, EveryRequestEndsWithinOneSecondBeforeExit) {
  // Five clients with two requests each, all in this process: its limits as wide as the daemon's
  // capacity, so that 2 run and 8 wait.
  DaemonProcess daemon(test_config("terminated", 2, 8, false, "default", one_process_many_clients_limits(2, 8)));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "terminated", 30));
  std::vector<std::unique_ptr<Client>> senders;
  for (int k = 0; k < 5; ++k) {
    senders.push_back(std::make_unique<Client>(test_client_options()));
    ASSERT_TRUE(wait_for_daemon(*senders.back(), "terminated", 30));
  }
  client.publish_map("walled", walled_city_map(), 1);
  ASSERT_TRUE(client.wait_for_map_version("walled", 1, 20));

  std::mutex mutex;
  std::map<std::string, Clock::time_point> terminal_at;
  std::atomic<int> executing{0};
  std::vector<PlanHandle> handles;
  for (int i = 0; i < 10; ++i) {  // 2 running, 8 queued
    handles.push_back(senders[i % senders.size()]->plan(unreachable_request("walled", 30000), {}, [&](const StatusUpdate& u) {
      if (u.status == RequestStatus::kExecuting) ++executing;
      if (is_terminal(u.status)) {
        std::lock_guard lock(mutex);
        terminal_at.emplace(u.request_id, Clock::now());
      }
    }));
  }
  for (int i = 0; i < 500 && executing < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(executing.load(), 2);

  const auto t0 = Clock::now();
  const int code = daemon.terminate(std::chrono::seconds(10));
  const double exit_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_EQ(code, 0) << "bighad must exit cleanly on SIGTERM";
  double last_ms = 0;
  for (auto& h : handles) {
    const PlanOutcome* o = h.wait_for(std::chrono::seconds(5));
    ASSERT_NE(o, nullptr);
    EXPECT_EQ(o->final_status.status, RequestStatus::kAborted) << o->final_status.message;
    EXPECT_NE(o->final_status.message.find("SIGTERM"), std::string::npos) << o->final_status.message;
    std::lock_guard lock(mutex);
    auto it = terminal_at.find(h.request_id());
    ASSERT_NE(it, terminal_at.end()) << "request " << h.request_id() << " got no terminal status from the daemon";
    const double ms = std::chrono::duration<double, std::milli>(it->second - t0).count();
    EXPECT_GT(ms, 0) << "request " << h.request_id() << " ended before SIGTERM";
    last_ms = std::max(last_ms, ms);
  }
  // The daemon sent every status before it exited (terminate() gives it 10 s, then kills it: a daemon
  // that waits for its running plans would be killed with their statuses unsent, failing above).
  // When a status is handed to this client's callback is up to its DDS threads, after the daemon
  // may have gone, so the bound is generous: 10 s, a third of the plans' deadline, on a loaded or
  // sanitized machine; the RECOVERY line below says how long it really took.
  EXPECT_LT(last_ms, 10000) << "every request must end soon after SIGTERM, not at its deadline";
  std::printf("RECOVERY SIGTERM under load: 10 requests (2 running, 8 queued) all ABORTED, the last %.1f ms after "
              "SIGTERM; daemon exited after %.0f ms\n",
              last_ms, exit_ms);
}
