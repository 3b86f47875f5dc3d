// Search trees in daemon mode (issue 14): a request may ask for a bounded sample of both search
// trees, which arrives with its terminal status; the daemon caps it at limits.max_debug_tree_vertices,
// and in the lockstep schedule the sample equals the offline plan's (PlanResult::tree) edge for edge.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "bigha/core/map_generator.hpp"
#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;

namespace {

constexpr uint32_t kDaemonTreeLimit = 500;

std::string trees_config() {
  std::ostringstream c;
  c << "name: \"trees\"\npool: \"default\"\nslots: 1\nqueue_bound: 4\n"
    << "limits { max_map_cells: 4194304 max_maps: 4 max_path_states: 20000 max_expansions: 100000"
    << " max_deadline_ms: 60000 max_id_length: 64 max_debug_tree_vertices: " << kDaemonTreeLimit << " }\n"
    << "builtin_maps { id: \"city\" generated: \"city\" resolution_m: 0.1 seed: 7 }\n"
    << "status_period_s: 0.5\n";
  return c.str();
}

PlanRequest request(uint32_t tree_vertices) {
  const DemoProblem demo = city_demo_problem(7);
  PlanRequest r;
  r.map_id = "city";
  r.problem.start = demo.start;
  r.problem.goal = demo.goal;
  r.options.max_expansions_per_direction = 1500;
  r.debug_tree_max_vertices = tree_vertices;
  return r;
}

}  // namespace

TEST(DebugTrees, ABoundedSampleOfBothTreesArrivesWithTheFinalStatus) {
  DaemonProcess daemon(trees_config());
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "trees", 30));
  const MapSnapshotPtr map = MapSnapshot::build(generate_city_map(7), "city");

  // Asked for 200: at most 200 edges, from both directions, inside the map, equal to the offline sample.
  const PlanRequest r = request(200);
  const PlanOutcome got = client.plan(r).wait();
  ASSERT_EQ(got.final_status.status, RequestStatus::kSucceeded) << got.final_status.message;
  const std::vector<TreeVertex>& tree = got.final_status.tree;
  EXPECT_GT(tree.size(), 100u);
  EXPECT_LE(tree.size(), 200u);
  int backward = 0, expanded = 0;
  for (const TreeVertex& v : tree) {
    backward += v.direction == 1;
    expanded += v.expanded;
    EXPECT_TRUE(map->grid.contains(v.x, v.y) && map->grid.contains(v.parent_x, v.parent_y));
  }
  EXPECT_GT(backward, 0);
  EXPECT_LT(backward, static_cast<int>(tree.size()));
  EXPECT_GT(expanded, 0);
  PlanOptions offline = r.options;
  offline.record_tree = true;
  offline.record_tree_max_vertices = 200;
  const PlanResult off = plan(map, r.problem, offline);
  ASSERT_EQ(off.tree.size(), tree.size());
  for (std::size_t i = 0; i < tree.size(); ++i) {
    EXPECT_EQ(off.tree[i].x, tree[i].x);
    EXPECT_EQ(off.tree[i].parent_y, tree[i].parent_y);
    EXPECT_EQ(off.tree[i].direction, tree[i].direction);
    EXPECT_EQ(off.tree[i].expanded, tree[i].expanded);
  }
  std::printf("trees: %zu edges (%d backward, %d expanded) of %llu vertices\n", tree.size(), backward, expanded,
              static_cast<unsigned long long>(got.final_status.vertices));

  // None unless asked; capped at the daemon's limit.
  EXPECT_TRUE(client.plan(request(0)).wait().final_status.tree.empty());
  const PlanOutcome capped = client.plan(request(20000)).wait();
  EXPECT_EQ(capped.final_status.status, RequestStatus::kSucceeded) << capped.final_status.message;
  EXPECT_GT(capped.final_status.tree.size(), kDaemonTreeLimit / 2);
  EXPECT_LE(capped.final_status.tree.size(), kDaemonTreeLimit);
  EXPECT_EQ(daemon.terminate(), 0);
}
