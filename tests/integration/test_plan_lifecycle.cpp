// A request on a shipped map: ACCEPTED, EXECUTING, solutions with valid paths, SUCCEEDED; and a clean
// shutdown that ends a running request as ABORTED.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_io.hpp"
#include "daemon_process.hpp"
#include "fault_support.hpp"

using namespace bigha;
using namespace bigha::itest;

namespace {

PlanRequest berlin_request() {
  // A test case of the IGHA* authors on Berlin_0_1024 at 0.1 m/cell (shared/data/README.md).
  PlanRequest r;
  r.map_id = "berlin";
  r.problem.model = "kinematic_car";
  r.problem.start = {94.5, 82.9, -2.828};
  r.problem.goal = {38.7, 20.8, -0.632};
  r.options.max_expansions_per_direction = 500000;
  r.options.deadline_ms = 30000;
  return r;
}

}  // namespace

TEST(PlanLifecycle, RequestOnShippedMapSucceedsWithValidPaths) {
  DaemonProcess daemon(test_config("lifecycle", 2, 4, /*berlin=*/true));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "lifecycle", 30)) << "bighad did not come up";

  const PlanRequest request = berlin_request();
  PlanHandle handle = client.plan(request);
  const PlanOutcome* outcome = handle.wait_for(std::chrono::seconds(45));
  ASSERT_NE(outcome, nullptr) << "no terminal status within 45 s";
  ASSERT_EQ(outcome->final_status.status, RequestStatus::kSucceeded) << outcome->final_status.message;
  ASSERT_GE(outcome->statuses.size(), 3u);
  EXPECT_EQ(outcome->statuses[0], RequestStatus::kAccepted);
  EXPECT_EQ(outcome->statuses[1], RequestStatus::kExecuting);
  EXPECT_EQ(outcome->final_status.daemon, "lifecycle");
  EXPECT_EQ(outcome->final_status.map_version, 1u);
  ASSERT_GE(outcome->solutions.size(), 1u);
  EXPECT_EQ(outcome->solutions.size() + outcome->final_status.solutions_dropped, outcome->final_status.solutions);
  EXPECT_EQ(outcome->solutions_after_terminal, 0u);

  // Every path starts at the start, ends in the goal region and is collision free on the same map.
  const MapSnapshotPtr map = MapSnapshot::build(load_map(std::string(BIGHA_DATA_DIR) + "/maps/street/Berlin_0_1024.map", 0.1));
  const FastCollisionChecker checker(map, request.problem.footprint);
  double previous_cost = INFINITY;
  for (const Solution& s : outcome->solutions) {
    SCOPED_TRACE("solution " + std::to_string(s.sequence));
    EXPECT_EQ(s.map_version, 1u);
    EXPECT_LE(s.cost, previous_cost + 1e-9) << "anytime costs must not increase";
    previous_cost = s.cost;
    ASSERT_GE(s.path.size(), 2u);
    ASSERT_EQ(s.times_s.size(), s.path.size());
    EXPECT_EQ(s.path_states_planned, s.path.size()) << "below limits.max_path_states nothing is thinned";
    // The search stores vertex states in single precision: a start such as y = 82.9 comes back as the
    // nearest float (82.9000015), 1.5e-6 m off (the image-frame 19.5 was a float exactly).
    EXPECT_NEAR(s.path.front()[0], request.problem.start[0], 1e-4);
    EXPECT_NEAR(s.path.front()[1], request.problem.start[1], 1e-4);
    const auto& end = s.path.back();
    const double dx = end[0] - request.problem.goal[0], dy = end[1] - request.problem.goal[1];
    const double heading = request.problem.goal[2];
    EXPECT_LE(std::abs(dx * std::cos(heading) + dy * std::sin(heading)), request.problem.tolerance.along_track_m + 1e-6);
    EXPECT_LE(std::abs(-dx * std::sin(heading) + dy * std::cos(heading)), request.problem.tolerance.cross_track_m + 1e-6);
    EXPECT_LE(std::abs(wrap_angle(end[2] - heading)), request.problem.tolerance.heading_rad + 1e-6);
    // The whole validator on what the wire carried (states, times, pieces): a drivable path.
    EXPECT_TRUE(s.executable);
    EXPECT_FALSE(s.pieces.empty());
    EXPECT_EQ(validate_solution(map, request.problem, as_plan_event(s)), "");
    for (std::size_t i = 0; i < s.path.size(); ++i) {
      ASSERT_EQ(s.path[i].size(), 3u);
      ASSERT_TRUE(checker.is_free(s.path[i][0], s.path[i][1], s.path[i][2])) << "state " << i << " collides";
      if (i > 0) {
        EXPECT_GE(s.times_s[i], s.times_s[i - 1]);
      }
    }
  }
  EXPECT_EQ(daemon.terminate(), 0);
}

// options.partial_path on a budget too small for a solution: ABORTED with NO_PATH_IN_BUDGET and no
// solution, but a partial path from the exact start that the validator passes without the goal test
// and that ends at rest; the same request without the flag gets none.
TEST(PlanLifecycle, APartialPathComesOnlyWhenAskedAndIsNoSolution) {
  DaemonProcess daemon(test_config("partial", 1, 4));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "partial", 30)) << "bighad did not come up";
  PlanRequest request = city_request("city");
  request.problem.model = "kinodynamic_car";
  request.problem.start.resize(4, 0.0);
  request.problem.goal.resize(4, 0.0);
  request.options.max_expansions_per_direction = 30;
  request.options.partial_path = true;
  const PlanOutcome asked = client.plan(request).wait();
  ASSERT_EQ(asked.final_status.status, RequestStatus::kAborted) << asked.final_status.message;
  EXPECT_EQ(asked.final_status.code, ErrorCode::kNoPathInBudget);
  EXPECT_EQ(asked.final_status.solutions, 0u);
  EXPECT_TRUE(asked.solutions.empty());
  EXPECT_TRUE(asked.final_status.partial_sent);
  ASSERT_TRUE(asked.partial.has_value());
  const Solution& p = *asked.partial;
  EXPECT_FALSE(p.reaches_goal);
  EXPECT_EQ(p.sequence, 0u);
  ASSERT_GE(p.path.size(), 2u);
  EXPECT_NEAR(p.path.front()[0], request.problem.start[0], 1e-4);  // float vertex states, as above
  EXPECT_NEAR(p.path.front()[1], request.problem.start[1], 1e-4);
  EXPECT_EQ(p.path.back()[3], 0.0) << "a partial path ends at rest";
  const MapSnapshotPtr map = MapSnapshot::build(generate_city_map(7), "city", 1);
  EXPECT_EQ(validate_partial_path(map, request.problem, as_partial_path(p)), "");
  EXPECT_NE(validate_solution(map, request.problem, as_plan_event(p)), "") << "it must not pass as a solution";

  request.options.partial_path = false;
  const PlanOutcome plain = client.plan(request).wait();
  EXPECT_EQ(plain.final_status.status, RequestStatus::kAborted);
  EXPECT_FALSE(plain.final_status.partial_sent);
  EXPECT_FALSE(plain.partial.has_value());
  EXPECT_EQ(daemon.terminate(), 0);
}

// A request without a status is written again (ClientOptions::resend_after_s): here the daemon is
// stopped (SIGSTOP) while the client waits, so every copy arrives once it resumes; the first is
// served, the others are duplicates of an active request and ignored: one terminal status, one set
// of solutions. (A copy that replaces a lost one is what security.id_flood needs.)
TEST(PlanLifecycle, ARequestWrittenAgainIsServedOnce) {
  DaemonProcess daemon(test_config("resend", 1, 4));
  ClientOptions o = test_client_options();
  o.resend_after_s = 0.3;
  // Longer than the stop: a daemon that resumes after more than the client's lease drops it, and Fast
  // DDS 2.9.1 never matches them again (docs/WIRE.md, "A client dropped by a stalled daemon stays deaf").
  o.lease_s = 10;
  Client client(o);
  ASSERT_TRUE(wait_for_daemon(client, "resend", 30)) << "bighad did not come up";
  PlanRequest request = city_request("city");
  request.options.max_expansions_per_direction = 3000;
  ASSERT_EQ(::kill(daemon.pid(), SIGSTOP), 0);
  PlanHandle handle = client.plan(request);
  const PlanOutcome* early = handle.wait_for(std::chrono::milliseconds(1500));  // resends at 0.3 s and 0.9 s
  ASSERT_EQ(::kill(daemon.pid(), SIGCONT), 0);
  EXPECT_EQ(early, nullptr) << "answered by a stopped daemon?";
  const PlanOutcome& out = handle.wait();
  EXPECT_GE(out.resends, 2u);
  EXPECT_EQ(out.final_status.status, RequestStatus::kSucceeded) << out.final_status.message;
  int terminal = 0, accepted = 0;
  for (RequestStatus st : out.statuses) {
    terminal += is_terminal(st) ? 1 : 0;
    accepted += st == RequestStatus::kAccepted ? 1 : 0;
  }
  EXPECT_EQ(terminal, 1);
  EXPECT_EQ(accepted, 1) << "the copies were not planned again";
  EXPECT_EQ(out.solutions.size() + out.final_status.solutions_dropped, out.final_status.solutions);
  EXPECT_EQ(daemon.terminate(), 0);
}

TEST(PlanLifecycle, DaemonStatusListsMapsAndCountsRequests) {
  DaemonProcess daemon(test_config("lifecycle-status", 1, 2));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "lifecycle-status", 30));
  const PlanOutcome& outcome = client.plan(city_request()).wait();
  EXPECT_EQ(outcome.final_status.status, RequestStatus::kSucceeded) << outcome.final_status.message;
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  auto daemons = client.daemons(2);
  ASSERT_EQ(daemons.size(), 1u);
  EXPECT_EQ(daemons[0].name, "lifecycle-status");
  EXPECT_EQ(daemons[0].slots, 1u);
  EXPECT_GE(daemons[0].requests_total, 1u);
  ASSERT_EQ(daemons[0].maps.size(), 1u);
  EXPECT_EQ(daemons[0].maps[0].id, "city");
  EXPECT_EQ(daemons[0].maps[0].version, 1u);
}

TEST(PlanLifecycle, SigtermAbortsRunningRequestsAndExits) {
  DaemonProcess daemon(test_config("lifecycle-stop", 1, 2));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "lifecycle-stop", 30));
  // A walled-in goal: the search runs until its deadline, however fast the planner gets (a merely
  // tight goal tolerance is now solved in about 20 ms).
  client.publish_map("walled", walled_city_map(), 1);
  ASSERT_TRUE(client.wait_for_map_version("walled", 1, 20));
  PlanRequest request = unreachable_request("walled", 50000);
  std::atomic<bool> executing{false};
  PlanHandle handle = client.plan(request, {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kExecuting) executing = true;
  });
  for (int i = 0; i < 500 && !executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(executing.load());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(daemon.terminate(std::chrono::seconds(10)), 0) << "bighad must exit cleanly on SIGTERM";
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  const PlanOutcome* outcome = handle.wait_for(std::chrono::seconds(5));
  ASSERT_NE(outcome, nullptr);
  EXPECT_EQ(outcome->final_status.status, RequestStatus::kAborted);
  EXPECT_NE(outcome->final_status.message.find("SIGTERM"), std::string::npos) << outcome->final_status.message;
}
