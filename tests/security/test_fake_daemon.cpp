// Attack class 3b: a fake daemon. Before: a fake daemon_status (idle, so the least loaded) captured
// requests, which then timed out. Now a client sends only to a daemon whose request reader matched
// its writer, binds each daemon name to the participant that claimed it first while that one is
// live, and the real daemon reports a second participant claiming its name.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

TEST(HostileDaemon, FakeDaemonStatusesCaptureNoRequest) {
  itest::DaemonProcess daemon(daemon_config("real"));
  Client victim(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(victim, "real", 30));
  HostilePeer impostor(itest::test_domain_id(), "impostor");
  ASSERT_TRUE(impostor.wait_matched(wire::kDaemonStatusTopic, 2, std::chrono::seconds(10)));  // the daemon's and the victim's readers
  std::atomic<bool> stop{false};
  // An idle daemon that has no request reader, and a claim on the real daemon's name.
  std::thread statuses([&] {
    while (!stop) {
      impostor.send(wire::kDaemonStatusTopic, raw_daemon_status("fake"));
      impostor.send(wire::kDaemonStatusTopic, raw_daemon_status("real"));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  bool saw_fake = false;
  for (const auto& d : victim.daemons(1)) saw_fake |= d.name == "fake";
  EXPECT_TRUE(saw_fake) << "the fake status is seen (plain mode cannot tell it from a daemon's)";

  for (int i = 0; i < 5; ++i) {
    const PlanOutcome outcome = victim.plan(quick_request()).wait();
    expect_served_once(outcome);
    EXPECT_EQ(outcome.final_status.daemon, "real") << "a request went to the fake daemon";
  }
  EXPECT_GT(victim.contested_daemon_names(), 0u) << "the claims on 'real' by the impostor were ignored";
  const DaemonInfo seen = fresh_status(victim, "real");
  EXPECT_TRUE(lists_refusal(seen, "this daemon's own name is claimed by a second participant", impostor.identity()));
  // Naming the fake daemon fails clearly instead of timing out.
  ClientOptions o = itest::test_client_options("fake");
  o.discovery_timeout_s = 2;
  Client misled(o);
  try {
    misled.plan(quick_request());
    ADD_FAILURE() << "a request was sent to a daemon without a request reader";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("none has a request reader and answer writers that matched"), std::string::npos) << e.what();
  }
  stop = true;
  statuses.join();
  EXPECT_EQ(daemon.terminate(), 0);
}
