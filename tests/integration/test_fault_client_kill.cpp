// Fault: a client killed with SIGKILL in the middle of a request. The daemon notices (the client's
// DDS participant lease, ClientOptions::lease_s = 2 s by default, runs out), ends the request and
// frees its slot through the lease: not before it, and long before the request's own 30 s deadline.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include "daemon_process.hpp"
#include "fault_support.hpp"

#ifndef BIGHA_FAULT_CLIENT_HELPER
#error "BIGHA_FAULT_CLIENT_HELPER must name the helper binary"
#endif

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

TEST(FaultClientKill, DaemonEndsTheRequestOfAKilledClientAndFreesItsSlotWithinItsLease) {
  // One slot, no queue: while the doomed request runs, every other request is OVER_CAPACITY.
  DaemonProcess daemon(test_config("victim", 1, 0));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "victim", 30));
  client.publish_map("walled", walled_city_map(), 1);
  ASSERT_TRUE(client.wait_for_map_version("walled", 1, 20));

  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    execl(BIGHA_FAULT_CLIENT_HELPER, BIGHA_FAULT_CLIENT_HELPER, static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* from_child = fdopen(out[0], "r");
  char line[512];
  bool executing = false;
  while (!executing && std::fgets(line, sizeof(line), from_child) != nullptr) {
    executing = std::string(line).rfind("EXECUTING", 0) == 0;
  }
  ASSERT_TRUE(executing) << "the helper client never saw its request run";

  // The slot is taken.
  PlanRequest probe = city_request();
  probe.options.max_expansions_per_direction = 2000;
  const PlanOutcome& busy = client.plan(probe).wait();
  ASSERT_EQ(busy.final_status.status, RequestStatus::kRejected) << busy.final_status.message;
  ASSERT_EQ(busy.final_status.code, ErrorCode::kOverCapacity);

  const auto killed = Clock::now();
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  std::fclose(from_child);

  // Probe until the slot is free again. 40 s: past the doomed request's 30 s deadline, so a daemon
  // that never notices the dead client is told apart (by the bound and the log below) from one that
  // is slow to; the test still ends within its 90 s CTest timeout.
  double freed_ms = -1;
  while (Clock::now() - killed < std::chrono::seconds(40)) {
    const PlanOutcome& o = client.plan(probe).wait();
    if (o.final_status.status != RequestStatus::kRejected) {
      freed_ms = std::chrono::duration<double, std::milli>(Clock::now() - killed).count();
      EXPECT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("RECOVERY client SIGKILL -> slot free again: %.0f ms\n", freed_ms);
  ASSERT_GE(freed_ms, 0) << "the slot of the killed client's request was never freed";
  const double lease_ms = 1000 * ClientOptions{}.lease_s;  // the helper's
  // Fast DDS checks remote leases on its timed-events thread: on a loaded 2-core host (a clean-clone
  // suite at -j2) the slot came free 5.3 s after the kill with a 2 s lease, and sanitizers slow that
  // thread further. The lease plus 20 s allows for that and still fails a daemon that never notices
  // the dead client: its request would hold the slot until its deadline, 30 s after it began.
  EXPECT_LT(freed_ms, lease_ms + 20000) << "the daemon must notice a dead client through its lease";
  EXPECT_GT(freed_ms, 0.5 * lease_ms) << "sooner than the lease: the daemon ended it for another reason";
  EXPECT_NE(daemon.log().find("its client is gone"), std::string::npos) << "the daemon must say why it ended the request";
  clean_shared_memory();
}
