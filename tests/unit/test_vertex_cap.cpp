// PlanOptions::max_vertices, the per-plan memory cap: the search stores at most about that many
// vertices and says so in its status; without a cap the same problem stores far more.
#include <gtest/gtest.h>

#include "bigha/core/map_io.hpp"
#include "bigha/core/planner.hpp"

namespace bigha {
namespace {

const MapSnapshotPtr& berlin() {
  static const MapSnapshotPtr m =
      MapSnapshot::build(load_map(std::string(BIGHA_DATA_DIR) + "/maps/street/Berlin_0_1024.map", 0.1), "berlin");
  return m;
}

PlanProblem authors_case() {
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = {94.5, 19.5, 2.828};
  p.goal = {38.7, 81.6, 0.632};
  return p;
}

// One expansion adds at most its successors after the check: the car's control set is small.
constexpr uint64_t kSlackPerDirection = 64;

TEST(VertexCap, EndsTheSearchWithItsOwnStatusBeforeASolution) {
  PlanOptions o;
  o.max_expansions_per_direction = 0;
  o.max_expansions_total = 60'000;
  o.max_vertices = 200;
  for (PlannerKind kind : {PlannerKind::kForward, PlannerKind::kBidirectional}) {
    o.planner = kind;
    const PlanResult r = plan(berlin(), authors_case(), o);
    EXPECT_EQ(r.status, PlanStatus::kVertexCap) << to_string(kind) << ": " << r.message;
    EXPECT_LE(r.vertices, o.max_vertices + 2 * kSlackPerDirection) << to_string(kind);
    EXPECT_NE(r.message.find("200 vertices"), std::string::npos) << r.message;
  }
}

TEST(VertexCap, KeepsTheSolutionsFoundBeforeIt) {
  PlanOptions o;
  o.max_expansions_per_direction = 0;
  o.max_expansions_total = 60'000;
  const PlanResult free_run = plan(berlin(), authors_case(), o);
  ASSERT_EQ(free_run.status, PlanStatus::kSolved) << free_run.message;

  // A cap well above what the first solution needs but below what the whole anytime run stores.
  o.max_vertices = free_run.vertices / 2;
  const PlanResult capped = plan(berlin(), authors_case(), o);
  ASSERT_EQ(capped.status, PlanStatus::kSolved) << capped.message;
  EXPECT_LE(capped.vertices, o.max_vertices + 2 * kSlackPerDirection);
  EXPECT_LT(capped.vertices, free_run.vertices);
  EXPECT_NE(capped.message.find("cap of"), std::string::npos) << "a capped success says so: " << capped.message;
  EXPECT_GE(capped.best->cost, free_run.best->cost) << "a shorter search cannot do better";
}

}  // namespace
}  // namespace bigha
