// The vehicle models against the SearchModel contract (model.hpp), one typed suite over all models:
// exact time reversal and Forward/Backward agreement, edge_samples replaying propagate, determinism,
// admissible heuristics and cost lower bounds against true edge costs, goal and start regions,
// control counts and level cells. A failure names the model (the type parameter). Model-specific
// behaviour (terrain, dynamics, lattice, Reeds-Shepp regions) is in test_<model>.cpp.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <type_traits>

#include "model_checks.hpp"

namespace bigha::model_test {
namespace {

static_assert(SearchModel<Point2D>);
static_assert(SearchModel<KinematicCar>);
static_assert(SearchModel<KinodynamicCar>);
static_assert(SearchModel<Hovercraft>);

// Per model: how each check runs (trials, tolerances, seeds: those of the tests before the typed
// suite) and what the model must report.
struct Plan {
  int controls;
  std::size_t steps;       // integration steps (edge samples) per edge
  double reversal_tol;     // largest state difference after Forward then Backward
  int reversal_trials;
  uint64_t reversal_seed;
  int paths, path_edges;   // heuristic on paths: how many, edges per path at most
  uint64_t path_seed;
  uint64_t seed;           // samples 10 + seed, zero in the region 20 +, determinism 40 +, regions 50 +, bound 60 +
};

constexpr Plan plan_of(const Point2D&) { return {8, 1, 0.0 /* the lattice is exact */, 3000, 1, 300, 40, 31, 1}; }
constexpr Plan plan_of(const KinematicCar&) { return {10, 10, 1e-9, 3000, 2, 150, 12, 32, 2}; }
constexpr Plan plan_of(const KinodynamicCar&) { return {15, 10, 1e-9, 4000, 3, 300, 20, 35, 3}; }
constexpr Plan plan_of(const Hovercraft&) { return {9, 10, 1e-9, 4000, 5, 300, 20, 36, 4}; }

// Level-0 cells: metres, radians, m/s, rad/s (the hovercraft's last one: 2 x the max yaw rate).
std::array<double, 2> level0_of(const Point2D&) { return {4, 4}; }
std::array<double, 3> level0_of(const KinematicCar&) { return {4, 4, kTwoPi}; }
std::array<double, 4> level0_of(const KinodynamicCar&) { return {4, 4, kTwoPi, 10}; }
std::array<double, 6> level0_of(const Hovercraft&) { return {4, 4, kTwoPi, 10, 10, 3.0}; }

// The default problem (model_fixtures.hpp), and the map, footprint and goal tolerance of the
// problems the heuristic on paths re-creates with a path's ends as start and goal.
template <class M>
M make_default();
template <> Point2D make_default<Point2D>() { return make_point(); }
template <> KinematicCar make_default<KinematicCar>() { return make_kinematic(); }
template <> KinodynamicCar make_default<KinodynamicCar>() { return make_kinodynamic(); }
template <> Hovercraft make_default<Hovercraft>() { return make_hovercraft(); }

struct PathProblem {
  MapSnapshotPtr map;
  Footprint footprint;
  GoalTolerance tolerance;
};
PathProblem path_problem_of(const Point2D&) { return {blocks_map(), Footprint{}, tolerance(1.5)}; }
PathProblem path_problem_of(const KinematicCar&) { return {blocks_map(), Footprint{}, tolerance(1.0, 0.5, 0.1)}; }
PathProblem path_problem_of(const KinodynamicCar&) { return {hills_map(), Footprint{}, tolerance(1.0, 0.5, 0.1, 0.3)}; }
PathProblem path_problem_of(const Hovercraft&) { return {blocks_map(), {1.5, 1.0}, tolerance(1.0, 0.5, 0.1, 0.2)}; }

template <class M>
class ModelContract : public ::testing::Test {};

class ModelNames {
 public:
  template <class M>
  static std::string GetName(int) {
    return std::string(M::kName);
  }
};

using AllModels = ::testing::Types<Point2D, KinematicCar, KinodynamicCar, Hovercraft>;
TYPED_TEST_SUITE(ModelContract, AllModels, ModelNames);

TYPED_TEST(ModelContract, ControlCountAndLevelCells) {
  const TypeParam m = make_default<TypeParam>();
  EXPECT_EQ(m.num_controls(), plan_of(m).controls);
  EXPECT_EQ(m.level0_cell(), level0_of(m));
  EXPECT_TRUE(m.is_valid(m.start()));
  EXPECT_TRUE(m.is_valid(m.goal()));
}

TYPED_TEST(ModelContract, TimeReversalAndDirectionAgreement) {
  const TypeParam m = make_default<TypeParam>();
  const Plan p = plan_of(m);
  check_reversal(m, p.reversal_trials, p.reversal_tol, p.reversal_seed);
}

TYPED_TEST(ModelContract, EdgeSamplesReplayPropagateAndAreValid) {
  const TypeParam m = make_default<TypeParam>();
  check_samples(m, 500, plan_of(m).steps, 10 + plan_of(m).seed);
}

TYPED_TEST(ModelContract, PropagateIsDeterministic) {
  const TypeParam m = make_default<TypeParam>();
  check_determinism(m, 300, 40 + plan_of(m).seed);
}

TYPED_TEST(ModelContract, HeuristicIsZeroInsideTheTargetRegions) {
  const TypeParam m = make_default<TypeParam>();
  check_zero_in_region(m, 20 + plan_of(m).seed);
}

TYPED_TEST(ModelContract, TargetRegionTestsAgreeWithTheHeuristic) {
  const TypeParam m = make_default<TypeParam>();
  check_region_tests(m, 50 + plan_of(m).seed);
}

TYPED_TEST(ModelContract, HeuristicNeverExceedsTheCostOfAFeasiblePath) {
  const TypeParam m = make_default<TypeParam>();
  const Plan p = plan_of(m);
  const PathProblem q = path_problem_of(m);
  auto with_ends = [&](auto s, auto g) { return TypeParam(q.map, q.footprint, s, g, q.tolerance); };
  check_heuristic_on_paths(m, with_ends, p.paths, p.path_edges, p.path_seed);
}

TYPED_TEST(ModelContract, CostLowerBoundNeverExceedsTrueEdgeCosts) {
  const TypeParam m = make_default<TypeParam>();
  check_lower_bound(m, 500, 20, 60 + plan_of(m).seed);
}

// Models without speed stop anywhere free; the kinodynamic car brakes to rest from most moving
// states; the hovercraft stops only where it rests already (hovercraft.hpp).
TYPED_TEST(ModelContract, StopMotionEndsAtRest) {
  const TypeParam m = make_default<TypeParam>();
  int braked = 0;
  check_stop_motion(m, 300, 70 + plan_of(m).seed, braked);
  if constexpr (std::is_same_v<TypeParam, KinodynamicCar>) {
    EXPECT_GT(braked, 150);
  }
}

TEST(Angles, WrapStaysInRangeForHugeInputs) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> expo(-3, 300);
  for (int i = 0; i < 100000; ++i) {
    const double a = ((rng() & 1) ? 1 : -1) * std::pow(10.0, expo(rng));
    const double w = wrap_angle(a);
    ASSERT_GE(w, -kPi) << a;
    ASSERT_LT(w, kPi) << a;
  }
  for (double a : {kPi, -kPi, 3 * kPi, -3 * kPi, 1e300, -1e300, 1e16 + 0.5, std::nextafter(kPi, 0.0)}) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
  }
  EXPECT_EQ(wrap_angle(kPi), -kPi);
  for (int k = -50; k <= 50; ++k) EXPECT_NEAR(angle_diff(wrap_angle(0.3 + k * kTwoPi), 0.3), 0.0, 1e-12);
}

}  // namespace
}  // namespace bigha::model_test
