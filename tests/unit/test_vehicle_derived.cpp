// What is derived from a vehicle's parameters follows them (docs/VEHICLES.md, "Derived from the
// parameters"): the default level-0 cells and near-meet radius (LCR) follow the top speed and yaw rate
// and are the paper's values for the default parameters; the heuristics stay consistent (so
// admissible) for vehicles faster, slower or more agile than the defaults; and a car with twice the
// wheelbase cannot make a U-turn in a street where the default car makes one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/registry.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/core/search/path_validator.hpp"
#include "bigha/core/vehicle_profile.hpp"
#include "model_fixtures.hpp"

namespace bigha {
namespace {

using model_test::blocks_map;
using model_test::make_map;
using model_test::tolerance;

template <class P>
P profile(const std::string& yaml) {
  return std::get<P>(parse_vehicle_profile(yaml, "derived.yaml").params);
}

// --- defaults: the paper's values, bit for bit ---------------------------------------------------

TEST(VehicleDerived, DefaultParametersKeepThePapersCellsAndLcr) {
  const KinematicCar car = model_test::make_kinematic();
  EXPECT_EQ(car.level0_cell(), (std::array<double, 3>{4, 4, kTwoPi}));
  EXPECT_EQ(model_default_lcr(car), KinematicCar::kDefaultLcr);
  EXPECT_EQ(KinematicCar::kDefaultLcr, (std::array<double, 3>{1, 1, kPi / 2}));

  const KinodynamicCar kino = model_test::make_kinodynamic(blocks_map());
  EXPECT_EQ(kino.level0_cell(), (std::array<double, 4>{4, 4, kTwoPi, 10}));
  EXPECT_EQ(model_default_lcr(kino), KinodynamicCar::kDefaultLcr);
  EXPECT_EQ(KinodynamicCar::kDefaultLcr, (std::array<double, 4>{1, 1, kPi / 2, 2.5}));

  const Hovercraft hover = model_test::make_hovercraft();
  EXPECT_EQ(hover.level0_cell(), (std::array<double, 6>{4, 4, kTwoPi, 10, 10, 3}));
  EXPECT_EQ(model_default_lcr(hover), Hovercraft::kDefaultLcr);
  EXPECT_EQ(Hovercraft::kDefaultLcr, (std::array<double, 6>{1, 1, kPi / 2, 2.5, 2.5, kPi / 2}));

  // The shipped default profiles give the same.
  const KinodynamicCar from_profile = model_test::make_kinodynamic(blocks_map(), profile<KinodynamicCarParams>("model: kinodynamic_car\n"));
  EXPECT_EQ(from_profile.level0_cell(), kino.level0_cell());
  EXPECT_EQ(from_profile.default_lcr(), kino.default_lcr());
}

// --- derived from the top speed and the yaw rate ---------------------------------------------------

TEST(VehicleDerived, KinodynamicTopSpeedSetsTheSpeedCellAndLcr) {
  const KinodynamicCar slow = model_test::make_kinodynamic(blocks_map(), profile<KinodynamicCarParams>("model: kinodynamic_car\nmax_speed_mps: 3\n"));
  EXPECT_EQ(slow.level0_cell(), (std::array<double, 4>{4, 4, kTwoPi, 3.0}));  // max_speed_mps, as 10 for 10 m/s
  const auto lcr = model_default_lcr(slow);
  EXPECT_EQ(lcr[0], 1.0);
  EXPECT_EQ(lcr[1], 1.0);
  EXPECT_EQ(lcr[2], kPi / 2);
  EXPECT_DOUBLE_EQ(lcr[3], 0.75);  // 2.5 m/s at 10 m/s, in proportion
  const KinodynamicCar fast = model_test::make_kinodynamic(blocks_map(), profile<KinodynamicCarParams>("model: kinodynamic_car\nmax_speed_mps: 20\n"));
  EXPECT_EQ(fast.level0_cell()[3], 20.0);
  EXPECT_DOUBLE_EQ(fast.default_lcr()[3], 5.0);
  // A cell given explicitly (> 0) is kept.
  KinodynamicCarParams fixed = profile<KinodynamicCarParams>("model: kinodynamic_car\nmax_speed_mps: 3\n");
  fixed.level0_cell[3] = 10.0;
  EXPECT_EQ(model_test::make_kinodynamic(blocks_map(), fixed).level0_cell()[3], 10.0);
}

TEST(VehicleDerived, HovercraftLimitsSetTheVelocityCellsAndLcr) {
  const Hovercraft h = model_test::make_hovercraft(
      blocks_map(), profile<HovercraftParams>("model: hovercraft\nmax_speed_mps: 3\nmax_yaw_rate_radps: 0.8\n"));
  EXPECT_EQ(h.level0_cell(), (std::array<double, 6>{4, 4, kTwoPi, 6.0, 6.0, 1.6}));  // 2 * limit, as 10 for 5 m/s
  const auto lcr = model_default_lcr(h);
  EXPECT_EQ(lcr[2], kPi / 2);
  EXPECT_DOUBLE_EQ(lcr[3], 1.5);  // 2.5 m/s at 5 m/s
  EXPECT_DOUBLE_EQ(lcr[4], 1.5);
  EXPECT_DOUBLE_EQ(lcr[5], kPi / 2 * 0.8 / 1.5);  // pi/2 rad/s at 1.5 rad/s
}

// plan() without an LCR in its options plans with the built model's derived one: the same search as
// with that LCR given explicitly, and not the one with the static kDefaultLcr (whose 2.5 m/s speed
// radius is most of a 3 m/s car's speed range, so many more near-meet candidates).
TEST(VehicleDerived, PlanTakesTheDefaultLcrFromTheBuiltModel) {
  const auto map = make_map(40, 30, 0.2, {{18, 0, 20, 18}});
  PlanProblem p;
  // Gentle accelerations (0.5 m/s per edge), so that tree speeds differ by less than 2.5 m/s.
  apply_vehicle_profile(parse_vehicle_profile("model: kinodynamic_car\nmax_speed_mps: 3\naccelerations_mps2: [-1, 0, 1]\n", "slow.yaml"), p);
  p.start = {8, 8, 0, 0};
  p.goal = {30, 10, 0, 0};
  p.tolerance = tolerance(2, 1, 0.3, 1.0);
  auto run = [&](std::vector<double> lcr) {
    PlanOptions o;
    o.max_expansions_per_direction = 20000;
    o.lcr = std::move(lcr);
    return plan(map, p, o);
  };
  const PlanResult derived = run({});
  const PlanResult explicit_derived = run({1, 1, kPi / 2, 0.75});
  const PlanResult paper = run({1, 1, kPi / 2, 2.5});
  std::printf("near-meet candidates: derived %llu, explicit %llu, static 2.5 m/s %llu; solved %d %d\n",
              static_cast<unsigned long long>(derived.joins.candidates), static_cast<unsigned long long>(explicit_derived.joins.candidates),
              static_cast<unsigned long long>(paper.joins.candidates), derived.best.has_value(), paper.best.has_value());
  EXPECT_EQ(derived.joins.candidates, explicit_derived.joins.candidates);
  EXPECT_EQ(derived.joins.attempts, explicit_derived.joins.attempts);
  EXPECT_EQ(derived.expansions_forward, explicit_derived.expansions_forward);
  EXPECT_EQ(derived.expansions_backward, explicit_derived.expansions_backward);
  EXPECT_NE(derived.joins.candidates, paper.joins.candidates);
}

// --- heuristics: consistent for the profile's vehicle ----------------------------------------------
//
// On random valid states and every control, h(s) <= cost(s, s') + h(s') Forward (and the same with
// the Backward heuristic and predecessors): with h(target) = 0 that makes h admissible. Each profile
// is chosen so that a heuristic of the default parameters would break this: a car that turns
// tighter (half the wheelbase: the default radius overestimates), a faster kinodynamic car
// (distance / 10 m/s overestimates at 15 m/s), a faster, more agile hovercraft.
template <class M, class Sample>
int check_consistency(const M& m, Sample&& sample, int states) {
  std::mt19937_64 rng(7);
  int edges = 0;
  for (int i = 0; i < states; ++i) {
    typename M::State s;
    do s = sample(rng);
    while (!m.is_valid(s));
    for (Direction dir : {Direction::kForward, Direction::kBackward}) {
      for (int c = 0; c < m.num_controls(); ++c) {
        const double h = m.heuristic(s, dir);
        typename M::State next;
        const double cost = m.propagate(s, c, dir, next);
        if (!std::isfinite(cost)) continue;
        const double h_next = m.heuristic(next, dir);  // right after propagate, as the search asks
        EXPECT_LE(h, cost + h_next + 1e-9) << "state " << i << " control " << c << " dir " << static_cast<int>(dir);
        if (h > cost + h_next + 1e-9) return -1;
        ++edges;
      }
    }
  }
  return edges;
}

TEST(VehicleDerived, KinematicHeuristicIsConsistentForTheProfilesRadiusAndPenalty) {
  for (const char* yaml : {"wheelbase_m: 1.3\nreverse_penalty: 2\n", "wheelbase_m: 5.2\nspeeds_mps: [-2, 4]\nreverse_penalty: 2\n",
                           "steering_deg: [-35, 0, 15]\nspeeds_mps: [-3, 7]\n"}) {
    const KinematicCarParams p = profile<KinematicCarParams>(yaml);
    // Goal and start regions near the sampled states, so that the Reeds-Shepp term decides h.
    const KinematicCar car(blocks_map(), Footprint{}, {45, 60, 0.5}, {48, 66, 2.5}, tolerance(1, 0.5, 0.2), p,
                           StartTolerance{0.5, 0.5, 0.1, 0});
    std::uniform_real_distribution<double> pos(-12, 12), ang(-kPi, kPi);
    const int edges = check_consistency(
        car, [&](std::mt19937_64& rng) { return KinematicCar::State{46 + pos(rng), 63 + pos(rng), ang(rng)}; }, 1500);
    EXPECT_GT(edges, 10000) << yaml;
  }
}

TEST(VehicleDerived, KinodynamicTimeHeuristicIsConsistentForTheProfilesTopSpeed) {
  for (const char* yaml : {"model: kinodynamic_car\nmax_speed_mps: 15\n", "model: kinodynamic_car\nmax_speed_mps: 3\n",
                           "model: kinodynamic_car\nmax_speed_mps: 15\nwheelbase_m: 1.5\nsteering_deg: [-35, 0, 35]\nmax_rollover_index: 5\n"}) {
    const KinodynamicCarParams p = profile<KinodynamicCarParams>(yaml);
    const KinodynamicCar car(blocks_map(), Footprint{}, {40, 62, 0.0, 0.0}, {48, 66, 1.0, 0.0}, tolerance(1, 0.5, 0.2, 0.5), p,
                             StartTolerance{0.5, 0.5, 0.1, 0.5});
    const double vmax = p.max_speed_mps;
    std::uniform_real_distribution<double> pos(-20, 20), ang(-kPi, kPi), v(-0.999 * vmax, 0.999 * vmax);
    const int edges = check_consistency(
        car, [&](std::mt19937_64& rng) { return KinodynamicCar::State{46 + pos(rng), 63 + pos(rng), ang(rng), v(rng)}; }, 3000);
    EXPECT_GT(edges, 5000) << yaml;
  }
}

TEST(VehicleDerived, HovercraftHeuristicIsConsistentForTheProfilesLimits) {
  for (const char* yaml : {"model: hovercraft\nmax_speed_mps: 9\nmax_yaw_rate_radps: 3\nthrust_mps2: 3\ntorque_radps2: 2\n",
                           "model: hovercraft\nmax_speed_mps: 2\nmax_yaw_rate_radps: 0.7\nlinear_damping_per_s: 0.5\n"}) {
    const HovercraftParams p = profile<HovercraftParams>(yaml);
    const Hovercraft h(blocks_map(), Footprint{1.5, 1.0}, {40, 62, 0, 0, 0, 0}, {48, 66, 1.0, 0, 0, 0}, tolerance(1, 0.5, 0.2, 0.3),
                       p, StartTolerance{0.5, 0.5, 0.1, 0.3});
    std::uniform_real_distribution<double> pos(-20, 20), ang(-kPi, kPi), unit(-1, 1);
    const int edges = check_consistency(
        h,
        [&](std::mt19937_64& rng) {
          const double sp = p.max_speed_mps * std::sqrt(std::abs(unit(rng))), dir = kPi * unit(rng);
          return Hovercraft::State{46 + pos(rng), 63 + pos(rng), ang(rng), sp * std::cos(dir), sp * std::sin(dir),
                                   p.max_yaw_rate_radps * unit(rng)};
        },
        800);
    EXPECT_GT(edges, 5000) << yaml;
  }
}

// The time heuristic of a 3 m/s car never exceeds the cost still to go along the solutions it finds
// (Forward) nor the cost come (Backward), at every piece boundary; and at every state not the time
// still to go (its terms are times).
TEST(VehicleDerived, SlowKinodynamicHeuristicIsBelowFoundSolutionsCosts) {
  const auto map = make_map(60, 40, 0.2, {{25, 0, 28, 22}, {40, 18, 43, 40}});
  const KinodynamicCarParams slow = profile<KinodynamicCarParams>("model: kinodynamic_car\nmax_speed_mps: 3\n");
  struct Case {
    KinodynamicCar::State start, goal;
  };
  const Case cases[] = {{{8, 8, 0, 0}, {52, 10, 0, 0}}, {{8, 30, -1.0, 0}, {34, 8, 1.5, 0}}, {{50, 30, kPi, 0}, {10, 12, 0, 0}}};
  int solved = 0;
  for (const Case& c : cases) {
    PlanProblem p;
    p.model = "kinodynamic_car";
    p.vehicle = slow;
    p.start.assign(c.start.begin(), c.start.end());
    p.goal.assign(c.goal.begin(), c.goal.end());
    p.tolerance = tolerance(2, 1, 0.3, 1.0);
    PlanOptions o;
    o.max_expansions_per_direction = 20000;
    const PlanResult r = plan(map, p, o);
    if (!r.best) continue;
    ++solved;
    const KinodynamicCar car(map, Footprint{}, c.start, c.goal, p.tolerance, slow);
    const auto& path = r.best->path;
    const auto state = [&](std::size_t i) { return KinodynamicCar::State{path[i][0], path[i][1], path[i][2], path[i][3]}; };
    double to_go = r.best->cost, come = 0;
    for (const PathPiece& piece : r.best->pieces) {
      EXPECT_LE(car.heuristic(state(piece.first), Direction::kForward), to_go + 1e-9);
      EXPECT_LE(car.heuristic(state(piece.first), Direction::kBackward), come + 1e-9);
      to_go -= piece.cost;
      come += piece.cost;
    }
    const double total_s = r.best->times_s.back();
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_LE(car.heuristic(state(i), Direction::kForward), total_s - r.best->times_s[i] + 1e-9) << i;
    }
    // The heuristic is the profile's: at the start (at rest, heading within the band of the goal's
    // rectangle direction or not) its distance term is distance / 3 m/s.
    const double dist = std::hypot(c.goal[0] - c.start[0], c.goal[1] - c.start[1]);
    EXPECT_GE(car.heuristic(c.start, Direction::kForward), (dist - 2.5) / 3.0);
  }
  EXPECT_EQ(solved, 3);
}

// --- the U-turn: twice the wheelbase cannot turn where the default car can ----------------------------
//
// A 40 m street, 5 m between walls (1 m thick), closed at both ends by the map's border. The default
// car (turning radius 5.58 m, footprint 2.6 m x 1.6 m) needs 2 r + its width = 12.8 m to turn forwards
// only, so it turns with reverse manoeuvres; with twice the wheelbase (r = 11.15 m, the same
// footprint and controls) the search space runs out at the finest resolution, with the expansion
// budget far from spent: not a budget question. Measured with these settings (5 levels): the default
// car turns in streets from 4.8 m up (not 4.4 m), the long one only from 5.4 m.
constexpr double kStreetLengthM = 40, kStreetWidthM = 5.0;
constexpr uint64_t kBudgetPerDirection = 200000;

PlanResult plan_u_turn(const std::string& yaml, PlanProblem& p) {
  const auto map = make_map(kStreetLengthM, kStreetWidthM + 2, 0.1,
                            {{0, 0, kStreetLengthM, 1}, {0, 1 + kStreetWidthM, kStreetLengthM, 2 + kStreetWidthM}});
  apply_vehicle_profile(parse_vehicle_profile(yaml, "u_turn.yaml"), p);
  const double mid = 1 + kStreetWidthM / 2;
  p.start = {kStreetLengthM / 2, mid, 0};    // heading east
  p.goal = {kStreetLengthM / 2, mid, kPi};   // the same place, heading west
  p.tolerance = GoalTolerance{2, 1, 0.3};
  PlanOptions o;
  o.max_expansions_per_direction = kBudgetPerDirection;
  EXPECT_TRUE(validate_problem(*map, p, o).ok()) << validate_problem(*map, p, o).message;
  PlanResult r = plan(map, p, o);
  if (r.best) {
    // validate_path through the planner's facade: the model's own validator on the emitted path.
    EXPECT_EQ(validate_solution(map, p, *r.best, false), "");
  }
  return r;
}

TEST(VehicleDerived, DefaultCarMakesAUTurnTwiceTheWheelbaseCannot) {
  PlanProblem def_problem;
  const PlanResult def = plan_u_turn("", def_problem);
  std::printf("default car: %s after %llu + %llu expansions\n", std::string(to_string(def.status)).c_str(),
              static_cast<unsigned long long>(def.expansions_forward), static_cast<unsigned long long>(def.expansions_backward));
  ASSERT_EQ(def.status, PlanStatus::kSolved) << def.message;
  ASSERT_TRUE(def.best.has_value());
  EXPECT_TRUE(def.best->executable);
  // It reverses: some step moves against the heading (a forward-only U-turn needs a 12.8 m street).
  int reversing_steps = 0;
  const auto& path = def.best->path;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if ((path[i][0] - path[i - 1][0]) * std::cos(path[i - 1][2]) + (path[i][1] - path[i - 1][1]) * std::sin(path[i - 1][2]) < 0) {
      ++reversing_steps;
    }
  }
  EXPECT_GT(reversing_steps, 0);
  // The end heads west.
  EXPECT_LE(std::abs(angle_diff(path.back()[2], kPi)), 0.3 + 1e-9);

  PlanProblem long_problem;
  const PlanResult longer = plan_u_turn("wheelbase_m: 5.2\n", long_problem);
  std::printf("twice the wheelbase: %s after %llu + %llu expansions\n", std::string(to_string(longer.status)).c_str(),
              static_cast<unsigned long long>(longer.expansions_forward), static_cast<unsigned long long>(longer.expansions_backward));
  EXPECT_FALSE(longer.best.has_value());
  EXPECT_EQ(longer.status, PlanStatus::kExhausted) << longer.message;
  EXPECT_LT(std::max(longer.expansions_forward, longer.expansions_backward), kBudgetPerDirection / 2);
}

}  // namespace
}  // namespace bigha
