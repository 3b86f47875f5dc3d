// The hovercraft's exact connection (local steering by shooting, hovercraft.hpp) and its step and
// bridge checks.
#include <algorithm>

#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/shooting.hpp"

namespace bigha {

namespace {
// 1.5 s at dt = 0.05 s: connections are local. Longer ones cost many rollouts and succeeded no more
// often on race-2's near-meets (while 3 s cost 1.2x the instructions per Bi-IGHA* expansion).
constexpr int kMaxSteps = 30;
}  // namespace

bool Hovercraft::steer_feasible(const State& a, const Steer& u, const State& b) const {
  if (!(u.dt_s > 0 && u.dt_s <= params_.dt_s * (1 + 1e-9))) return false;
  if (!(std::abs(u.thrust_mps2) <= params_.thrust_mps2 * (1 + 1e-9) + 1e-12)) return false;
  if (!(std::abs(u.torque_radps2) <= params_.torque_radps2 * (1 + 1e-9) + 1e-12)) return false;
  if (!limits_ok(b[3], b[4], b[5])) return false;
  // The footprint by the motion rule: inside a step the craft drifts in a straight line and turns at
  // a constant rate (as in propagate).
  return drift_free(checker_, a, b, circumscribed_m_);
}

// The paper mode's bridge: the footprint by the motion rule (a linear drift and turn), the velocity
// limits at states sampled every half cell.
bool Hovercraft::straight_line_free(const State& a, const State& b) const {
  if (!drift_free(checker_, a, b, circumscribed_m_)) return false;
  const double dtheta = angle_diff(b[2], a[2]);
  const int n = sweep_subdivisions(std::hypot(b[0] - a[0], b[1] - a[1]), dtheta, circumscribed_m_,
                                   checker_.map().grid.resolution_m);
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    if (!limits_ok(a[3] + t * (b[3] - a[3]), a[4] + t * (b[4] - a[4]), a[5] + t * (b[5] - a[5]))) return false;
  }
  return true;
}

std::optional<Connection<Hovercraft::State, Hovercraft::Steer>> Hovercraft::connect(const State& u, const State& v,
                                                                                   Direction dir, double max_cost) const {
  // Backward: the motion from v to u, anchored on u afterwards.
  const State& from = dir == Direction::kForward ? u : v;
  const State& to = dir == Direction::kForward ? v : u;
  const double lower = cost_lower_bound(from, to);
  if (!(lower < max_cost)) return std::nullopt;
  const HovercraftParams& p = params_;
  // Necessary conditions for a motion of duration T with |acceleration| <= a and |yaw acceleration|
  // <= alpha and no damping (thrust along the heading is one such acceleration):
  //   |v1 - v0| <= a T  and  |p1 - p0 - (v0 + v1) T / 2| <= a (T^2 / 4 + dt T / 2),
  // and the same for the heading with omega and alpha (its change taken modulo 2 pi). T^2 / 4 is the
  // bound for a continuous acceleration; the splitting scheme applies it as kicks at the ends of
  // each step, which can exceed it by up to a dt T / 2. Tested with slack: each side's slope times
  // w (duration_window). With damping no duration is ruled out.
  const bool undamped = p.linear_damping_per_s == 0 && p.angular_damping_per_s == 0;
  const double t_cap = kMaxSteps * p.dt_s;
  const double mean_vx = 0.5 * (from[3] + to[3]), mean_vy = 0.5 * (from[4] + to[4]), mean_w = 0.5 * (from[5] + to[5]);
  auto possible = [&](double t, double w) {
    if (!undamped) return true;
    const double a = p.thrust_mps2, alpha = p.torque_radps2, slack = 1e-9;
    const double spread = 0.25 * t * t + 0.5 * p.dt_s * t, spread_slope = 0.5 * t_cap + 0.5 * p.dt_s;
    if (std::hypot(to[3] - from[3], to[4] - from[4]) > a * (t + w) + slack) return false;
    const double ex = to[0] - from[0] - mean_vx * t, ey = to[1] - from[1] - mean_vy * t;
    if (std::hypot(ex, ey) > a * spread + (std::hypot(mean_vx, mean_vy) + a * spread_slope) * w + slack) return false;
    if (std::abs(to[5] - from[5]) > alpha * (t + w) + slack) return false;
    const double turn = angle_diff(to[2] - from[2] - mean_w * t, 0.0);
    const double turn_room = alpha * spread + (std::abs(mean_w) + alpha * spread_slope) * w;
    return std::abs(turn) <= turn_room + slack || turn_room >= kPi;
  };
  double t_first = 0, t_last = 0;
  if (!duration_window(std::max(lower, 1e-3), t_cap, possible, t_first, t_last)) return std::nullopt;
  t_first = std::max(t_first, std::max(lower, 1e-3));
  t_last = std::min(t_last, t_cap);
  if (!(t_first < max_cost)) return std::nullopt;  // the cost is at least the duration
  const double dist = std::hypot(to[0] - from[0], to[1] - from[1]);
  const double mean_speed = 0.5 * (std::hypot(from[3], from[4]) + std::hypot(to[3], to[4]));
  const double guess = std::clamp(mean_speed > 0.2 ? dist / mean_speed : t_first, t_first, t_last);
  const double c0 = std::cos(from[2]), s0 = std::sin(from[2]);
  // The same steps as steer_step, with the heading carried as (cos, sin) through the integrator.
  auto residual = [&](const BlockSchedule& plan, const ShootParams& q, Eigen::Matrix<double, 6, 1>& r) {
    const double h = plan.step_s(q);
    Integrator in(*this, from, c0, s0, Control{0, 0}, h);
    for (int i = 0; i < plan.steps; ++i) {
      double thrust, torque;
      plan.controls(q, i, thrust, torque);
      in.half_thrust = 0.5 * h * thrust;
      in.half_torque = 0.5 * h * torque;
      in.step();
    }
    r << in.x - to[0], in.y - to[1], angle_diff(in.th, to[2]), in.vx - to[3], in.vy - to[4], in.w - to[5];
    return r.allFinite();
  };
  // Start from the thrust along the mean heading that the velocity change asks for, and no torque.
  auto initial = [&](const BlockSchedule& plan, double t0, ShootParams& q) {
    const double mid = from[2] + 0.5 * angle_diff(to[2], from[2]);
    plan.set_uniform(q, t0, ((to[3] - from[3]) * std::cos(mid) + (to[4] - from[4]) * std::sin(mid)) / t0, 0.0);
  };
  return shoot_connection<6>(*this, from, u, dir, max_cost, t_first, t_last, guess, p.dt_s, kMaxSteps,
                             {-p.thrust_mps2, -p.torque_radps2}, {p.thrust_mps2, p.torque_radps2}, residual, initial,
                             [](double thrust, double torque, double h) { return Steer{thrust, torque, h}; });
}

}  // namespace bigha
