#pragma once
#include <cmath>
#include <numbers>

namespace bigha {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Wraps an angle to [-pi, pi). Unlike a single +-2pi step this is correct for any finite input; an
// angle already in range comes back bit for bit (a start heading stays the exact heading given).
inline double wrap_angle(double a) {
  if (a >= -kPi && a < kPi) return a;
  double w = std::fmod(a + kPi, kTwoPi);
  if (w < 0) w += kTwoPi;
  w -= kPi;
  return w >= kPi ? -kPi : w;  // guard the rounding case fmod(...) == 2pi - ulp
}

// Signed smallest difference a - b, in [-pi, pi).
inline double angle_diff(double a, double b) { return wrap_angle(a - b); }

}  // namespace bigha
