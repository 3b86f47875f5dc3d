// Fault: a map update that changes the map under a running plan. The plan finishes on its snapshot
// and says so (its status and solutions report the snapshot's version; the message names both).
#include <gtest/gtest.h>

#include "bigha/core/map_generator.hpp"
#include "daemon_process.hpp"
#include "fault_support.hpp"

using namespace bigha;
using namespace bigha::itest;

TEST(FaultMapUnderPlan, RunningPlanFinishesOnItsSnapshotAndSaysSo) {
  DaemonProcess daemon(test_config("snapshot", 1, 2));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "snapshot", 30));
  const GridMap map = walled_city_map();
  client.publish_map("moving", map, 1);
  ASSERT_TRUE(client.wait_for_map_version("moving", 1, 20));

  // A plan that runs until its deadline (the goal is walled in), then a patch that opens the wall
  // while it runs. 20 s, not the 1.5 s it was: on a loaded (or sanitized) machine publishing and
  // installing the patch can take longer than 1.5 s, and a plan that ended before it tests nothing.
  // It is canceled below once the patch is in, so the test does not wait for its deadline.
  std::atomic<bool> executing{false};
  PlanHandle h = client.plan(unreachable_request("moving", 20000), {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kExecuting) executing = true;
  });
  for (int i = 0; i < 500 && !executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(executing.load());
  const GridMap plain = generate_city_map(7);
  GridMap patch;
  patch.width = plain.width;
  patch.height = plain.height;
  patch.traversability = plain.traversability;  // the wall is gone in version 2
  const uint64_t v2 = client.publish_patch("moving", 0, 0, patch, /*wait_for_ack=*/true);
  ASSERT_EQ(v2, 2u);
  ASSERT_TRUE(client.wait_for_map_version("moving", 2, 10));
  ASSERT_FALSE(h.done()) << "the plan must still run when the patch is in, or this tests nothing";

  // It plans on for a while after the patch, about as long as the 1.5 s plan used to: a plan that
  // saw the patch could reach the opened goal. Then the cancel ends it: every terminal status,
  // CANCELED included, goes through the same finish that names the snapshot it was planned on.
  const PlanOutcome* o = h.wait_for(std::chrono::milliseconds(1500));
  if (o == nullptr) {
    client.cancel(h.request_id());
    o = h.wait_for(std::chrono::seconds(20));
  }
  ASSERT_NE(o, nullptr);
  EXPECT_TRUE(is_terminal(o->final_status.status));
  // On its snapshot the goal is walled in: success would mean the plan searched the patched map.
  EXPECT_NE(o->final_status.status, RequestStatus::kSucceeded) << o->final_status.message;
  EXPECT_EQ(o->final_status.map_version, 1u) << "the plan must end on the snapshot it started with";
  for (const auto& s : o->solutions) EXPECT_EQ(s.map_version, 1u);
  EXPECT_NE(o->final_status.message.find("snapshot of map 'moving' version 1"), std::string::npos) << o->final_status.message;
  EXPECT_NE(o->final_status.message.find("now at version 2"), std::string::npos) << o->final_status.message;
  std::printf("map under plan: %s: %s\n", std::string(to_string(o->final_status.status)).c_str(),
              o->final_status.message.c_str());

  // The next request plans on the new version, where the goal is reachable.
  PlanRequest next = unreachable_request("moving", 5000);
  next.min_map_version = 2;
  const PlanOutcome& after = client.plan(next).wait();
  EXPECT_EQ(after.final_status.map_version, 2u);
  EXPECT_EQ(after.final_status.status, RequestStatus::kSucceeded) << after.final_status.message;
}
