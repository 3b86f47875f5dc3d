#pragma once
// Local steering by shooting, for the models without an analytic steering function (the
// kinodynamic car and the hovercraft): the controls of a short motion are piecewise constant over
// K blocks of integration steps, and its duration is free; a damped Gauss-Newton iteration
// (Levenberg-Marquardt with minimum-norm steps, as the problem has more unknowns than end
// conditions) moves them until the motion ends on the target state.
//
// The unknowns are normalised to [-1, 1] (the caller maps them to seconds and to its control
// limits), so one damping serves all of them; the Jacobian is taken by forward differences of the
// rollout, which is cheap next to the collision checks of the result. Obstacles play no part here:
// the caller checks the motion it gets back.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "bigha/core/models/connection.hpp"

namespace bigha {

struct ShootingSettings {
  double tolerance = 1e-9;  // largest |residual| accepted (the model's units: m, rad, m/s, rad/s)
  int max_iterations = 8;   // converging solves take 3-5 (quadratic convergence); the rest are not worth it
  // A solve still this far off after `check_after` iterations is given up: converging ones are
  // within 1e-3 by then (measured on near-meets of race-2), so it saves the rest of the iterations.
  int check_after = 3;
  double still_off = 1e-1;
};

// residual(q, r) writes the end-state error of parameters q (entries in [-1, 1]) into r and returns
// false when the rollout is meaningless (e.g. a non-finite state). Returns whether |r| <= tolerance
// was reached; q holds the last accepted parameters.
template <int R, int P, class Residual>
bool shoot(Residual&& residual, Eigen::Matrix<double, P, 1>& q, const ShootingSettings& settings = {}) {
  using VecR = Eigen::Matrix<double, R, 1>;
  using VecP = Eigen::Matrix<double, P, 1>;
  VecR r;
  if (!residual(q, r)) return false;
  double lambda = 1e-4;
  for (int it = 0; it < settings.max_iterations; ++it) {
    if (r.cwiseAbs().maxCoeff() <= settings.tolerance) return true;
    if (it == settings.check_after && r.cwiseAbs().maxCoeff() > settings.still_off) return false;
    Eigen::Matrix<double, R, P> jac;
    for (int j = 0; j < P; ++j) {
      VecP qj = q;
      const double h = q[j] > 0 ? -1e-7 : 1e-7;  // step into the box
      qj[j] += h;
      VecR rj;
      if (!residual(qj, rj)) return false;
      jac.col(j) = (rj - r) / h;
    }
    const Eigen::Matrix<double, R, R> jjt = jac * jac.transpose();
    bool accepted = false;
    for (int tries = 0; tries < 10 && !accepted; ++tries) {
      Eigen::Matrix<double, R, R> a = jjt;
      a.diagonal().array() += lambda;
      const VecP step = -jac.transpose() * a.ldlt().solve(r);
      const VecP next = (q + step).cwiseMax(-1.0).cwiseMin(1.0);
      VecR rn;
      if (residual(next, rn) && rn.squaredNorm() < r.squaredNorm()) {
        q = next;
        r = rn;
        lambda = std::max(lambda * 0.1, 1e-12);
        accepted = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted) return false;
  }
  return r.cwiseAbs().maxCoeff() <= settings.tolerance;
}

// The durations in [lo, hi] at which a motion may exist, as one window [first, last], or false when
// there is none: the connection is then refused before any rollout. possible(T, w) must be a
// necessary condition that holds for SOME duration within w of T whenever one of them is feasible
// (e.g. each inequality tested with its Lipschitz constant times w as slack), so that sampling
// cannot miss a narrow feasible set between samples.
template <class Possible>
bool duration_window(double lo, double hi, Possible&& possible, double& first, double& last, int samples = 24) {
  const double w = 0.5 * (hi - lo) / samples;  // every duration lies within w of a sample
  bool any = false;
  for (int k = 0; k < samples; ++k) {
    const double t = lo + (2 * k + 1) * w;
    if (!possible(t, w)) continue;
    if (!any) first = t - w;
    last = t + w;
    any = true;
  }
  return any;
}

// Maps a normalised unknown in [-1, 1] onto [lo, hi].
inline double from_unit(double q, double lo, double hi) { return lo + 0.5 * (q + 1.0) * (hi - lo); }
inline double to_unit(double x, double lo, double hi) {
  return hi > lo ? std::clamp(2.0 * (x - lo) / (hi - lo) - 1.0, -1.0, 1.0) : 0.0;
}

// The motions both shooting models use: `steps` integration steps of one duration (the unknown
// total in [t_lo, t_hi], divided by steps), two controls (ranges lo..hi) held over each of up to
// kShootBlocks blocks of steps. Unknown 0 is the duration, 1..K the first control per block, K+1..2K
// the second.
constexpr int kShootBlocks = 4;
constexpr int kShootUnknowns = 1 + 2 * kShootBlocks;
using ShootParams = Eigen::Matrix<double, kShootUnknowns, 1>;

struct BlockSchedule {
  int steps = 1;
  double t_lo = 0, t_hi = 0;
  std::array<double, 2> lo{}, hi{};
  double step_s(const ShootParams& q) const { return from_unit(q[0], t_lo, t_hi) / steps; }
  void controls(const ShootParams& q, int step, double& a, double& b) const {
    const int k = step * std::min(kShootBlocks, steps) / steps;
    a = from_unit(q[1 + k], lo[0], hi[0]);
    b = from_unit(q[1 + kShootBlocks + k], lo[1], hi[1]);
  }
  // Every block at the same controls, the duration at t.
  void set_uniform(ShootParams& q, double t, double a, double b) const {
    q[0] = to_unit(t, t_lo, t_hi);
    for (int k = 0; k < kShootBlocks; ++k) {
      q[1 + k] = to_unit(a, lo[0], hi[0]);
      q[1 + kShootBlocks + k] = to_unit(b, lo[1], hi[1]);
    }
  }
};

// connect() of a shooting model (connection.hpp) once it has a window [t_first, t_last] of possible
// durations and a guess inside it: steps for a little more than the guess first (short steps resolve
// short motions), then for more; for each, solve (residual: the model's fast rollout of a schedule's
// parameters; initial: the first parameters), then integrate the solution with the model's own
// steer_step, check every step (steer_feasible) and the cost. Backward: `from` is v, and the motion is
// anchored on `anchor` (u) at its end.
template <int R, class M, class Residual, class Initial, class MakeSteer>
std::optional<Connection<typename M::State, typename M::Steer>> shoot_connection(
    const M& model, const typename M::State& from, const typename M::State& anchor, Direction dir, double max_cost,
    double t_first, double t_last, double guess, double dt_s, int max_steps, std::array<double, 2> lo,
    std::array<double, 2> hi, Residual&& residual, Initial&& initial, MakeSteer&& make_steer) {
  for (const double stretch : {1.25, 2.5}) {
    BlockSchedule plan;
    plan.steps = std::clamp(static_cast<int>(std::ceil(stretch * guess / dt_s)), 1, max_steps);
    plan.t_lo = t_first;
    plan.t_hi = std::min(t_last, plan.steps * dt_s);
    plan.lo = lo;
    plan.hi = hi;
    if (!(plan.t_lo < plan.t_hi)) continue;
    ShootParams q;
    initial(plan, std::clamp(guess, plan.t_lo, plan.t_hi), q);
    auto of_plan = [&](const ShootParams& x, Eigen::Matrix<double, R, 1>& r) {
      connect_work_steps += static_cast<uint64_t>(plan.steps);
      return residual(plan, x, r);
    };
    if (!shoot<R, kShootUnknowns>(of_plan, q)) continue;

    Connection<typename M::State, typename M::Steer> c;
    const double h = plan.step_s(q);
    c.states.push_back(from);
    bool ok = true;
    for (int i = 0; i < plan.steps && ok; ++i) {
      double a, b;
      plan.controls(q, i, a, b);
      const typename M::Steer step = make_steer(a, b, h);
      const typename M::State next = model.steer_step(c.states.back(), step, Direction::kForward);
      ok = model.steer_feasible(c.states.back(), step, next);
      ++connect_work_steps;
      c.states.push_back(next);
      c.steers.push_back(step);
    }
    if (!ok) continue;
    if (dir == Direction::kBackward && !anchor_at_end(model, c, anchor)) continue;
    c.cost = model.connection_cost(c.states, c.steers);
    if (c.cost < max_cost) return c;
  }
  return std::nullopt;
}

}  // namespace bigha
