// Warm start (PlanProblem::previous, search/warm_start.hpp): the previous path, joined to the start and
// validated on the plan's map, is solution 0 (source kPrevious) before any expansion, at the
// validator's cost; the searches only report paths cheaper than (1 - margin) times it; a blocked,
// unconnected or goal-missing path is not emitted and PlanResult::warm_start says why.
#include <gtest/gtest.h>

#include <regex>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/core/search/path_validator.hpp"
#include "collect_solutions.hpp"
#include "real_maps.hpp"

namespace bigha {
namespace {

const GridMap& city_grid() {
  static const GridMap g = generate_city_map(7);
  return g;
}
const MapSnapshotPtr& city() {
  static const MapSnapshotPtr m = MapSnapshot::build(city_grid(), "city");
  return m;
}

PlanProblem city_problem() {
  const DemoProblem d = city_demo_problem(7);
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = d.start;
  p.goal = d.goal;
  p.start.resize(3, 0.0);
  p.goal.resize(3, 0.0);
  return p;
}

PlanOptions options(PlannerKind planner = PlannerKind::kBidirectional, Schedule schedule = Schedule::kLockstep) {
  PlanOptions o;
  o.planner = planner;
  o.schedule = schedule;
  o.max_expansions_per_direction = 3000;
  return o;
}

using testing::Collected;
using testing::solve;

PreviousPath previous_of(const PlanSolutionEvent& e) { return PreviousPath{e.path, e.times_s}; }

// The best path of the plain city problem (Bi-IGHA*, lockstep: deterministic): the warm path of these
// tests, edges and an exact connection.
const PlanSolutionEvent& city_best() {
  static const PlanSolutionEvent best = [] {
    const Collected c = solve(city(), city_problem(), options());
    EXPECT_EQ(c.result.status, PlanStatus::kSolved) << c.result.message;
    return *c.result.best;
  }();
  return best;
}

// The validator's own recomputed cost of an emitted kinematic-car path.
double recomputed_cost(const MapSnapshotPtr& map, const PlanProblem& p, const PlanSolutionEvent& e) {
  const KinematicCar car(map, p.footprint, {p.start[0], p.start[1], p.start[2]}, {p.goal[0], p.goal[1], p.goal[2]},
                         p.tolerance);
  PlannedPath<KinematicCar::State> path;
  for (const auto& s : e.path) path.states.push_back({s[0], s[1], s[2]});
  path.times_s = e.times_s;
  path.pieces = e.pieces;
  path.cost = e.cost;
  path.executable = e.executable;
  const PathValidation v = validate_path(car, map, path);
  EXPECT_TRUE(v.ok) << v.message;
  return v.recomputed_cost;
}

// Solution 0 is the previous path, before any expansion, at the validator's cost; every later one
// beats it by the margin; the plan never ends above it.
void expect_warm_solution_zero(const MapSnapshotPtr& map, const PlanProblem& p, const PlanOptions& o, const Collected& c) {
  ASSERT_TRUE(c.result.warm_start_emitted) << c.result.warm_start;
  ASSERT_FALSE(c.events.empty());
  const PlanSolutionEvent& e0 = c.events[0];
  EXPECT_EQ(e0.sequence, 0u);
  EXPECT_EQ(e0.source, SolutionSource::kPrevious);
  EXPECT_EQ(e0.expansions_forward + e0.expansions_backward, 0u);
  EXPECT_EQ(e0.path.front(), p.start);
  EXPECT_DOUBLE_EQ(e0.cost, recomputed_cost(map, p, e0));
  EXPECT_EQ(validate_solution(map, p, e0), "");
  for (std::size_t i = 1; i < c.events.size(); ++i) {
    EXPECT_NE(c.events[i].source, SolutionSource::kPrevious);
    EXPECT_LT(c.events[i].cost, (1.0 - o.warm_start_margin) * e0.cost) << "solution " << i;
  }
  ASSERT_EQ(c.result.status, PlanStatus::kSolved);
  ASSERT_TRUE(c.result.best);
  EXPECT_LE(c.result.best->cost, e0.cost);
  EXPECT_EQ(c.result.best->source == SolutionSource::kPrevious, c.events.size() == 1) << c.result.warm_start;
}

TEST(WarmStart, PreviousPathIsSolutionZeroInEveryPlannerAndSchedule) {
  const PlanSolutionEvent& best = city_best();
  PlanProblem p = city_problem();
  p.previous = previous_of(best);
  const std::pair<PlannerKind, Schedule> runs[] = {{PlannerKind::kForward, Schedule::kLockstep},
                                                   {PlannerKind::kBackward, Schedule::kLockstep},
                                                   {PlannerKind::kBidirectional, Schedule::kLockstep},
                                                   {PlannerKind::kBidirectional, Schedule::kThreads}};
  for (const auto& [planner, schedule] : runs) {
    SCOPED_TRACE(std::string(to_string(planner)) + " " + std::string(to_string(schedule)));
    const PlanOptions o = options(planner, schedule);
    const Collected c = solve(city(), p, o);
    expect_warm_solution_zero(city(), p, o, c);
    // The same motions, re-integrated: the same cost as the path it came from.
    EXPECT_NEAR(c.events[0].cost, best.cost, 1e-9 * best.cost);
    EXPECT_EQ(c.events[0].path.size(), best.path.size());
    EXPECT_NE(c.result.warm_start.find("the start is its state 0"), std::string::npos) << c.result.warm_start;
  }
}

TEST(WarmStart, MarginDecidesWhatReplacesThePreviousPath) {
  // A poorer previous path: Bi-IGHA*'s first solution.
  PlanOptions first = options();
  const Collected rough = solve(city(), city_problem(), first);
  ASSERT_GE(rough.events.size(), 2u) << "the city problem needs an improving anytime sequence for this test";
  PlanProblem p = city_problem();
  p.previous = previous_of(rough.events.front());
  const double c0 = rough.events.front().cost;
  for (double margin : {0.0, 0.05, 0.99}) {
    SCOPED_TRACE(margin);
    PlanOptions o = options(PlannerKind::kBidirectional);
    o.warm_start_margin = margin;
    const Collected c = solve(city(), p, o);
    expect_warm_solution_zero(city(), p, o, c);
    if (margin == 0.99) {  // nothing is 100 times cheaper: the previous path stays the one to drive
      EXPECT_EQ(c.result.best->source, SolutionSource::kPrevious);
      EXPECT_EQ(c.result.best->cost, c.events[0].cost);
      EXPECT_NE(c.result.warm_start.find("kept"), std::string::npos) << c.result.warm_start;
    } else {
      EXPECT_LT(c.result.best->cost, (1.0 - margin) * c0);
      EXPECT_NE(c.result.warm_start.find("replaced"), std::string::npos) << c.result.warm_start;
    }
  }
  PlanOptions bad = options();
  bad.warm_start_margin = 1.0;
  EXPECT_EQ(validate_problem(*city(), p, bad).code, PlanErrorCode::kInvalidOption);
}

TEST(WarmStart, BlockedPathIsNotEmittedAndTheReasonSaysWhere) {
  const PlanSolutionEvent& best = city_best();
  ASSERT_GT(best.path.size(), 60u);
  GridMap g = city_grid();
  const auto& s30 = best.path[30];
  g.traversability[g.index(g.col_of(s30[0]), g.row_of(s30[1]))] = 0;  // one obstacle cell under state 30
  const MapSnapshotPtr blocked = MapSnapshot::build(std::move(g), "city+obstacle");
  PlanProblem p = city_problem();
  p.previous = previous_of(best);
  for (PlannerKind planner : {PlannerKind::kForward, PlannerKind::kBidirectional}) {
    const Collected c = solve(blocked, p, options(planner));
    EXPECT_FALSE(c.result.warm_start_emitted);
    for (const PlanSolutionEvent& e : c.events) EXPECT_NE(e.source, SolutionSource::kPrevious);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(c.result.warm_start, m, std::regex("^not used: blocked at state ([0-9]+) \\(the motion to state ([0-9]+)")))
        << c.result.warm_start;
    const int from = std::stoi(m[1]), to = std::stoi(m[2]);
    EXPECT_LE(from, 30);  // the first blocked motion is at or before the obstacle's state...
    EXPECT_GE(to, 10);    // ...and not far from it: the footprint reaches about 1.3 m ahead
  }
  // The same path on the original map is used: the obstacle, not the join, refused it.
  EXPECT_TRUE(solve(city(), p, options()).result.warm_start_emitted);
}

TEST(WarmStart, StartMovedAlongThePathKeepsTheRemainder) {
  const PlanSolutionEvent& best = city_best();
  ASSERT_GT(best.path.size(), 60u);
  PlanProblem p = city_problem();
  p.start = best.path[40];
  p.previous = previous_of(best);
  for (PlannerKind planner : {PlannerKind::kForward, PlannerKind::kBackward, PlannerKind::kBidirectional}) {
    const PlanOptions o = options(planner);
    const Collected c = solve(city(), p, o);
    expect_warm_solution_zero(city(), p, o, c);
    const PlanSolutionEvent& e0 = c.events[0];
    ASSERT_EQ(e0.path.size(), best.path.size() - 40);
    for (std::size_t i = 0; i < e0.path.size(); ++i) {
      for (std::size_t k = 0; k < 3; ++k) ASSERT_NEAR(e0.path[i][k], best.path[40 + i][k], 1e-6) << "state " << i;
    }
    EXPECT_LT(e0.cost, best.cost);
    EXPECT_NEAR(e0.times_s.back(), best.times_s.back() - best.times_s[40], 1e-9);
    EXPECT_NE(c.result.warm_start.find("the start is its state 40"), std::string::npos) << c.result.warm_start;
  }
}

TEST(WarmStart, StartOffThePathJoinsByAnExactConnection) {
  const PlanSolutionEvent& best = city_best();
  PlanProblem p = city_problem();
  const auto& s = best.path[40];
  // 0.2 m to the vehicle's left of state 40: not on the path, a Reeds-Shepp connection away.
  p.start = {s[0] - 0.2 * std::sin(s[2]), s[1] + 0.2 * std::cos(s[2]), s[2]};
  p.previous = previous_of(best);
  ASSERT_TRUE(validate_problem(*city(), p, options()).ok());
  const PlanOptions o = options();
  const Collected c = solve(city(), p, o);
  expect_warm_solution_zero(city(), p, o, c);
  EXPECT_NE(c.result.warm_start.find("exact connection"), std::string::npos) << c.result.warm_start;
  bool has_connection = false;
  for (const PathPiece& piece : c.events[0].pieces) has_connection |= piece.kind == PieceKind::kConnection;
  EXPECT_TRUE(has_connection);
}

// The kinodynamic car (a time cost, speed in the state) on race-2: its path, and its remainder from a
// later state, are solution 0 again.
TEST(WarmStart, KinodynamicCarOnRace2) {
  PlanProblem p;
  p.model = "kinodynamic_car";
  p.start = {5.6, 42.3, -1.584, 4.94};
  p.goal = {21.1, 5.1, -0.608, 4.52};
  p.tolerance.speed_mps = 1;
  const PlanOptions o = options();
  const Collected base = solve(testing::race2(), p, o);
  ASSERT_EQ(base.result.status, PlanStatus::kSolved) << base.result.message;
  const PlanSolutionEvent& best = *base.result.best;
  ASSERT_GT(best.path.size(), 40u);
  for (std::size_t from : {std::size_t{0}, std::size_t{30}}) {
    SCOPED_TRACE(from);
    PlanProblem again = p;
    again.start = best.path[from];
    again.previous = previous_of(best);
    for (PlannerKind planner : {PlannerKind::kForward, PlannerKind::kBidirectional}) {
      const Collected c = solve(testing::race2(), again, options(planner));
      ASSERT_TRUE(c.result.warm_start_emitted) << c.result.warm_start;
      const PlanSolutionEvent& e0 = c.events.at(0);
      EXPECT_EQ(e0.source, SolutionSource::kPrevious);
      EXPECT_EQ(e0.expansions_forward + e0.expansions_backward, 0u);
      EXPECT_EQ(e0.path.size(), best.path.size() - from);
      EXPECT_NEAR(e0.cost, best.cost - best.times_s[from], 1e-6);  // seconds: the cost is the time left
      EXPECT_EQ(validate_solution(testing::race2(), again, e0), "");
      EXPECT_LE(c.result.best->cost, e0.cost);
    }
  }
}

// point2d in a corridor split by a wall along y = 3 m from x = 2 m to 18 m: its connection is the
// straight segment, so a start beside the path joins and one behind the wall cannot.
MapSnapshotPtr corridor() {
  GridMap g;
  g.width = 200;
  g.height = 60;
  g.resolution_m = 0.1;
  g.traversability.assign(static_cast<std::size_t>(g.width * g.height), 255);
  for (int col = 20; col < 180; ++col) g.traversability[g.index(col, 30)] = 0;
  return MapSnapshot::build(std::move(g), "corridor");
}

TEST(WarmStart, Point2dJoinsBesideThePathButNotThroughAWall) {
  const MapSnapshotPtr map = corridor();
  PlanProblem p;
  p.model = "point2d";
  p.start = {1.0, 1.0};
  p.goal = {19.0, 1.0};
  p.tolerance.along_track_m = p.tolerance.cross_track_m = 0.5;
  PlanOptions o = options();
  const Collected base = solve(map, p, o);
  ASSERT_EQ(base.result.status, PlanStatus::kSolved) << base.result.message;
  for (const auto& s : base.result.best->path) ASSERT_LT(s[1], 3.0);  // below the wall

  PlanProblem beside = p;
  beside.start = {10.0, 1.8};
  beside.previous = previous_of(*base.result.best);
  const Collected joined = solve(map, beside, o);
  ASSERT_TRUE(joined.result.warm_start_emitted) << joined.result.warm_start;
  EXPECT_EQ(joined.events[0].source, SolutionSource::kPrevious);
  EXPECT_EQ(joined.events[0].expansions_forward + joined.events[0].expansions_backward, 0u);
  EXPECT_EQ(validate_solution(map, beside, joined.events[0]), "");
  EXPECT_NE(joined.result.warm_start.find("exact connection"), std::string::npos) << joined.result.warm_start;

  PlanProblem behind = beside;
  behind.start = {10.0, 4.0};  // above the wall: every segment to the path's nearest states crosses it
  PlanOptions around = o;
  around.max_expansions_per_direction = 50000;
  const Collected refused = solve(map, behind, around);
  EXPECT_FALSE(refused.result.warm_start_emitted);
  for (const PlanSolutionEvent& e : refused.events) EXPECT_NE(e.source, SolutionSource::kPrevious);
  EXPECT_NE(refused.result.warm_start.find("not used: the start is not on it and no exact connection"), std::string::npos)
      << refused.result.warm_start;
  // The plan goes on as without a warm start: around the wall.
  EXPECT_EQ(refused.result.status, PlanStatus::kSolved) << refused.result.message;
}

TEST(WarmStart, PathEndingOutsideTheGoalRegionOrMalformedIsNotEmitted) {
  const PlanSolutionEvent& best = city_best();
  PlanProblem p = city_problem();
  PreviousPath cut = previous_of(best);
  cut.states.resize(cut.states.size() / 2);  // ends halfway
  cut.times_s.resize(cut.states.size());
  p.previous = cut;
  Collected c = solve(city(), p, options());
  EXPECT_FALSE(c.result.warm_start_emitted);
  EXPECT_NE(c.result.warm_start.find("outside the goal region"), std::string::npos) << c.result.warm_start;

  PreviousPath bent = previous_of(best);
  bent.states[20][1] += 0.05;  // no motion of the model reaches this state
  p.previous = bent;
  c = solve(city(), p, options());
  EXPECT_FALSE(c.result.warm_start_emitted);
  EXPECT_NE(c.result.warm_start.find("by a motion of the model"), std::string::npos) << c.result.warm_start;

  PreviousPath flat = previous_of(best);
  flat.states[3].resize(2);
  p.previous = flat;
  c = solve(city(), p, options());
  EXPECT_FALSE(c.result.warm_start_emitted);
  EXPECT_NE(c.result.warm_start.find("state 3 has 2 values"), std::string::npos) << c.result.warm_start;
}

}  // namespace
}  // namespace bigha
