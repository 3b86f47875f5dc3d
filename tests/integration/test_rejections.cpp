// Every bad input is REJECTED with its own error code, and the daemon keeps serving.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <cmath>
#include <limits>

#include "bigha/core/map_generator.hpp"
#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;

namespace {

// An obstacle cell of the generated city, for poses in collision.
std::vector<double> pose_in_a_building() {
  const GridMap city = generate_city_map(7);
  for (int r = 0; r < city.height; ++r) {
    for (int c = 0; c < city.width; ++c) {
      if (city.traversability[city.index(c, r)] == 0) return {city.x_of(c), city.y_of(r), 0.0};
    }
  }
  return {};
}

struct BadCase {
  std::string name;
  std::function<void(PlanRequest&)> spoil;
  ErrorCode code;
};

}  // namespace

class Rejections : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    daemon_ = new DaemonProcess(test_config("rejections", 1, 1));
    client_ = new Client(test_client_options());
    ASSERT_TRUE(wait_for_daemon(*client_, "rejections", 30));
  }
  static void TearDownTestSuite() {
    delete client_;
    EXPECT_EQ(daemon_->terminate(), 0);
    delete daemon_;
  }
  static DaemonProcess* daemon_;
  static Client* client_;
};
DaemonProcess* Rejections::daemon_ = nullptr;
Client* Rejections::client_ = nullptr;

TEST_F(Rejections, EachBadInputGetsItsCodeAndTheDaemonKeepsServing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> wall = pose_in_a_building();
  ASSERT_FALSE(wall.empty());
  const std::vector<BadCase> cases = {
      {"start outside", [](PlanRequest& r) { r.problem.start[0] = -5; }, ErrorCode::kStartOutsideMap},
      {"goal outside", [](PlanRequest& r) { r.problem.goal[1] = 1e6; }, ErrorCode::kGoalOutsideMap},
      {"start in collision", [&](PlanRequest& r) { r.problem.start = wall; }, ErrorCode::kStartInCollision},
      {"goal in collision", [&](PlanRequest& r) { r.problem.goal = wall; }, ErrorCode::kGoalInCollision},
      {"unknown map", [](PlanRequest& r) { r.map_id = "atlantis"; }, ErrorCode::kUnknownMap},
      {"stale map", [](PlanRequest& r) { r.min_map_version = 99; }, ErrorCode::kStaleMap},
      {"unknown model", [](PlanRequest& r) { r.problem.model = "submarine"; }, ErrorCode::kUnknownModel},
      {"NaN start", [&](PlanRequest& r) { r.problem.start[2] = nan; }, ErrorCode::kInvalidState},
      {"infinite goal", [](PlanRequest& r) { r.problem.goal[0] = INFINITY; }, ErrorCode::kInvalidState},
      {"wrong state size", [](PlanRequest& r) { r.problem.start.push_back(1); }, ErrorCode::kInvalidState},
      {"negative deadline", [](PlanRequest& r) { r.options.deadline_ms = -1; }, ErrorCode::kInvalidRequest},
      {"huge deadline", [](PlanRequest& r) { r.options.deadline_ms = 1e9; }, ErrorCode::kInvalidRequest},
      {"budget over the limit", [](PlanRequest& r) { r.options.max_expansions_per_direction = 1ull << 40; }, ErrorCode::kInvalidRequest},
      {"zero tolerance", [](PlanRequest& r) { r.problem.tolerance.heading_rad = 0; }, ErrorCode::kInvalidTolerance},
      {"negative footprint", [](PlanRequest& r) { r.problem.footprint.width_m = -1; }, ErrorCode::kInvalidFootprint},
      {"lcr of the wrong size", [](PlanRequest& r) { r.options.lcr = {1, 1}; }, ErrorCode::kInvalidOption},
      {"too many levels", [](PlanRequest& r) { r.options.num_levels = 17; }, ErrorCode::kInvalidOption},
      {"hastar both ways", [](PlanRequest& r) { r.options.variant = SearchVariant::kHybridAStar; }, ErrorCode::kInvalidOption},
      {"goal samples", [](PlanRequest& r) { r.options.goal_samples = 255; }, ErrorCode::kInvalidOption},
      {"negative start tolerance", [](PlanRequest& r) { r.problem.start_tolerance.along_track_m = -1; }, ErrorCode::kInvalidTolerance},
      {"NaN start tolerance", [&](PlanRequest& r) { r.problem.start_tolerance.speed_mps = nan; }, ErrorCode::kInvalidTolerance},
      // The wire carries 64 characters; this daemon's limits.max_id_length is 48.
      {"map id longer than the daemon allows", [](PlanRequest& r) { r.map_id = std::string(60, 'x'); }, ErrorCode::kInvalidRequest},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    PlanRequest r = city_request();
    c.spoil(r);
    const PlanHandle handle = client_->plan(r);  // kept: the outcome lives in the handle's state
    const PlanOutcome* outcome = handle.wait_for(std::chrono::seconds(10));
    ASSERT_NE(outcome, nullptr);
    EXPECT_EQ(outcome->final_status.status, RequestStatus::kRejected) << outcome->final_status.message;
    EXPECT_EQ(outcome->final_status.code, c.code) << to_string(outcome->final_status.code) << ": " << outcome->final_status.message;
    EXPECT_FALSE(outcome->final_status.message.empty());
    EXPECT_TRUE(outcome->solutions.empty());
    ASSERT_EQ(outcome->statuses.size(), 1u) << "a rejected request gets exactly one status";
  }
  // Ids the wire cannot carry are refused by the client itself.
  PlanRequest too_long = city_request();
  too_long.request_id = std::string(500, 'x');
  EXPECT_THROW(client_->plan(too_long), ClientError);
  // Still serving.
  const PlanOutcome& good = client_->plan(city_request()).wait();
  EXPECT_EQ(good.final_status.status, RequestStatus::kSucceeded) << good.final_status.message;
}

TEST_F(Rejections, NoPathWithinATinyBudgetIsAborted) {
  PlanRequest r = city_request();
  r.options.max_expansions_per_direction = 10;
  const PlanOutcome& outcome = client_->plan(r).wait();
  EXPECT_EQ(outcome.final_status.status, RequestStatus::kAborted);
  EXPECT_EQ(outcome.final_status.code, ErrorCode::kNoPathInBudget) << outcome.final_status.message;
}

TEST_F(Rejections, BeyondSlotsAndQueueIsOverCapacity) {
  // One slot and a queue of one: the third long request at once is refused.
  PlanRequest slow = city_request();
  slow.problem.tolerance = {0.001, 0.001, 0.0001, 1e9};
  slow.options.max_expansions_per_direction = 5000000;
  slow.options.deadline_ms = 20000;
  // Each request is sent once the previous one is where the test needs it (a executing, b queued),
  // so a busy machine cannot reorder them.
  std::atomic<bool> a_executing{false}, b_accepted{false};
  PlanHandle a = client_->plan(slow, {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kExecuting) a_executing = true;
  });
  for (int i = 0; i < 1000 && !a_executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(a_executing);
  PlanHandle b = client_->plan(slow, {}, [&](const StatusUpdate& u) {
    if (u.status == RequestStatus::kAccepted) b_accepted = true;
  });
  for (int i = 0; i < 1000 && !b_accepted; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(b_accepted);
  PlanHandle c = client_->plan(slow);
  const PlanOutcome* refused = c.wait_for(std::chrono::seconds(10));
  ASSERT_NE(refused, nullptr);
  EXPECT_EQ(refused->final_status.status, RequestStatus::kRejected);
  EXPECT_EQ(refused->final_status.code, ErrorCode::kOverCapacity) << refused->final_status.message;
  client_->cancel(a.request_id());
  client_->cancel(b.request_id());
  EXPECT_EQ(a.wait().final_status.status, RequestStatus::kCanceled);
  EXPECT_EQ(b.wait().final_status.status, RequestStatus::kCanceled);
  // The slot is free again.
  const PlanOutcome& good = client_->plan(city_request()).wait();
  EXPECT_EQ(good.final_status.status, RequestStatus::kSucceeded) << good.final_status.message;
}

TEST_F(Rejections, MapUpdatesTheDaemonDropsAreReportedWithTheReason) {
  // 2100 x 2100 cells: valid, but over this daemon's limits.max_map_cells = 4194304 (2048 x 2048),
  // which its status says: the client refuses to send it.
  GridMap huge;
  huge.width = huge.height = 2100;
  huge.resolution_m = 0.1;
  huge.traversability.assign(static_cast<std::size_t>(huge.width) * huge.height, 255);
  try {
    client_->publish_map("huge", huge, 1);
    ADD_FAILURE() << "a map over the daemon's limit was sent";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("limits.max_map_cells = 4194304"), std::string::npos) << e.what();
  }

  // A map over what one identity may own (limits.max_maps_per_owner, here 8 / 4 = 2): the daemon
  // drops it and says why in its status, which wait_for_map_version reports.
  GridMap small;
  small.width = small.height = 50;
  small.resolution_m = 0.1;
  small.traversability.assign(2500, 255);
  ASSERT_TRUE(client_->wait_for_map_version("small", client_->publish_map("small", small, 5), 20));
  ASSERT_TRUE(client_->wait_for_map_version("second", client_->publish_map("second", small), 20));
  const uint64_t third = client_->publish_map("third", small);
  std::string why;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(client_->wait_for_map_version("third", third, 20, &why));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10)
      << "the refusal should arrive with the next daemon status, not at the timeout";
  EXPECT_NE(why.find("limits.max_maps_per_owner = 2"), std::string::npos) << why;
  EXPECT_NE(why.find("rejections"), std::string::npos) << "names the daemon: " << why;
  // Versions only advance: the client refuses 3 after 5 itself.
  EXPECT_THROW(client_->publish_map("small", small, 3), ClientError);

  // Another identity cannot take the map over: its client refuses at once, naming the owner.
  Client other(test_client_options());
  ASSERT_TRUE(wait_for_daemon(other, "rejections", 30));
  try {
    other.publish_map("small", small, 6);
    ADD_FAILURE() << "another client published over a map it does not own";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to " + client_->identity()), std::string::npos) << e.what();
  }
}
