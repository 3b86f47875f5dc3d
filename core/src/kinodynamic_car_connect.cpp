// The kinodynamic car's exact connection (local steering by shooting, kinodynamic_car.hpp) and its
// step and bridge checks.
#include <algorithm>

#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/reeds_shepp.hpp"
#include "bigha/core/models/shooting.hpp"

namespace bigha {

namespace {
constexpr int kMaxSteps = 60;  // 3 s at dt = 0.05 s: connections are local
}  // namespace

bool KinodynamicCar::steer_feasible(const State& a, const Steer& u, const State& b) const {
  if (!(u.dt_s > 0 && u.dt_s <= params_.dt_s * (1 + 1e-9))) return false;
  if (!(u.curvature >= min_curvature_ - 1e-9 && u.curvature <= max_curvature_ + 1e-9)) return false;
  if (!(u.accel_mps2 >= min_accel_ - 1e-9 && u.accel_mps2 <= max_accel_ + 1e-9)) return false;
  if (!speed_ok(a[3]) || !speed_ok(b[3])) return false;
  // Both ends with this step's curvature (an edge checks all its states with its control).
  if (!state_ok(b[0], b[1], b[2], std::cos(b[2]), std::sin(b[2]), b[3], u.curvature)) return false;
  if (!dynamics_ok(a[0], a[1], std::cos(a[2]), std::sin(a[2]), a[3], u.curvature)) return false;
  // The footprint by the edges' own step check (the motion rule, with the clearance certificates of
  // a and b).
  const Integrator before{a[0], a[1], a[2], a[3], std::cos(a[2]), std::sin(a[2])};
  const Integrator after{b[0], b[1], b[2], b[3], std::cos(b[2]), std::sin(b[2])};
  EdgeCollision collision(checker_, circumscribed_m_, u.dt_s * std::max(std::abs(a[3]), std::abs(b[3])));
  collision.start_from(0, a[0], a[1]);
  return step_free(before, after, u.curvature, u.accel_mps2 * u.dt_s, 1.0, u.dt_s, true, collision, 1);
}

std::optional<Connection<KinodynamicCar::State, KinodynamicCar::Steer>> KinodynamicCar::stop_motion(const State& s) const {
  if (!is_valid(s)) return std::nullopt;
  Connection<State, Steer> c;
  c.states.push_back(s);
  if (s[3] == 0.0) return c;
  const double hardest = s[3] > 0 ? min_accel_ : max_accel_;  // the hardest braking of the control set
  if (!(hardest * s[3] < 0)) return std::nullopt;              // no control slows the car down
  const double steps = std::max(1.0, std::ceil(std::abs(s[3] / hardest) / params_.dt_s));
  if (!(steps <= 100000)) return std::nullopt;  // a crawl of a deceleration: not a stop
  // Steps of dt at the constant deceleration that reaches rest in a whole number of them (no longer
  // than the hardest braking; whole steps keep the time stamps clean for the validator); a control
  // set whose hull lacks that deceleration brakes hardest in shortened steps instead.
  const double k = std::clamp(0.0, min_curvature_, max_curvature_);
  Steer u{k, -s[3] / (steps * params_.dt_s), params_.dt_s};
  if (!(u.accel_mps2 >= min_accel_ && u.accel_mps2 <= max_accel_)) u = {k, hardest, std::abs(s[3] / hardest) / steps};
  for (int i = 0; i < static_cast<int>(steps); ++i) {
    const State a = c.states.back();
    State b = steer_step(a, u, Direction::kForward);
    if (i + 1 == static_cast<int>(steps)) b[3] = 0.0;  // at rest up to the rounding of n steps of v + a h
    if (!steer_feasible(a, u, b)) return std::nullopt;
    c.steers.push_back(u);
    c.states.push_back(b);
  }
  c.cost = connection_cost(c.states, c.steers);
  return c;
}

bool KinodynamicCar::straight_line_free(const State& a, const State& b) const {
  const double dtheta = angle_diff(b[2], a[2]);
  // The footprint by the motion rule (a linear drift and turn); the speed and terrain limits at
  // states sampled every half cell.
  if (!drift_free(checker_, a, b, circumscribed_m_)) return false;
  const int n = sweep_subdivisions(std::hypot(b[0] - a[0], b[1] - a[1]), dtheta, circumscribed_m_,
                                   checker_.map().grid.resolution_m);
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    if (!is_valid({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), wrap_angle(a[2] + t * dtheta), a[3] + t * (b[3] - a[3])}))
      return false;
  }
  return true;
}

std::optional<Connection<KinodynamicCar::State, KinodynamicCar::Steer>> KinodynamicCar::connect(const State& u, const State& v,
                                                                                               Direction dir,
                                                                                               double max_cost) const {
  // Backward: the motion from v to u, anchored on u afterwards.
  const State& from = dir == Direction::kForward ? u : v;
  const State& to = dir == Direction::kForward ? v : u;
  const double lower = cost_lower_bound(from, to);
  if (!(lower < max_cost)) return std::nullopt;
  const double max_accel = std::max(std::abs(min_accel_), std::abs(max_accel_));
  const double top = params_.max_speed_mps;
  // Necessary conditions for a motion of duration T: the speed change within the accelerations, and
  // a path at least as long as the Reeds-Shepp distance (curvature <= the largest the steering
  // allows) within the longest distance |v(t)| <= min(top, |v0| + A t, |v1| + A (T - t)) covers.
  // Tested with slack: each side's slope times w (duration_window).
  const double max_k = std::max(std::abs(min_curvature_), std::abs(max_curvature_));
  const double rs = max_k > 0 ? reeds_shepp_length(from[0], from[1], from[2], to[0], to[1], to[2], 1.0 / max_k)
                              : std::hypot(to[0] - from[0], to[1] - from[1]);
  const double t_cap = kMaxSteps * params_.dt_s, t_min = std::max(lower, 1e-3);
  auto possible = [&](double t, double w) {
    const double dv = to[3] - from[3];
    if (!(dv >= min_accel_ * t - max_accel * w - 1e-9 && dv <= max_accel_ * t + max_accel * w + 1e-9)) return false;
    double reach = 0;
    constexpr int kSlices = 16;
    for (int i = 0; i < kSlices; ++i) {
      const double tau = t * (i + 0.5) / kSlices;
      reach += std::min({top, std::abs(from[3]) + max_accel * tau, std::abs(to[3]) + max_accel * (t - tau)});
    }
    return rs <= reach * t / kSlices * (1 + 1e-6) + top * w + 1e-9;
  };
  double t_first = 0, t_last = 0;
  if (!duration_window(t_min, t_cap, possible, t_first, t_last)) return std::nullopt;
  t_first = std::max(t_first, t_min);
  t_last = std::min(t_last, t_cap);
  if (!(t_first < max_cost)) return std::nullopt;  // the cost is at least the duration
  const double mean_speed = 0.5 * (from[3] + to[3]);
  const double dtheta = angle_diff(to[2], from[2]);
  // A first duration: the distance at the mean speed where the car moves, else the window's start.
  const double dist = std::hypot(to[0] - from[0], to[1] - from[1]);
  const double guess = std::clamp(std::abs(mean_speed) > 0.2 ? dist / std::abs(mean_speed) : t_first, t_first, t_last);
  const double c0 = std::cos(from[2]), s0 = std::sin(from[2]);
  // The same steps as steer_step (one Integrator), the heading's (cos, sin) carried along.
  auto residual = [&](const BlockSchedule& plan, const ShootParams& q, Eigen::Matrix<double, 4, 1>& r) {
    const double h = plan.step_s(q);
    Integrator in{from[0], from[1], from[2], from[3], c0, s0};
    for (int i = 0; i < plan.steps; ++i) {
      double k, a;
      plan.controls(q, i, k, a);
      in.step(k, a * h, 1.0, h);
    }
    r << in.x - to[0], in.y - to[1], angle_diff(in.th, to[2]), in.v - to[3];
    return r.allFinite();
  };
  // Start from one curvature that turns the heading over the guessed arc, and one acceleration.
  auto initial = [&](const BlockSchedule& plan, double t0, ShootParams& q) {
    plan.set_uniform(q, t0, std::abs(mean_speed) > 0.1 ? dtheta / (mean_speed * t0) : 0.0, (to[3] - from[3]) / t0);
  };
  return shoot_connection<4>(*this, from, u, dir, max_cost, t_first, t_last, guess, params_.dt_s, kMaxSteps,
                             {min_curvature_, min_accel_}, {max_curvature_, max_accel_}, residual, initial,
                             [](double k, double a, double h) { return Steer{k, a, h}; });
}

}  // namespace bigha
