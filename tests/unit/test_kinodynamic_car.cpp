// KinodynamicCar beyond the model contract (test_model_contract.cpp): terrain (slopes, crests),
// rollover, speed limits and the reversal penalty, walls, and time reversal on flat ground too.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model_checks.hpp"

namespace bigha::model_test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The contract's reversal check on the flat blocks map (the contract runs it on the hills).
TEST(KinodynamicCar, TimeReversalOnFlatGround) { check_reversal(make_kinodynamic(blocks_map()), 2000, 1e-9, 4); }

// A 0.2 m wall across x = 50: an edge crossing it between two clear ends is infeasible.
TEST(KinodynamicCar, EdgesThroughAThinWallAreInfeasible) {
  KinodynamicCar m(wall_map(), Footprint{0.4, 0.3}, {48.0, 30, 0, 0}, {80, 30, 0, 0}, tolerance());
  KinodynamicCar::State out{};
  const int straight_coast = 2 * 3 + 1;  // steer 0, accel 0
  EXPECT_EQ(m.propagate({48.8, 30, 0.0, 6.0}, straight_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(m.propagate({51.5, 30, 0.0, 6.0}, straight_coast, Direction::kForward, out)));
}

// Braking through v = 0 inside a step, the car rolls past both of the step's states (v is linear in
// time) before it backs away: the pose where it stops is checked too, for edges and connection steps.
TEST(KinodynamicCar, ThePoseWhereTheSpeedChangesSignIsChecked) {
  KinodynamicCar m(wall_map(), Footprint{0.4, 0.3}, {48.0, 30, 0, 0}, {80, 30, 0, 0}, tolerance());
  // The first x (heading east) at which the footprint touches the wall, to 1e-7 m.
  double free_x = 48.0, hit_x = 50.0;
  ASSERT_TRUE(m.checker().is_free(free_x, 30, 0));
  ASSERT_FALSE(m.checker().is_free(hit_x, 30, 0));
  while (hit_x - free_x > 1e-7) {
    const double mid = 0.5 * (free_x + hit_x);
    (m.checker().is_free(mid, 30, 0) ? free_x : hit_x) = mid;
  }
  // From 0.2 m/s at -5 m/s^2 the car stops after 0.04 s and 4.0 mm, then backs 0.25 mm by the end of
  // the step: starting 3.9 mm short of the wall, it touches the wall only where it stops.
  const int straight_brake = 2 * 3 + 0;  // steer 0, accel -5
  ASSERT_EQ(m.curvature(straight_brake), 0.0);
  ASSERT_EQ(m.acceleration(straight_brake), -5.0);
  const KinodynamicCar::State touching{hit_x - 0.0039, 30, 0, 0.2}, short_of_it{hit_x - 0.0045, 30, 0, 0.2};
  std::vector<KinodynamicCar::State> samples;
  m.edge_samples(touching, straight_brake, Direction::kForward, samples);
  ASSERT_EQ(samples.size(), 10u);
  EXPECT_TRUE(m.checker().is_free(touching[0], touching[1], touching[2]));
  for (const auto& st : samples) EXPECT_TRUE(m.checker().is_free(st[0], st[1], st[2])) << st[0];  // every state clear
  KinodynamicCar::State out{};
  EXPECT_EQ(m.propagate(touching, straight_brake, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(m.propagate(short_of_it, straight_brake, Direction::kForward, out)));
  // The same edge integrated backward in time from its end: the same motion, the same answer.
  KinodynamicCar::State end{};
  ASSERT_TRUE(std::isfinite(m.propagate(short_of_it, straight_brake, Direction::kForward, end)));
  EXPECT_TRUE(std::isfinite(m.propagate(end, straight_brake, Direction::kBackward, out)));
  EXPECT_EQ(m.propagate(samples.back(), straight_brake, Direction::kBackward, out), kInf);
  // One connection step of the same motion.
  const KinodynamicCar::Steer brake{0.0, -5.0, 0.05};
  EXPECT_FALSE(m.steer_feasible(touching, brake, m.steer_step(touching, brake, Direction::kForward)));
  EXPECT_TRUE(m.steer_feasible(short_of_it, brake, m.steer_step(short_of_it, brake, Direction::kForward)));
}

// A ramp rising along +x from x = 40 with the given slope, flat before.
MapSnapshotPtr ramp_map(double slope_deg) {
  const double t = std::tan(slope_deg * kDeg);
  return make_map(100, 60, 0.2, {}, [t](double x, double) { return x > 40 ? (x - 40) * t : 0.0; });
}

TEST(KinodynamicCar, RejectsTooSteepTerrainAcceptsGentleSlopes) {
  const KinodynamicCar::State on_ramp{60, 30, 0.0, 2.0};
  const int straight_coast = 2 * 3 + 1;
  for (double slope : {5.0, 10.0, 20.0}) {
    const auto m = make_kinodynamic(ramp_map(slope));
    EXPECT_TRUE(m.is_valid(on_ramp)) << slope;
    KinodynamicCar::State out{};
    EXPECT_TRUE(std::isfinite(m.propagate(on_ramp, straight_coast, Direction::kForward, out))) << slope;
    // Driving up along the slope, across it and diagonally.
    EXPECT_TRUE(m.is_valid({60, 30, kPi / 2, 2.0})) << slope;
    EXPECT_TRUE(m.is_valid({60, 30, kPi / 4, 2.0})) << slope;
  }
  const auto steep = make_kinodynamic(ramp_map(40.0));
  EXPECT_FALSE(steep.is_valid(on_ramp));                    // pitch 40 deg
  EXPECT_FALSE(steep.is_valid({60, 30, kPi / 2, 2.0}));     // roll 40 deg
  EXPECT_TRUE(steep.is_valid({20, 30, 0.0, 2.0}));          // the flat part
  KinodynamicCar::State out{};
  // From the flat part onto the ramp (3 m: the front axle line ends 2.3 m up the ramp).
  EXPECT_EQ(steep.propagate({38.0, 30, 0.0, 6.0}, straight_coast, Direction::kForward, out), kInf);
  EXPECT_EQ(steep.propagate({38.0, 30, kPi, -6.0}, straight_coast, Direction::kForward, out), kInf);  // reversing up
  // The same edge on the 20 degree ramp is fine.
  EXPECT_TRUE(std::isfinite(make_kinodynamic(ramp_map(20.0)).propagate({38.0, 30, 0.0, 3.0}, straight_coast,
                                                                        Direction::kForward, out)));
}

TEST(KinodynamicCar, RejectsRolloverAtSpeedWithFullSteering) {
  const auto flat = make_kinodynamic(make_map(100, 100, 0.2, {}));
  KinodynamicCar::State out{};
  const int full_left_coast = 4 * 3 + 1, mild_left_coast = 3 * 3 + 1;
  // a_y = v^2 tan(25 deg) / 2.6: at 9 m/s 14.5 m/s^2 (index 1.48): rollover; at 5 m/s index 0.46.
  EXPECT_EQ(flat.propagate({50, 50, 0, 9.0}, full_left_coast, Direction::kForward, out), kInf);
  EXPECT_EQ(flat.propagate({50, 50, 0, -9.0}, full_left_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, 5.0}, full_left_coast, Direction::kForward, out)));
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, 9.0}, mild_left_coast, Direction::kForward, out)));
  // Exactly at the boundary speed sqrt(0.8 g L / tan 25) ~ 6.62 m/s.
  const double v_lim = std::sqrt(0.8 * 9.81 * 2.6 / std::tan(25 * kDeg));
  EXPECT_EQ(flat.propagate({50, 50, 0, v_lim + 0.01}, full_left_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, v_lim - 0.01}, full_left_coast, Direction::kForward, out)));
}

TEST(KinodynamicCar, VerticalAccelerationOverACrest) {
  // A sharp crest: up at 15 deg to x = 50, down at 15 deg after.
  const double t = std::tan(15 * kDeg);
  const auto crest = make_kinodynamic(make_map(100, 60, 0.2, {}, [t](double x, double) { return -std::abs(x - 50) * t; }));
  const int straight_coast = 2 * 3 + 1;
  KinodynamicCar::State out{};
  // At 9 m/s the car would leave the ground over the crest; slowly it is fine.
  EXPECT_EQ(crest.propagate({48.0, 30, 0.0, 9.0}, straight_coast, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(crest.propagate({48.5, 30, 0.0, 2.0}, straight_coast, Direction::kForward, out)));
}

TEST(KinodynamicCar, SpeedLimitsAndSignChangePenalty) {
  const auto flat = make_kinodynamic(make_map(100, 100, 0.2, {}));
  KinodynamicCar::State out{};
  const int brake = 2 * 3 + 0, coast = 2 * 3 + 1, accelerate = 2 * 3 + 2;
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 3.0}, brake, Direction::kForward, out), 0.5);  // 3 -> 0.5
  EXPECT_NEAR(out[3], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 0.5}, brake, Direction::kForward, out), 1.5);  // 0.5 -> -2: reverses
  EXPECT_NEAR(out[3], -2.0, 1e-12);
  EXPECT_DOUBLE_EQ(flat.propagate(out, brake, Direction::kBackward, out), 1.5);              // the same edge backwards
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 0.0}, brake, Direction::kForward, out), 0.5);  // from rest: no reversal
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, -1.0}, accelerate, Direction::kForward, out), 1.5);
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 4.0}, coast, Direction::kForward, out), 0.5);
  EXPECT_NEAR(out[0], 52.0, 1e-9);  // 4 m/s for 0.5 s
  // Speed limit: |v| < 10 at every state.
  EXPECT_EQ(flat.propagate({50, 50, 0, 9.0}, accelerate, Direction::kForward, out), kInf);
  EXPECT_EQ(flat.propagate({50, 50, 0, -9.0}, brake, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(flat.propagate({50, 50, 0, 7.4}, accelerate, Direction::kForward, out)));
  EXPECT_FALSE(flat.is_valid({50, 50, 0, 10.0}));
  // Kinematics of a constant acceleration: distance (v0 + v1)/2 * t.
  EXPECT_DOUBLE_EQ(flat.propagate({50, 50, 0, 2.0}, accelerate, Direction::kForward, out), 0.5);
  EXPECT_NEAR(out[0], 50 + (2.0 + 4.5) / 2 * 0.5, 1e-9);
}

}  // namespace
}  // namespace bigha::model_test
