// The kinematic car's Reeds-Shepp lengths against an independent implementation, OMPL 1.5's
// ReedsSheppStateSpace: a car built from a profile with twice the default wheelbase has twice the
// default turning radius, its RS lengths equal OMPL's with that radius (1e-6 relative) on random pose
// pairs, and its heuristic is consistent with that radius: exactly RS for a Reeds-Shepp-ball goal of
// radius 0, at most RS into a box goal region, and above the default radius's RS wherever the two
// radii's paths differ. The default car agrees with OMPL at its own radius too.
//
// OMPL's SE2 state is (x, y, yaw) with the same conventions as bigha's poses (x += cos(yaw) ds,
// y += sin(yaw) ds, yaw grows turning left); its distance() is turning radius times the unit-radius
// optimum over the 48 words.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/reeds_shepp.hpp"
#include "bigha/core/vehicle_profile.hpp"
#include "model_fixtures.hpp"

namespace bigha {
namespace {

namespace ob = ompl::base;
using Pose = std::array<double, 3>;  // x, y, theta (m, m, rad)

// The default turning radius, from the default parameters' definition (wheelbase / tan(max steering)),
// not from the model: 2.6 m / tan(25 deg) = 5.576 m.
const double kDefaultRadiusM = 2.6 / std::tan(25.0 * kPi / 180.0);

class OmplReedsShepp {
 public:
  explicit OmplReedsShepp(double radius_m) : space_(std::make_shared<ob::ReedsSheppStateSpace>(radius_m)), a_(space_), b_(space_) {}
  double distance(const Pose& p, const Pose& q) {
    set(a_, p);
    set(b_, q);
    return space_->distance(a_.get(), b_.get());
  }

 private:
  static void set(ob::ScopedState<ob::SE2StateSpace>& s, const Pose& p) {
    s->setX(p[0]);
    s->setY(p[1]);
    s->setYaw(p[2]);
  }
  std::shared_ptr<ob::ReedsSheppStateSpace> space_;
  ob::ScopedState<ob::SE2StateSpace> a_, b_;
};

KinematicCarParams profile_params(const std::string& yaml) {
  return std::get<KinematicCarParams>(parse_vehicle_profile(yaml, "ompl_test.yaml").params);
}

// A car whose goal is an RS ball of radius 0 around `goal`: its Forward heuristic is RS(s, goal).
KinematicCar ball_car(const MapSnapshotPtr& map, KinematicCarParams p, const Pose& goal) {
  p.goal_form = GoalRegionForm::kReedsSheppBall;
  p.rs_threshold_m = 0;
  return KinematicCar(map, Footprint{}, {1, 1, 0}, goal, GoalTolerance{}, p);
}

// Random pairs: relative positions from 0 to about 6 default radii (every word family: close
// manoeuvres with cusps, far CSC paths), every heading.
struct PairSampler {
  std::mt19937_64 rng{2027};
  std::uniform_real_distribution<double> unit{0.0, 1.0}, ang{-kPi, kPi};
  Pose goal(double centre_m) { return {centre_m + 10 * (unit(rng) - 0.5), centre_m + 10 * (unit(rng) - 0.5), ang(rng)}; }
  Pose near(const Pose& g) {
    const double r = 35.0 * unit(rng) * unit(rng), a = ang(rng);  // denser close by
    return {g[0] + r * std::cos(a), g[1] + r * std::sin(a), ang(rng)};
  }
};

constexpr int kGoals = 8, kPairsPerGoal = 500;  // 4000 pairs per car

TEST(OmplReedsShepp, TwiceTheWheelbaseAgreesWithOmplAtTwiceTheRadius) {
  const auto map = model_test::make_map(200, 200, 1.0, {});
  const KinematicCarParams def = profile_params("");
  const KinematicCarParams twice = profile_params("wheelbase_m: 5.2\n");
  ASSERT_EQ(twice.wheelbase_m, 2 * def.wheelbase_m);
  OmplReedsShepp ompl_twice(2 * kDefaultRadiusM), ompl_default(kDefaultRadiusM);
  PairSampler sample;
  double max_rel_length = 0, max_rel_heuristic = 0;
  int pairs = 0, differ = 0, box_checked = 0;
  for (int gi = 0; gi < kGoals; ++gi) {
    const Pose goal = sample.goal(100);
    const KinematicCar car = ball_car(map, twice, goal);
    ASSERT_NEAR(car.turning_radius_m(), 2 * kDefaultRadiusM, 1e-12);
    // The default box goal region around the same goal (the car's own region bound D).
    const KinematicCar box_car(map, Footprint{}, {1, 1, 0}, goal, model_test::tolerance(), twice);
    for (int i = 0; i < kPairsPerGoal; ++i, ++pairs) {
      const Pose s = sample.near(goal);
      const double want = ompl_twice.distance(s, goal);
      const double scale = std::max(1.0, want);
      // The RS length at the car's radius, both ways round.
      const double length = reeds_shepp_length(s[0], s[1], s[2], goal[0], goal[1], goal[2], car.turning_radius_m());
      const double back = reeds_shepp_length(goal[0], goal[1], goal[2], s[0], s[1], s[2], car.turning_radius_m());
      max_rel_length = std::max({max_rel_length, std::abs(length - want) / scale, std::abs(back - want) / scale});
      ASSERT_NEAR(length, want, 1e-6 * scale) << s[0] << " " << s[1] << " " << s[2] << " -> " << goal[0] << " " << goal[1] << " " << goal[2];
      ASSERT_NEAR(back, want, 1e-6 * scale);
      // The heuristic is the RS length at the profile's radius.
      const double h = car.heuristic(s, Direction::kForward);
      max_rel_heuristic = std::max(max_rel_heuristic, std::abs(h - want) / scale);
      ASSERT_NEAR(h, want, 1e-6 * scale);
      // Strictly above the default radius's RS where the two radii's shortest paths differ.
      const double at_default = ompl_default.distance(s, goal);
      ASSERT_LE(at_default, want * (1 + 1e-9) + 1e-9);  // a path for 2r is one for r
      if (want > at_default * (1 + 1e-6) + 1e-6) {
        ++differ;
        ASSERT_GT(h, at_default) << "pair " << pairs;
      }
      // Into the box region: at most RS to the goal itself, which lies in the region.
      const double h_box = box_car.heuristic(s, Direction::kForward);
      ASSERT_LE(h_box, want * (1 + 1e-9) + 1e-9);
      ++box_checked;
    }
  }
  std::printf("twice the wheelbase (r = %.4f m): %d pairs, max relative error %.3g (lengths) %.3g (heuristic); "
              "%d pairs where r and 2r differ\n",
              2 * kDefaultRadiusM, pairs, max_rel_length, max_rel_heuristic, differ);
  EXPECT_EQ(box_checked, kGoals * kPairsPerGoal);
  EXPECT_GT(differ, pairs * 9 / 10);  // almost every pair turns somewhere
}

TEST(OmplReedsShepp, DefaultCarAgreesWithOmplAtItsOwnRadius) {
  const auto map = model_test::make_map(200, 200, 1.0, {});
  OmplReedsShepp ompl(kDefaultRadiusM);
  PairSampler sample;
  double max_rel = 0;
  int pairs = 0;
  for (int gi = 0; gi < kGoals; ++gi) {
    const Pose goal = sample.goal(100);
    const KinematicCar car = ball_car(map, profile_params(""), goal);
    ASSERT_NEAR(car.turning_radius_m(), kDefaultRadiusM, 1e-12);
    for (int i = 0; i < kPairsPerGoal; ++i, ++pairs) {
      const Pose s = sample.near(goal);
      const double want = ompl.distance(s, goal);
      const double scale = std::max(1.0, want);
      const double length = reeds_shepp_length(s[0], s[1], s[2], goal[0], goal[1], goal[2], car.turning_radius_m());
      const double h = car.heuristic(s, Direction::kForward);
      max_rel = std::max({max_rel, std::abs(length - want) / scale, std::abs(h - want) / scale});
      ASSERT_NEAR(length, want, 1e-6 * scale);
      ASSERT_NEAR(h, want, 1e-6 * scale);
    }
  }
  std::printf("default car (r = %.4f m): %d pairs, max relative error %.3g\n", kDefaultRadiusM, pairs, max_rel);
}

}  // namespace
}  // namespace bigha
