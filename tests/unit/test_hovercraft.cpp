// Hovercraft beyond the model contract (test_model_contract.cpp): sliding in the map frame, thrust,
// torque and limits, damping, walls, and time reversal with damping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model_checks.hpp"

namespace bigha::model_test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The contract's reversal check with damping (the adjoint scheme Backward).
TEST(Hovercraft, TimeReversalWithDamping) {
  HovercraftParams damped;
  damped.linear_damping_per_s = 0.4;
  damped.angular_damping_per_s = 0.7;
  check_reversal(make_hovercraft(blocks_map(), damped), 2000, 1e-9, 6);
}

// A 0.2 m wall across x = 50: an edge crossing it between two clear ends is infeasible.
TEST(Hovercraft, EdgesThroughAThinWallAreInfeasible) {
  Hovercraft m(wall_map(), Footprint{0.4, 0.3}, {48.0, 30, 0, 5, 0, 0}, {80, 30, 0, 0, 0, 0}, tolerance());
  Hovercraft::State out{};
  const Hovercraft::State fast{48.8, 30, 0.0, 4.9, 0, 0};  // 2.45 m per edge
  EXPECT_EQ(m.propagate(fast, 4, Direction::kForward, out), kInf);
  EXPECT_TRUE(std::isfinite(m.propagate({51.5, 30, 0.0, 4.9, 0, 0}, 4, Direction::kForward, out)));
}

TEST(Hovercraft, SlidesInTheMapFrameAndRespectsLimits) {
  const auto m = make_hovercraft(make_map(100, 100, 0.2, {}));
  Hovercraft::State out{};
  const int coast = 1 * 3 + 1, thrust_fwd = 2 * 3 + 1, spin_left = 1 * 3 + 2;
  // Heading north-east but sliding east at 2 m/s: coasting keeps the velocity and the heading.
  ASSERT_DOUBLE_EQ(m.propagate({50, 50, kPi / 4, 2.0, 0.0, 0.0}, coast, Direction::kForward, out), 0.5);
  EXPECT_NEAR(out[0], 51.0, 1e-12);
  EXPECT_NEAR(out[1], 50.0, 1e-12);
  EXPECT_NEAR(out[2], kPi / 4, 1e-12);
  // Thrust accelerates along the heading: dv = a t = 1 m/s along (cos, sin)(pi/4).
  m.propagate({50, 50, kPi / 4, 0.0, 0.0, 0.0}, thrust_fwd, Direction::kForward, out);
  EXPECT_NEAR(out[3], std::cos(kPi / 4), 1e-12);
  EXPECT_NEAR(out[4], std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(out[0], 50 + 0.5 * 2.0 * 0.25 * std::cos(kPi / 4), 1e-12);
  // Torque spins it up: omega 0 -> 0.5 rad/s, heading + 0.125 rad.
  m.propagate({50, 50, 0.0, 0.0, 0.0, 0.0}, spin_left, Direction::kForward, out);
  EXPECT_NEAR(out[5], 0.5, 1e-12);
  EXPECT_NEAR(out[2], 0.125, 1e-12);
  // Limits: speed 5, yaw rate 1.5.
  EXPECT_EQ(m.propagate({50, 50, 0.0, 4.8, 0.0, 0.0}, thrust_fwd, Direction::kForward, out), kInf);
  EXPECT_EQ(m.propagate({50, 50, 0.0, 0.0, 0.0, 1.4}, spin_left, Direction::kForward, out), kInf);
  EXPECT_FALSE(m.is_valid({50, 50, 0.0, 4.0, 3.1, 0.0}));
  EXPECT_TRUE(m.is_valid({50, 50, 0.0, 4.0, 2.9, 0.0}));
}

TEST(Hovercraft, DampingSlowsItDown) {
  HovercraftParams p;
  p.linear_damping_per_s = 0.5;
  const auto m = make_hovercraft(make_map(100, 100, 0.2, {}), p);
  Hovercraft::State out{};
  m.propagate({50, 50, 0.0, 2.0, 0.0, 0.0}, 4, Direction::kForward, out);
  EXPECT_NEAR(out[3], 2.0 * std::exp(-0.25), 1e-12);
}

}  // namespace
}  // namespace bigha::model_test
