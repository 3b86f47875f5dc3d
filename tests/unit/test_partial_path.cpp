// Partial paths (PlanOptions::partial_path, planner.hpp): a plan that ends without a solution gives
// the drivable path from the exact start to a state at rest nearer the goal region, which passes the
// validator but for the goal test and is never a solution; a request without the flag gets none.
// Budgets are expansion counts, never clocks: the outcomes do not depend on the machine.
#include <gtest/gtest.h>

#include "bigha/core/collision.hpp"
#include "bigha/core/planner.hpp"
#include "collect_solutions.hpp"
#include "model_fixtures.hpp"

namespace bigha {
namespace {

using model_test::blocks_map;
using testing::Collected;
using testing::solve;

// Across the blocks map, far more than a few hundred expansions away.
PlanProblem across(const std::string& model) {
  PlanProblem p;
  p.model = model;
  p.start = {8, 8, 0};
  p.goal = {92, 92, kPi / 2};
  if (model == "point2d") p.start.resize(2), p.goal.resize(2);
  if (model == "kinodynamic_car") p.start.push_back(0), p.goal.push_back(0);
  return p;
}

PlanOptions small_budget(bool partial) {
  PlanOptions o;
  o.max_expansions_per_direction = 300;
  o.partial_path = partial;
  return o;
}

void expect_partial_path(const MapSnapshotPtr& map, const PlanProblem& p, const Collected& c) {
  const PlanResult& r = c.result;
  ASSERT_EQ(r.status, PlanStatus::kNoPathInBudget) << r.message;
  ASSERT_TRUE(r.partial) << r.partial_reason;
  EXPECT_TRUE(r.partial_reason.empty());
  const PlanPartialPath& q = *r.partial;
  ASSERT_GE(q.path.size(), 2u);
  EXPECT_EQ(q.path.front(), p.start);  // the exact start, bit for bit
  EXPECT_EQ(validate_partial_path(map, p, q), "");
  // The goal region is not reached, so it is not a solution (the full validator says so too).
  PlanSolutionEvent as_solution;
  as_solution.path = q.path;
  as_solution.times_s = q.times_s;
  as_solution.pieces = q.pieces;
  as_solution.cost = q.cost;
  EXPECT_NE(validate_solution(map, p, as_solution).find("not in the goal region"), std::string::npos);
  EXPECT_LT(q.heuristic_to_goal, q.heuristic_start);
  EXPECT_GT(q.cost, 0);
  EXPECT_TRUE(q.executable);
  // Never counted as a solution.
  EXPECT_EQ(r.solutions, 0u);
  EXPECT_FALSE(r.best);
  EXPECT_TRUE(c.events.empty());
}

TEST(PartialPath, KinematicCarGetsADrivablePathNearerTheGoal) {
  const PlanProblem p = across("kinematic_car");
  const Collected c = solve(blocks_map(), p, small_budget(true));
  expect_partial_path(blocks_map(), p, c);
  EXPECT_EQ(c.result.partial->braking_states, 0u);  // no speed in the state: it stops where it is
}

TEST(PartialPath, ForwardPlannerAndPoint2dToo) {
  PlanProblem p = across("point2d");
  PlanOptions o = small_budget(true);
  o.planner = PlannerKind::kForward;
  expect_partial_path(blocks_map(), p, solve(blocks_map(), p, o));
}

TEST(PartialPath, WithoutTheFlagThereIsNoneAndTheSearchIsTheSame) {
  const PlanProblem p = across("kinematic_car");
  const Collected with = solve(blocks_map(), p, small_budget(true));
  const Collected without = solve(blocks_map(), p, small_budget(false));
  EXPECT_FALSE(without.result.partial);
  EXPECT_TRUE(without.result.partial_reason.empty());
  // The flag changes nothing of the plan itself (lockstep: deterministic).
  EXPECT_EQ(with.result.status, without.result.status);
  EXPECT_EQ(with.result.solutions, without.result.solutions);
  EXPECT_EQ(with.result.expansions_forward, without.result.expansions_forward);
  EXPECT_EQ(with.result.expansions_backward, without.result.expansions_backward);
  EXPECT_EQ(with.result.vertices, without.result.vertices);
}

TEST(PartialPath, KinodynamicCarEndsAtRestCollisionFree) {
  const MapSnapshotPtr map = blocks_map();
  const PlanProblem p = across("kinodynamic_car");
  const Collected c = solve(map, p, small_budget(true));
  expect_partial_path(map, p, c);
  const PlanPartialPath& q = *c.result.partial;
  EXPECT_EQ(q.path.back()[3], 0.0);  // speed at the end: at rest exactly
  // The branch ends moving and the braking motion, one connection piece, brings the car to rest.
  EXPECT_GT(q.braking_states, 0u);
  ASSERT_FALSE(q.pieces.empty());
  EXPECT_EQ(q.pieces.back().kind, PieceKind::kConnection);
  EXPECT_NE(q.path[q.path.size() - 1 - q.braking_states][3], 0.0);
  const ExactCollisionChecker exact(map, p.footprint);
  for (std::size_t i = 0; i < q.path.size(); ++i) {
    ASSERT_TRUE(exact.is_free(q.path[i][0], q.path[i][1], q.path[i][2])) << "state " << i;
  }
  // A path cut before the braking ends moving: refused.
  PlanPartialPath cut = q;
  cut.path.resize(q.path.size() - q.braking_states);
  cut.times_s.resize(cut.path.size());
  cut.cost -= q.pieces.back().cost;
  cut.pieces.pop_back();
  EXPECT_NE(validate_partial_path(map, p, cut).find("not at rest"), std::string::npos);
}

TEST(PartialPath, BackwardPlannerHasNoTreeFromTheStart) {
  const PlanProblem p = across("kinematic_car");
  PlanOptions o = small_budget(true);
  o.planner = PlannerKind::kBackward;
  const Collected c = solve(blocks_map(), p, o);
  EXPECT_EQ(c.result.status, PlanStatus::kNoPathInBudget);
  EXPECT_FALSE(c.result.partial);
  EXPECT_NE(c.result.partial_reason.find("backward"), std::string::npos) << c.result.partial_reason;
}

TEST(PartialPath, ASolvedPlanHasNone) {
  PlanProblem p = across("kinematic_car");
  p.goal = {20, 8, 0};
  PlanOptions o = small_budget(true);
  o.max_expansions_per_direction = 5000;
  const Collected c = solve(blocks_map(), p, o);
  ASSERT_EQ(c.result.status, PlanStatus::kSolved) << c.result.message;
  EXPECT_FALSE(c.result.partial);
  EXPECT_NE(c.result.partial_reason.find("solved"), std::string::npos) << c.result.partial_reason;
}

}  // namespace
}  // namespace bigha
