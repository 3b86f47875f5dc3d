#pragma once
// The motion rule and the footprint checks of one edge.
//
// The one motion rule (FastCollisionChecker::motion_free, DESIGN.md section 3): a motion from pose a
// to pose b is free when the convex hull of the footprints at a and b, grown by the motion's bend, is
// free, where the bend bounds how far any footprint point strays from the straight segment between
// its two end positions. Motions whose bend exceeds kMaxBendM are cut into pieces first
// (sweep_free), which divides the bend by the square of their number. Edges' steps, connection steps,
// paper-mode bridges and the path validator (which replays edges and checks connection steps with
// the model's steer_feasible) all use it, so what one accepts the others accept.
//
// Bends of the models' motions (a path's distance from its chord, i.e. from the linear
// interpolation of its ends, is at most max |p''| / 8 over the unit parameter):
//   arc_bend_m   an arc of constant curvature k, length ds, dtheta = k ds: a rotation about the turning
//                centre; a point at distance rho <= 1 / |k| + reach from it has |p''| = rho dtheta^2,
//                so bend <= |dtheta| (|ds| + reach |dtheta|) / 8 (0 for a straight step);
//   spin_bend_m  a linear drift with the heading turning at a constant rate (the hovercraft's step, a
//                straight bridge): the drift is linear, so only the turn bends: reach dtheta^2 / 8.
//
// Edges: each step in integration order, from the edge's start vertex (valid, not re-checked) to
// state `index`; runs of states certified at once by the clearance field. If a state's centre has
// clearance c (a lower bound of its distance to any obstacle, the outside of the map included) and
// c exceeds the footprint's circumscribed radius R, then every pose whose centre lies within c - R of
// it is collision free too, whatever its heading. Centres k steps later lie within k * step_reach of
// it along the motion (step_reach bounds one step's arc length), so the next
// ceil((c - R) / step_reach) - 1 states and the steps up to them need no look-up at all. A step
// between two states whose margins (c - R) add up to more than step_reach is free too: each of its
// poses lies within one of the two certified discs. Every other step goes to the motion rule.
#include <cmath>
#include <limits>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"

namespace bigha {

// Bend of an arc step (see above), metres.
inline double arc_bend_m(double dtheta, double ds, double reach_m) {
  const double t = std::abs(dtheta);
  return 0.125 * t * (std::abs(ds) + reach_m * t);
}
// Bend of a linear drift with a constant turn rate, metres.
inline double spin_bend_m(double dtheta, double reach_m) { return 0.125 * reach_m * dtheta * dtheta; }

// The largest bend tested in one piece: the hull is grown by the bend, so a motion is refused only
// where an obstacle lies within about twice this of what the footprint really sweeps.
inline constexpr double kMaxBendM = 0.005;

// The motion rule with the cut into pieces. pose_at(f) gives the pose at fraction f of the parameter
// the bend was computed for (arc length for arcs, time for spin_bend_m's drift).
template <class PoseAt>
bool sweep_free(const FastCollisionChecker& checker, const PlanarPose& a, const PlanarPose& b, double bend_m,
                PoseAt&& pose_at) {
  if (bend_m <= kMaxBendM) return checker.motion_free(a, b, bend_m);
  const double pieces = std::ceil(std::sqrt(bend_m / kMaxBendM));
  if (!(pieces <= 1e5)) return false;  // no motion of a model bends this far (or a NaN)
  const int n = static_cast<int>(pieces);
  const double piece_bend = bend_m / (pieces * pieces);
  PlanarPose prev = a;
  for (int q = 1; q <= n; ++q) {
    const PlanarPose next = q == n ? b : pose_at(static_cast<double>(q) / n);
    if (!checker.motion_free(prev, next, piece_bend)) return false;
    prev = next;
  }
  return true;
}

// A linear drift turning at a constant rate (the hovercraft's step, a paper-mode bridge) from the
// pose (x, y, theta) of state a (its first three values) to that of b, by the motion rule.
template <class S>
bool drift_free(const FastCollisionChecker& checker, const S& a, const S& b, double reach_m) {
  const double dtheta = angle_diff(b[2], a[2]);
  auto pose_at = [&](double t) {
    const double th = a[2] + t * dtheta;
    return PlanarPose{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), std::cos(th), std::sin(th)};
  };
  return sweep_free(checker, pose_at(0.0), PlanarPose{b[0], b[1], std::cos(b[2]), std::sin(b[2])},
                    spin_bend_m(dtheta, reach_m), pose_at);
}

class EdgeCollision {
 public:
  EdgeCollision(const FastCollisionChecker& checker, double circumscribed_m, double step_reach_m)
      : checker_(checker), circumscribed_m_(circumscribed_m), step_reach_m_(step_reach_m) {}

  // The step from pose a (state index - 1, whose step passed) to pose b (state `index`), with the
  // step's bend and pose_at for sweep_free: free by a certificate, or by the motion rule (which
  // includes b's own footprint).
  template <class PoseAt>
  bool step_free(int index, const PlanarPose& a, const PlanarPose& b, double bend_m, PoseAt&& pose_at) {
    const double prev_margin = last_margin_;
    if (index <= covered_) {
      last_margin_ = cert_margin_ - (index - cert_index_) * step_reach_m_;
      return true;  // the certificate's disc holds the whole step
    }
    const double clearance = checker_.map().clearance.clearance_m(b.x, b.y);
    last_margin_ = clearance - circumscribed_m_;
    certify(index, clearance);
    if (prev_margin + last_margin_ > step_reach_m_) return true;
    return sweep_free(checker_, a, b, bend_m, pose_at);
  }

  // A leg of the motion inside step `index` that ends at neither of its states (the kinodynamic car's
  // roll to v = 0 where the speed changes sign), before step_free of that step: no farther along the
  // motion from state index - 1 than step_reach. Free when covered by a certificate, else by the
  // motion rule; it certifies nothing.
  template <class PoseAt>
  bool leg_free(int index, const PlanarPose& a, const PlanarPose& b, double bend_m, PoseAt&& pose_at) const {
    if (index <= covered_ || last_margin_ > step_reach_m_) return true;
    return sweep_free(checker_, a, b, bend_m, pose_at);
  }

  // Uses the clearance at state `index` (known valid, e.g. the edge's start vertex) to cover the
  // states after it, without checking it.
  void start_from(int index, double x, double y) { start_from_clearance(index, checker_.map().clearance.clearance_m(x, y)); }
  // The same with the clearance at that state already looked up.
  void start_from_clearance(int index, double clearance) {
    last_margin_ = clearance - circumscribed_m_;
    certify(index, clearance);
  }

 private:
  bool certify(int index, double clearance) {
    const double margin = clearance - circumscribed_m_;
    if (!(margin > 0)) return false;
    cert_index_ = index;
    cert_margin_ = margin;
    const double steps = step_reach_m_ > 0 ? std::ceil(margin / step_reach_m_) - 1.0 : kBig;
    covered_ = index + (steps < kBig ? steps : kBig);
    return true;
  }

  static constexpr double kBig = 1e9;
  const FastCollisionChecker& checker_;
  double circumscribed_m_;
  double step_reach_m_;
  double covered_ = -1;  // states up to this index are known free
  int cert_index_ = 0;        // the state of the certificate that set covered_
  double cert_margin_ = 0;    // its clearance margin (clearance - R), metres
  double last_margin_ = 0;    // a lower bound of the last state's margin (<= 0: unknown or touching)
};

}  // namespace bigha
