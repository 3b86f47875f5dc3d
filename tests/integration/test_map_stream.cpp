// Map updates at 25 Hz while 4 clients replan: no request fails, and each reports the map version
// it planned on, one the publisher really sent.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

#include "bigha/core/map_generator.hpp"
#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;
using Clock = std::chrono::steady_clock;

namespace {

// The lower-left (south-west) cell of a size x size window of obstacle cells (inside a building), so patches
// there change versions without changing which paths exist.
std::pair<int, int> solid_window(const GridMap& g, int size) {
  for (int r = 0; r + size <= g.height; r += 2) {
    for (int c = 0; c + size <= g.width; c += 2) {
      bool solid = true;
      for (int y = r; y < r + size && solid; ++y) {
        for (int x = c; x < c + size && solid; ++x) solid = g.traversability[g.index(x, y)] == 0;
      }
      if (solid) return {c, r};
    }
  }
  return {-1, -1};
}

}  // namespace

TEST(MapStream, UpdatesAt25HzWhileFourClientsReplan) {
  DaemonProcess daemon(test_config("stream", 4, 16));
  Client publisher(test_client_options());
  ASSERT_TRUE(wait_for_daemon(publisher, "stream", 30));

  // A two-layer map: the city plus a flat elevation layer.
  GridMap map = generate_city_map(7);
  map.elevation_m.assign(map.traversability.size(), 0.0f);
  const uint64_t first = publisher.publish_map("stream", map, 1);
  ASSERT_TRUE(publisher.wait_for_map_version("stream", first, 20));
  const auto [col, row] = solid_window(map, 16);
  ASSERT_GE(col, 0);
  GridMap patch;
  patch.width = patch.height = 16;
  patch.traversability.assign(16 * 16, 0);
  patch.elevation_m.assign(16 * 16, 0.0f);

  std::mutex versions_mutex;
  std::set<uint64_t> published = {first};
  std::atomic<bool> stop{false};
  std::thread updates([&] {
    auto next = Clock::now();
    while (!stop) {
      next += std::chrono::milliseconds(40);  // 25 Hz
      for (auto& e : patch.elevation_m) e += 0.01f;  // a real change of the second layer
      const uint64_t v = publisher.publish_patch("stream", col, row, patch);
      {
        std::lock_guard lock(versions_mutex);
        published.insert(v);
      }
      std::this_thread::sleep_until(next);
    }
  });

  struct Result {
    RequestStatus status;
    std::string message;
    uint64_t version;
    uint64_t solution_version;
  };
  std::mutex results_mutex;
  std::vector<Result> results;
  std::vector<std::thread> clients;
  const auto until = Clock::now() + std::chrono::seconds(8);
  for (int i = 0; i < 4; ++i) {
    clients.emplace_back([&] {
      Client client(test_client_options());
      if (!wait_for_daemon(client, "stream", 20)) return;
      while (Clock::now() < until) {
        PlanRequest r = city_request("stream");
        r.min_map_version = first;
        r.options.max_expansions_per_direction = 30000;  // several plans per client in 8 s on a loaded machine
        const PlanOutcome& o = client.plan(r).wait();
        std::lock_guard lock(results_mutex);
        results.push_back({o.final_status.status, o.final_status.message, o.final_status.map_version,
                           o.solutions.empty() ? 0 : o.solutions.back().map_version});
      }
    });
  }
  for (auto& t : clients) t.join();
  stop = true;
  updates.join();

  ASSERT_GE(results.size(), 4u);
  std::set<uint64_t> used;
  for (const Result& r : results) {
    EXPECT_EQ(r.status, RequestStatus::kSucceeded) << r.message;
    EXPECT_GE(r.version, first);
    EXPECT_EQ(r.solution_version, r.version) << "solutions report the version of the request's snapshot";
    EXPECT_TRUE(published.count(r.version)) << "version " << r.version << " was never published";
    used.insert(r.version);
  }
  EXPECT_GE(published.size(), 100u) << "the publisher kept up 25 Hz for 8 s";
  // The daemon followed the stream: requests planned on more than one version.
  EXPECT_GE(used.size(), 2u);
  std::printf("%zu requests on %zu distinct map versions out of %zu published\n", results.size(), used.size(), published.size());
}
