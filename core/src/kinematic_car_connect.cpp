// The kinematic car's exact connection: the shortest collision-free Reeds-Shepp path, driven in
// integration steps (kinematic_car.hpp), and its paper-mode straight bridge.
#include <algorithm>

#include "bigha/core/models/kinematic_car.hpp"

namespace bigha {

std::optional<Connection<KinematicCar::State, KinematicCar::Steer>> KinematicCar::connect(const State& u, const State& v,
                                                                                         Direction dir,
                                                                                         double max_cost) const {
  if (!(connect_radius_m_ > 0)) return std::nullopt;
  // Backward: the motion from v to u, anchored on u afterwards.
  const State& from = dir == Direction::kForward ? u : v;
  const State& to = dir == Direction::kForward ? v : u;
  struct Word {
    ReedsSheppPath path;
    double cost;
  };
  std::vector<Word> words;
  for (const ReedsSheppPath& p : reeds_shepp_paths(from[0], from[1], from[2], to[0], to[1], to[2], connect_radius_m_)) {
    double cost = 0;
    bool drivable = true;
    for (int i = 0; i < p.num_segments; ++i) {
      const double l = p.segment_m[i];
      cost += std::abs(l) * (l < 0 ? params_.reverse_penalty : 1.0);
      if (std::abs(l) > 1e-9 && !((l > 0 ? forward_speed_ : reverse_speed_) > 0)) drivable = false;
    }
    if (drivable && cost < max_cost) words.push_back({p, cost});
  }
  std::stable_sort(words.begin(), words.end(), [](const Word& a, const Word& b) { return a.cost < b.cost; });

  const double curvature = 1.0 / connect_radius_m_;
  // Segments shorter than this are left out: a step of a few nanometres is not a motion anyone can
  // time (its duration would be below the rounding of the path's time stamps). The end then misses
  // v by at most this much per segment, which the join absorbs (it drives v's Backward branch from
  // wherever the connection ends).
  constexpr double kShortestSegmentM = 1e-4;
  Connection<State, Steer> c;
  for (const Word& w : words) {
    c.states.assign(1, from);
    c.steers.clear();
    bool free = true;
    for (int i = 0; i < w.path.num_segments && free; ++i) {
      const double l = w.path.segment_m[i];
      if (!(std::abs(l) >= kShortestSegmentM)) continue;
      const double speed = l > 0 ? forward_speed_ : reverse_speed_;
      const int n = std::max(1, static_cast<int>(std::ceil(std::abs(l) / (speed * params_.dt_s) - 1e-9)));
      const char t = w.path.type[i];
      const Steer step{t == 'L' ? curvature : (t == 'R' ? -curvature : 0.0), l / n, speed};
      for (int k = 0; k < n; ++k) {
        const State next = steer_step(c.states.back(), step, Direction::kForward);
        ++connect_work_steps;
        if (!steer_feasible(c.states.back(), step, next)) {
          free = false;
          break;
        }
        c.states.push_back(next);
        c.steers.push_back(step);
      }
    }
    if (!free || c.steers.empty()) continue;
    if (dir == Direction::kBackward && !anchor_at_end(*this, c, u)) continue;
    // The end that is not anchored is v up to the left-out segments and RS rounding: a guard.
    const State& loose = dir == Direction::kForward ? c.states.back() : c.states.front();
    if (!(state_gap(loose, v, kPeriodic) <= 5 * kShortestSegmentM)) continue;
    c.cost = connection_cost(c.states, c.steers);
    return c;
  }
  return std::nullopt;
}

bool KinematicCar::steer_feasible(const State& a, const Steer& u, const State& b) const {
  const double top = u.ds_m > 0 ? forward_speed_ : reverse_speed_;  // the speed a connection drives at
  if (!(top > 0) || !(std::abs(u.speed_mps - top) <= 1e-6 * top)) return false;
  if (!(std::abs(u.ds_m) <= top * params_.dt_s * (1 + 1e-9))) return false;  // the integration spacing
  if (!(u.curvature >= min_curvature_ - 1e-9 && u.curvature <= max_curvature_ + 1e-9)) return false;
  auto pose_at = [&](double f) {  // the step's arc, shorter
    PlanarPose q{a[0], a[1], std::cos(a[2]), std::sin(a[2])};
    arc_advance(q.x, q.y, q.c, q.s, u.curvature, f * u.ds_m);
    return q;
  };
  return sweep_free(checker_, pose_at(0.0), PlanarPose{b[0], b[1], std::cos(b[2]), std::sin(b[2])},
                    arc_bend_m(u.curvature * u.ds_m, u.ds_m, circumscribed_m_), pose_at);
}

// The paper mode's bridge: a linear drift and turn, by the motion rule.
bool KinematicCar::straight_line_free(const State& a, const State& b) const {
  return drift_free(checker_, a, b, circumscribed_m_);
}

}  // namespace bigha
