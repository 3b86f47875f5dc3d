#pragma once
// Small helpers for the models' exact, time-reversible planar integration steps.
//
// A constant-curvature step of signed arc length ds and curvature k turns the heading by
// dtheta = k ds and moves the position along the chord: length ds * sinc(dtheta / 2) in the direction
// of the mid-step heading theta + dtheta / 2. Driving the same step with -ds from the end pose lands
// exactly on the start pose (same mid-step heading, opposite chord), so forward and backward
// integration are inverses up to rounding. Headings are carried as (cos, sin) pairs and rotated by
// the half-step angle, so a step needs no libm call.
#include <cmath>

#include "bigha/core/angles.hpp"

namespace bigha {

// wrap_angle for a heading that an edge moved at most a few turns past [-pi, pi): a compare and an
// add instead of fmod on the hot path.
inline double wrap_near(double a) {
  if (a >= -kPi && a < kPi) return a;
  if (a >= kPi && a < 3 * kPi) return a - kTwoPi;
  if (a < -kPi && a >= -3 * kPi) return a + kTwoPi;
  return wrap_angle(a);
}

// sin and cos of a small angle. Taylor series to x^9 / x^10 below 0.1 rad (truncation < 1e-19, i.e.
// correctly rounded in practice), libm above.
[[gnu::always_inline]] inline void sincos_small(double x, double& s, double& c) {
  if (std::abs(x) > 0.1) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double x2 = x * x;
  s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))));
  c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0))));
}

// sin(x) / x, 1 at 0.
[[gnu::always_inline]] inline double sinc_small(double x) {
  if (std::abs(x) > 0.1) return std::sin(x) / x;
  const double x2 = x * x;
  return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)));
}

// (c, s) rotated by the angle whose cosine and sine are (rc, rs).
inline void rotate(double& c, double& s, double rc, double rs) {
  const double c2 = c * rc - s * rs;
  s = s * rc + c * rs;
  c = c2;
}

// One arc step: the pose (x, y) with heading (c, s) moves by the signed chord `chord` and turns by the
// angle with half-angle cosine/sine (hc, hs).
inline void arc_step(double& x, double& y, double& c, double& s, double chord, double hc, double hs) {
  rotate(c, s, hc, hs);  // mid-step heading
  x += chord * c;
  y += chord * s;
  rotate(c, s, hc, hs);  // end heading
}

// The pose reached from (x, y, c, s) along an arc of curvature k (1/m) and signed length ds (m):
// the same exact step as arc_step's.
inline void arc_advance(double& x, double& y, double& c, double& s, double k, double ds) {
  const double half = 0.5 * k * ds;
  double hs, hc;
  sincos_small(half, hs, hc);
  arc_step(x, y, c, s, ds * sinc_small(half), hc, hs);
}

}  // namespace bigha
