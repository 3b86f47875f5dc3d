// Every path the planner emits is drivable (issue 11): the validator passes every emitted path of
// every planner in exact mode (and everything but the bridges in paper mode) on random problems on
// the real maps; the validator itself catches each kind of broken path; walls one cell thick or made
// of corner-touching cells stop every planner in every mode; a start from which no control is
// feasible gives no path; a start region of its own still starts paths at the exact start.
#include <gtest/gtest.h>

#include <mutex>

#include "../../bench/problem_sampler.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/point2d.hpp"
#include "bigha/core/planner.hpp"
#include "real_maps.hpp"
#include "bigha/core/search/bi_igha.hpp"
#include "bigha/core/search/path_validator.hpp"

namespace bigha {
namespace {

using testing::berlin;
using testing::data;
using testing::race2;

struct PlannerSetup {
  PlannerKind planner;
  Schedule schedule;
};
const PlannerSetup kSetups[] = {{PlannerKind::kForward, Schedule::kLockstep},
                         {PlannerKind::kBackward, Schedule::kLockstep},
                         {PlannerKind::kBidirectional, Schedule::kLockstep},
                         {PlannerKind::kBidirectional, Schedule::kThreads}};

// Seeded problems the planner accepts (start and goal free, within the model's limits).
// Seeded problems the planner accepts (start and goal free, within the model's limits), start and
// goal min_m..max_m apart.
std::vector<PlanProblem> problems(const MapSnapshotPtr& map, const std::string& model, int count, uint64_t seed,
                                  double speed_tolerance, double min_m = 15.0, double max_m = 40.0) {
  std::mt19937_64 rng(seed);
  const FastCollisionChecker fast(map, Footprint{});
  std::vector<PlanProblem> out;
  while (static_cast<int>(out.size()) < count) {
    PlanProblem p;
    p.model = model;
    p.start = bench::sample_free_state(rng, fast, model);
    p.goal = bench::sample_free_state(rng, fast, model);
    p.tolerance.speed_mps = speed_tolerance;
    const double d = std::hypot(p.goal[0] - p.start[0], p.goal[1] - p.start[1]);
    if (d >= min_m && d <= max_m && validate_problem(*map, p, PlanOptions{}).ok()) out.push_back(p);
  }
  return out;
}

struct Tally {
  int plans = 0, solved = 0 /* lockstep runs */, paths = 0, near_meet_paths = 0;
};

// Plans every problem with every planner in `mode` and validates every emitted path.
Tally validate_all(const MapSnapshotPtr& map, const std::vector<PlanProblem>& ps, NearMeetMode mode, uint64_t budget) {
  Tally t;
  for (const PlanProblem& p : ps) {
    for (const PlannerSetup& s : kSetups) {
      PlanOptions o;
      o.planner = s.planner;
      o.schedule = s.schedule;
      o.near_meet = mode;
      o.max_expansions_per_direction = budget;
      o.validate_solutions = true;
      std::mutex mu;
      std::vector<PlanSolutionEvent> events;
      const PlanResult r = plan(map, p, o, [&](const PlanSolutionEvent& e) {
        std::lock_guard<std::mutex> lock(mu);
        events.push_back(e);
      });
      ++t.plans;
      EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
      EXPECT_EQ(r.validations.size(), events.size());
      if (r.validations.size() != events.size()) continue;
      // Solved counts only the deterministic (lockstep) runs: what the threads schedule reaches within
      // a budget depends on how the two threads were scheduled (a loaded CI host solved one fewer).
      if (s.schedule == Schedule::kLockstep) t.solved += r.best.has_value();
      for (std::size_t i = 0; i < events.size(); ++i) {
        ++t.paths;
        t.near_meet_paths += events[i].source == SolutionSource::kNearMeet;
        EXPECT_TRUE(r.validations[i].ok) << p.model << " " << to_string(s.planner) << " " << to_string(mode)
                                         << " solution " << i << ": " << r.validations[i].message;
        EXPECT_EQ(events[i].path.front(), p.start);
        if (mode == NearMeetMode::kExact) {
          EXPECT_TRUE(events[i].executable);
        }
        // The same check from what the daemon sends (states, times, pieces).
        EXPECT_EQ(validate_solution(map, p, events[i], mode == NearMeetMode::kPaper), "") << "solution " << i;
      }
    }
  }
  return t;
}

TEST(ExecutablePaths, BerlinKinematicCarEveryPathPassesTheValidator) {
  const auto ps = problems(berlin(), "kinematic_car", 3, 11, 1e9);
  ASSERT_EQ(ps.size(), 3u);
  for (NearMeetMode mode : {NearMeetMode::kExact, NearMeetMode::kPaper}) {
    const Tally t = validate_all(berlin(), ps, mode, 3000);
    EXPECT_GE(t.solved, 6) << to_string(mode);
    std::printf("%s: %d of the lockstep plans solved\n", to_string(mode).data(), t.solved);
    EXPECT_GT(t.near_meet_paths, 0) << to_string(mode);
  }
}

TEST(ExecutablePaths, Race2KinodynamicCarEveryPathPassesTheValidator) {
  const auto ps = problems(race2(), "kinodynamic_car", 3, 12, 1.0);
  ASSERT_EQ(ps.size(), 3u);
  for (NearMeetMode mode : {NearMeetMode::kExact, NearMeetMode::kPaper}) {
    const Tally t = validate_all(race2(), ps, mode, 2000);
    EXPECT_GE(t.solved, 2) << to_string(mode);  // measured: 2 of 9 lockstep plans in each mode
    std::printf("%s: %d of the lockstep plans solved\n", to_string(mode).data(), t.solved);
    EXPECT_GT(t.paths, 0);
  }
}

// The hovercraft on race-2 (it ignores the terrain), short problems, any final heading.
TEST(ExecutablePaths, HovercraftEveryPathPassesTheValidator) {
  auto ps = problems(race2(), "hovercraft", 3, 13, 2.0, 6.0, 10.0);
  ASSERT_EQ(ps.size(), 3u);
  for (PlanProblem& p : ps) p.tolerance.heading_rad = kPi;
  for (NearMeetMode mode : {NearMeetMode::kExact, NearMeetMode::kPaper}) {
    const Tally t = validate_all(race2(), ps, mode, 3000);
    EXPECT_GE(t.solved, 6) << to_string(mode);
    std::printf("%s: %d of the lockstep plans solved\n", to_string(mode).data(), t.solved);
  }
}

// --- the validator catches what it must ------------------------------------------------------

TEST(PathValidator, RefusesEveryKindOfBrokenPath) {
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = {94.5, 82.9, -2.828};
  p.goal = {38.7, 20.8, -0.632};
  PlanOptions o;
  o.max_expansions_per_direction = 3000;
  PlanSolutionEvent near;
  bool have_near = false;
  const PlanResult r = plan(berlin(), p, o, [&](const PlanSolutionEvent& e) {
    if (e.source == SolutionSource::kNearMeet && !have_near) {
      near = e;
      have_near = true;
    }
  });
  ASSERT_TRUE(r.best && have_near);
  ASSERT_EQ(validate_solution(berlin(), p, near), "");
  std::size_t conn = 0;
  for (const PathPiece& piece : near.pieces) {
    if (piece.kind == PieceKind::kConnection) conn = piece.first + 1;
  }
  ASSERT_GT(conn, 0u) << "the near-meet solution has a connection piece";

  auto broken = [&](auto&& change) {
    PlanSolutionEvent e = near;
    change(e);
    return validate_solution(berlin(), p, e);
  };
  EXPECT_NE(broken([](auto& e) { e.path[0][0] += 1e-3; }), "");                     // not the exact start
  EXPECT_NE(broken([](auto& e) { e.path[e.path.size() / 2][1] += 1e-4; }), "");     // a step not reproduced
  EXPECT_NE(broken([&](auto& e) { e.path[conn][2] += 1e-4; }), "");                 // a connection step bent
  EXPECT_NE(broken([](auto& e) { e.cost *= 1.0001; }), "");                         // cost not the true cost
  EXPECT_NE(broken([](auto& e) { e.times_s.back() += 0.01; }), "");                 // a time stamp off
  EXPECT_NE(broken([](auto& e) { e.pieces[0].control = (e.pieces[0].control + 1) % 10; }), "");
  EXPECT_NE(broken([](auto& e) { e.path.back() = {60.0, 60.0, 0.0}; }), "");       // not in the goal region
  EXPECT_NE(broken([](auto& e) { e.executable = false; }), "");
  // A piece that pretends to be a motion but jumps: the old near-meet bridges.
  EXPECT_NE(broken([&](auto& e) {
              e.path[conn][0] += 0.5;
              e.path[conn][2] += 0.5;
            }),
            "");
  // A bridge piece is refused unless bridges are allowed (paper mode).
  PlanSolutionEvent bridged = near;
  bridged.pieces[0].kind = PieceKind::kBridge;
  bridged.executable = false;
  EXPECT_NE(validate_solution(berlin(), p, bridged), "");
}

// --- walls -----------------------------------------------------------------------------------

// 40 m x 20 m, 0.5 m cells; `wall` marks obstacle cells (column, row).
MapSnapshotPtr walled(const std::function<bool(int, int)>& wall) {
  GridMap g;
  g.width = 80;
  g.height = 40;
  g.resolution_m = 0.5;
  g.traversability.assign(static_cast<std::size_t>(g.width) * g.height, 255);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c)
      if (wall(c, r)) g.traversability[g.index(c, r)] = 0;
  return MapSnapshot::build(std::move(g), "walled");
}

void expect_no_path_through(const MapSnapshotPtr& map, const std::vector<double>& a, const std::vector<double>& b,
                            const std::string& model, const std::vector<double>& lcr) {
  for (NearMeetMode mode : {NearMeetMode::kExact, NearMeetMode::kPaper}) {
    for (const PlannerSetup& s : kSetups) {
      PlanProblem p;
      p.model = model;
      p.start = a;
      p.goal = b;
      p.tolerance.along_track_m = 1.0;
      PlanOptions o;
      o.planner = s.planner;
      o.schedule = s.schedule;
      o.near_meet = mode;
      o.lcr = lcr;
      o.max_expansions_per_direction = 4000;
      const PlanResult r = plan(map, p, o);
      EXPECT_FALSE(r.best.has_value()) << model << " " << to_string(s.planner) << " " << to_string(mode)
                                       << " crossed the wall: " << (r.best ? r.best->path.size() : 0) << " states";
      EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
    }
  }
}

TEST(Walls, OneCellThickWallAcrossTheMapStopsEveryPlannerAndMode) {
  const MapSnapshotPtr map = walled([](int c, int) { return c == 40; });
  // Large near-meet radii: the two trees meet across the wall, a straight bridge would cross it.
  expect_no_path_through(map, {10.25, 10.25}, {30.25, 10.25}, "point2d", {3.0, 3.0});
  expect_no_path_through(map, {10.0, 10.0, 0.0}, {30.0, 10.0, 0.0}, "kinematic_car", {3.0, 3.0, kPi});
}

TEST(Walls, CornerTouchingCellsStopEveryPlannerAndMode) {
  // A diagonal of cells that touch only at their corners, from the top to the bottom of the map.
  const MapSnapshotPtr map = walled([](int c, int r) { return c == 20 + r; });
  expect_no_path_through(map, {10.25, 10.25}, {38.25, 10.25}, "point2d", {3.0, 3.0});
}

// --- a start from which nothing is feasible ----------------------------------------------------

TEST(InfeasibleStart, NoPlannerReportsAPath) {
  // A kinodynamic car at 9.5 m/s, 2 m in front of a wall across the whole map: every control's first
  // edge (0.5 s, at least 3.5 m at full braking) hits it. The goal lies behind the car, in the open.
  const MapSnapshotPtr map = walled([](int c, int) { return c == 50 || c == 51; });
  PlanProblem p;
  p.model = "kinodynamic_car";
  p.start = {22.0, 10.0, 0.0, 9.5};
  p.goal = {8.0, 10.0, 0.0, 3.0};
  p.tolerance.speed_mps = 2.0;
  for (const PlannerSetup& s : kSetups) {
    PlanOptions o;
    o.planner = s.planner;
    o.schedule = s.schedule;
    o.max_expansions_per_direction = 4000;
    const PlanResult r = plan(map, p, o);
    EXPECT_FALSE(r.best.has_value()) << to_string(s.planner) << ": a path from an infeasible start";
  }
  // The same car at 3 m/s can brake and turn: the problem is solvable, so the test can fail.
  p.start[3] = 3.0;
  PlanOptions o;
  o.max_expansions_per_direction = 20000;
  EXPECT_TRUE(plan(map, p, o).best.has_value());
}

// --- a start region of its own ------------------------------------------------------------------

TEST(StartRegion, BackwardTargetUsesItButPathsStartAtTheExactStart) {
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = {94.5, 82.9, -2.828};
  p.goal = {38.7, 20.8, -0.632};
  p.start_tolerance = StartTolerance{1.5, 1.0, 0.3, 0.0};
  PlanOptions o;
  o.planner = PlannerKind::kBackward;
  o.max_expansions_per_direction = 20000;
  o.validate_solutions = true;
  const PlanResult r = plan(berlin(), p, o);
  ASSERT_TRUE(r.best.has_value()) << r.message;
  EXPECT_EQ(r.best->source, SolutionSource::kBackwardGoal);
  EXPECT_EQ(r.best->path.front(), p.start);
  for (const auto& v : r.validations) EXPECT_TRUE(v.ok) << v.message;
  // Bad start tolerances are refused with the field named.
  p.start_tolerance.heading_rad = -1;
  EXPECT_NE(plan(berlin(), p, o).message.find("start tolerances"), std::string::npos);
}

// --- connections -------------------------------------------------------------------------------

TEST(Connect, KinematicCarReedsSheppStartsAndEndsExactlyAndAvoidsObstacles) {
  const MapSnapshotPtr open = walled([](int, int) { return false; });
  const KinematicCar car(open, Footprint{}, {10, 10, 0}, {30, 10, 0}, GoalTolerance{});
  const KinematicCar::State u{10, 10, 0.3}, v{13, 11, -0.4};
  for (Direction dir : {Direction::kForward, Direction::kBackward}) {
    const auto c = car.connect(u, v, dir, 1e9);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(dir == Direction::kForward ? c->states.front() : c->states.back(), u);  // exact end
    EXPECT_LT(state_gap(dir == Direction::kForward ? c->states.back() : c->states.front(), v, KinematicCar::kPeriodic), 1e-9);
    EXPECT_NEAR(c->cost, reeds_shepp_length(u[0], u[1], u[2], v[0], v[1], v[2], car.turning_radius_m()), 1e-9);
    for (std::size_t i = 0; i + 1 < c->states.size(); ++i) {
      EXPECT_LT(state_gap(car.steer_step(c->states[i], c->steers[i], Direction::kForward), c->states[i + 1],
                          KinematicCar::kPeriodic),
                1e-9);
      EXPECT_LE(std::abs(c->steers[i].ds_m), 0.25 + 1e-12);  // the model's integration spacing
    }
  }
  // With no budget for the shortest word there is none; an obstacle on the shortest path makes the
  // connection take a longer word or none, never the colliding one.
  EXPECT_FALSE(car.connect(u, v, Direction::kForward, 1.0).has_value());
  const MapSnapshotPtr blocked = walled([](int c, int r) { return c >= 22 && c <= 24 && r >= 19 && r <= 22; });
  const KinematicCar car2(blocked, Footprint{}, {10, 10, 0}, {30, 10, 0}, GoalTolerance{});
  const auto c = car2.connect({8, 10, 0}, {16, 10, 0}, Direction::kForward, 1e9);
  if (c) {
    EXPECT_GT(c->cost, 8.0 + 1e-6);
    for (const auto& s : c->states) EXPECT_TRUE(car2.is_valid(s));
  }
}

// What the validator does to a connection in the middle of a long path (steps recovered from the
// states and the difference of large time stamps) must accept every connection the model makes.
template <class M>
int check_connections_as_validator_would(const M& model, std::mt19937_64& rng, int pairs,
                                         const std::function<typename M::State(std::mt19937_64&)>& draw) {
  int connected = 0;
  for (int k = 0; k < pairs; ++k) {
    const typename M::State u = draw(rng), v = draw(rng);
    const auto c = model.connect(u, v, Direction::kForward, 1e9);
    if (!c) continue;
    ++connected;
    std::vector<double> t = {73.1};  // seconds into a path
    for (const auto& step : c->steers) t.push_back(t.back() + model.steer_duration_s(step));
    for (std::size_t i = 0; i + 1 < c->states.size(); ++i) {
      const auto step = model.infer_steer(c->states[i], c->states[i + 1], t[i + 1] - t[i]);
      EXPECT_TRUE(step.has_value()) << "pair " << k << " step " << i;
      if (!step) continue;
      EXPECT_LT(state_gap(model.steer_step(c->states[i], *step, Direction::kForward), c->states[i + 1], M::kPeriodic), 1e-6);
      EXPECT_TRUE(model.steer_feasible(c->states[i], *step, c->states[i + 1])) << "pair " << k << " step " << i;
    }
  }
  return connected;
}

TEST(Connect, EveryConnectionPassesTheValidatorsStepChecks) {
  const MapSnapshotPtr open = walled([](int, int) { return false; });
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> px(12, 28), py(7, 13), th(-kPi, kPi), sp(2, 6), small(-1, 1);
  const KinematicCar car(open, Footprint{}, {10, 10, 0}, {30, 10, 0}, GoalTolerance{});
  EXPECT_GT(check_connections_as_validator_would<KinematicCar>(car, rng, 300, [&](auto& r) {
              return KinematicCar::State{px(r), py(r), th(r)};
            }),
            250);
  const KinodynamicCar kc(open, Footprint{}, {10, 10, 0, 3}, {30, 10, 0, 3}, GoalTolerance{});
  EXPECT_GT(check_connections_as_validator_would<KinodynamicCar>(kc, rng, 300, [&](auto& r) {
              // Pairs a short motion apart: the second a few random control steps after the first.
              static KinodynamicCar::State last{};
              static bool second = false;
              second = !second;
              if (second) return last = KinodynamicCar::State{px(r), py(r), th(r), sp(r)};
              KinodynamicCar::State s = last;
              for (int i = 0; i < 6; ++i) s = kc.steer_step(s, {0.15 * small(r), 4 * small(r), 0.05}, Direction::kForward);
              return s;
            }),
            60);
}

TEST(Connect, Point2DSegmentIsRefusedThroughAWall) {
  const MapSnapshotPtr map = walled([](int c, int) { return c == 40; });
  const Point2D pt(map, Footprint{}, {10.25, 10.25}, {30.25, 10.25}, GoalTolerance{});
  EXPECT_FALSE(pt.connect({19.6, 10.25}, {20.6, 10.25}, Direction::kForward, 1e9).has_value());
  const auto ok = pt.connect({18.6, 10.25}, {19.6, 11.0}, Direction::kForward, 1e9);
  ASSERT_TRUE(ok.has_value());
  EXPECT_NEAR(ok->cost, std::hypot(1.0, 0.75), 1e-12);
}

}  // namespace
}  // namespace bigha
