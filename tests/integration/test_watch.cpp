// Path-validity events (issue 24): a watched request's newest solution is re-validated on every map
// version the daemon applies and published on bigha/path_validity, for its requester only. The
// 10 ms bound (version applied to PathValidity written) is measured and printed, not asserted: the
// test asserts only that each event arrives within 10 s (a loaded CI machine), and waits 2 s for one
// that must not come.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bigha/core/map_generator.hpp"
#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kEventTimeout = std::chrono::seconds(10);  // for an event that must come
constexpr auto kAbsenceWait = std::chrono::seconds(2);    // for one that must not (the daemon answers in ms)

// A square patch of `side` cells, all obstacle (0) or all free (255).
GridMap square_patch(int side, uint8_t value) {
  GridMap p;
  p.width = p.height = side;
  p.traversability.assign(static_cast<std::size_t>(side) * side, value);
  return p;
}

// The cell under (x, y) m.
std::pair<int, int> cell_of(const GridMap& g, double x, double y) {
  return {static_cast<int>(std::floor((x - g.origin_x_m) / g.resolution_m)),
          static_cast<int>(std::floor((y - g.origin_y_m) / g.resolution_m))};
}

// The lower-left cell of a side x side window at least `clearance_m` from every state of the path.
std::pair<int, int> far_window(const GridMap& g, const std::vector<std::vector<double>>& path, int side, double clearance_m) {
  for (int r = 0; r + side <= g.height; r += side) {
    for (int c = 0; c + side <= g.width; c += side) {
      const double cx = g.origin_x_m + (c + side / 2.0) * g.resolution_m, cy = g.origin_y_m + (r + side / 2.0) * g.resolution_m;
      bool far = true;
      for (const auto& s : path) far = far && std::hypot(s[0] - cx, s[1] - cy) > clearance_m;
      if (far) return {c, r};
    }
  }
  return {-1, -1};
}

// The validity of map version `version`, waiting up to `wait`.
std::optional<PathValidity> validity_of(const PlanHandle& h, uint64_t version, Clock::duration wait = kEventTimeout) {
  const auto until = Clock::now() + wait;
  while (Clock::now() < until) {
    for (const auto& v : h.validities()) {
      if (v.map_version == version) return v;
    }
    h.wait_validities(h.validities().size(), std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

// A daemon, a client that publishes the city as map "watch" and has one watched request SUCCEEDED.
struct Watched {
  DaemonProcess daemon;
  Client client{test_client_options()};
  GridMap map = generate_city_map(7);
  PlanHandle handle;
  Solution best;

  explicit Watched(const std::string& limits = "")
      : daemon(test_config("watchd", 2, 8, false, "default", one_process_many_clients_limits(2, 8) + " " + limits)) {}

  void plan(bool watch = true) {
    ASSERT_TRUE(wait_for_daemon(client, "watchd", 30));
    const uint64_t v = client.publish_map("watch", map, 1);
    ASSERT_TRUE(client.wait_for_map_version("watch", v, 20));
    PlanRequest r = city_request("watch");
    r.watch = watch;
    handle = client.plan(r);
    const PlanOutcome& o = handle.wait();
    ASSERT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
    ASSERT_TRUE(o.best().has_value());
    best = *o.best();
    ASSERT_EQ(best.path_states_planned, best.path.size()) << "the path was not thinned: indices are the planned path's";
    ASSERT_GT(best.path.size(), 40u);
  }
};

}  // namespace

TEST(Watch, AnObstacleOnState30InvalidatesThePathAndAnUnrelatedPatchKeepsItValid) {
  Watched w;
  ASSERT_NO_FATAL_FAILURE(w.plan());
  const auto [fc, fr] = far_window(w.map, w.best.path, 4, 8.0);
  ASSERT_GE(fc, 0);

  // (b) Unrelated patches, after SUCCEEDED (the watch goes on): valid, each for its version. They also
  // measure the bound: check_ms is the daemon's time from the version's installation to the write.
  std::vector<double> check_ms, arrival_ms;
  for (int i = 0; i < 20; ++i) {
    const auto sent = Clock::now();
    const uint64_t v = w.client.publish_patch("watch", fc, fr, square_patch(4, i % 2 ? 0 : 255));
    const auto got = validity_of(w.handle, v);
    ASSERT_TRUE(got.has_value()) << "no PathValidity for map version " << v << " within 10 s";
    EXPECT_TRUE(got->valid) << got->reason;
    EXPECT_EQ(got->first_invalid_index, -1);
    EXPECT_EQ(got->sequence, w.best.sequence) << "the newest solution is the one checked";
    EXPECT_EQ(got->request_id, w.handle.request_id());
    check_ms.push_back(got->check_ms);
    arrival_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
  }
  std::printf("version applied -> PathValidity written (daemon's check_ms, %zu patches): p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
              check_ms.size(), percentile(check_ms, 0.5), percentile(check_ms, 0.99), percentile(check_ms, 1.0));
  std::printf("patch published -> PathValidity received by the client (includes the patch's trip and its application): "
              "p50 %.3f ms, p99 %.3f ms\n", percentile(arrival_ms, 0.5), percentile(arrival_ms, 0.99));

  // (a) An obstacle dropped on state 30: invalid, from a state at or before 30.
  const auto& s30 = w.best.path[30];
  const auto [c, r] = cell_of(w.map, s30[0], s30[1]);
  const uint64_t blocked = w.client.publish_patch("watch", c - 1, r - 1, square_patch(3, 0));
  const auto got = validity_of(w.handle, blocked);
  ASSERT_TRUE(got.has_value()) << "no PathValidity for map version " << blocked << " within 10 s";
  EXPECT_FALSE(got->valid);
  EXPECT_GE(got->first_invalid_index, 0);
  EXPECT_LE(got->first_invalid_index, 30) << got->reason;
  EXPECT_FALSE(got->reason.empty());
  std::printf("obstacle on state 30: invalid from state %d (%s), check_ms %.3f\n", got->first_invalid_index, got->reason.c_str(),
              got->check_ms);

  // Canceling the SUCCEEDED request ends the watch: no event for the next version.
  w.client.cancel(w.handle.request_id());
  // A cancel of an ended request sends no status: give the daemon time to take it (ms when idle) before
  // the patch, which travels on another topic and could overtake it.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const uint64_t after = w.client.publish_patch("watch", fc, fr, square_patch(4, 255));
  EXPECT_FALSE(validity_of(w.handle, after, kAbsenceWait).has_value()) << "the watch ended with the cancel";
}

TEST(Watch, ARequestWithoutWatchGetsNoValidity) {
  Watched w;
  ASSERT_NO_FATAL_FAILURE(w.plan(/*watch=*/false));
  const uint64_t ignored = w.client.ignored_answers();
  const auto [fc, fr] = far_window(w.map, w.best.path, 4, 8.0);
  ASSERT_GE(fc, 0);
  const uint64_t v = w.client.publish_patch("watch", fc, fr, square_patch(4, 0));
  ASSERT_TRUE(w.client.wait_for_map_version("watch", v, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(w.handle.validities().empty());
  EXPECT_EQ(w.client.ignored_answers(), ignored) << "no PathValidity reached this client at all";
}

TEST(Watch, AnotherParticipantNeitherSeesNorEndsTheWatch) {
  Watched w;
  Client other(test_client_options());
  ASSERT_TRUE(wait_for_daemon(other, "watchd", 30));
  ASSERT_NO_FATAL_FAILURE(w.plan());
  const uint64_t other_ignored = other.ignored_answers();
  // Another participant cancels the same request id: refused by the daemon, the watch goes on.
  other.cancel(w.handle.request_id());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto [fc, fr] = far_window(w.map, w.best.path, 4, 8.0);
  ASSERT_GE(fc, 0);
  const uint64_t v = w.client.publish_patch("watch", fc, fr, square_patch(4, 0));
  const auto got = validity_of(w.handle, v);
  ASSERT_TRUE(got.has_value()) << "the other participant's cancel ended the watch";
  EXPECT_TRUE(got->valid);
  // The other participant's content filter kept the sample out: its listener never saw it.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(other.ignored_answers(), other_ignored);
}

TEST(Watch, BeyondTheWatchLimitARequestIsRejectedNamingIt) {
  Watched w("max_watches_per_client: 1");
  ASSERT_NO_FATAL_FAILURE(w.plan());
  PlanRequest r = city_request("watch");
  r.watch = true;
  const PlanOutcome o = w.client.plan(r).wait();
  EXPECT_EQ(o.final_status.status, RequestStatus::kRejected);
  EXPECT_EQ(o.final_status.code, ErrorCode::kOverCapacity);
  EXPECT_NE(o.final_status.message.find("limits.max_watches_per_client"), std::string::npos) << o.final_status.message;
  // A replacement of the watched request takes the watch over at the limit.
  r.replaces = w.handle.request_id();
  PlanHandle replacement = w.client.plan(r);
  const PlanOutcome& ro = replacement.wait();
  EXPECT_EQ(ro.final_status.status, RequestStatus::kSucceeded) << ro.final_status.message;
  const auto [fc, fr] = far_window(w.map, w.best.path, 4, 8.0);
  ASSERT_GE(fc, 0);
  const uint64_t v = w.client.publish_patch("watch", fc, fr, square_patch(4, 0));
  EXPECT_TRUE(validity_of(replacement, v).has_value()) << "the replacement's path is watched";
  EXPECT_FALSE(validity_of(w.handle, v, kAbsenceWait).has_value()) << "the replaced request's watch ended";
}
