#pragma once
// Footprint checks of one edge, step by step in integration order: each step's end state and the
// motion inside the step, with runs of states certified at once by the clearance field.
//
// If a state's centre has clearance c (a lower bound of its distance to any obstacle, the outside of
// the map included) and c exceeds the footprint's circumscribed radius R, then every pose whose
// centre lies within c - R of it is collision free too, whatever its heading, so the exact check (and
// FastCollisionChecker, which equals it except for poses that only touch) would call it free.
// Centres k steps later lie within k * step_reach of it along the motion (step_reach bounds one
// step's arc length), so the next ceil((c - R) / step_reach) - 1 states and the steps up to them need
// no look-up at all. States that are not covered go to FastCollisionChecker::is_free_with_clearance
// (with the clearance just looked up and the heading's cosine and sine that the models carry); the
// motion between two states is checked as step_free says.
#include <cmath>
#include <limits>

#include "bigha/core/collision.hpp"

namespace bigha {

class EdgeCollision {
 public:
  // The farthest a point of the footprint moves sideways between two poses checked inside a turning
  // step, metres. Half a cell was not enough: on race-2 (0.1 m/cell) a step at 3.4 m/s and full
  // steering moves the corners 4.6 cm, and poses at 75-90% of it collide while both states are free.
  static constexpr double kSweepTolM = 0.01;

  EdgeCollision(const FastCollisionChecker& checker, double circumscribed_m, double step_reach_m)
      : checker_(checker), circumscribed_m_(circumscribed_m), step_reach_m_(step_reach_m) {}

  // Sub-poses (n for step_free) for a step whose footprint points move `sideways_m` off the path the
  // two states' footprints cover (a car: its turn times R; the hovercraft: plus its drift across).
  static int sweep_steps(double sideways_m) {
    const double n = std::ceil(std::abs(sideways_m) / kSweepTolM);
    return n < 1 ? 1 : (n > 1000 ? 1000 : static_cast<int>(n));
  }

  // One step swept: state `index` (its fast check) and the motion from state index - 1 to it, for an edge
  // whose earlier states passed. Checking states alone misses what a turning footprint's corners
  // sweep between them (centimetres at a step of 0.2 m with full steering). Every pose inside the
  // step is within step_reach of both of its states along the motion, so the step needs no look-up
  // inside when the clearance margins (clearance - R) of its two states add up to more than
  // step_reach: each pose is then inside one of the two states' certified discs. Otherwise
  // pose_at(f, x, y, c, s) gives the pose at fraction f of the step, and the poses at f = q / n,
  // q = 1 .. n - 1, get the fast check (n = sweep_steps(...): no point of the footprint moves more
  // than kSweepTolM sideways between two checked poses).
  template <class PoseAt>
  bool step_free(int index, double x, double y, double c, double s, int n, PoseAt&& pose_at) {
    const double prev_margin = last_margin_;
    if (index <= covered_) {
      last_margin_ = cert_margin_ - (index - cert_index_) * step_reach_m_;
      return true;  // the certificate's disc holds the whole step
    }
    const double clearance = checker_.map().clearance.clearance_m(x, y);
    last_margin_ = clearance - circumscribed_m_;
    if (!certify(index, clearance) && !checker_.is_free_with_clearance(x, y, c, s, clearance)) return false;
    if (prev_margin + last_margin_ > step_reach_m_) return true;
    for (int q = 1; q < n; ++q) {
      double px, py, pc, ps;
      pose_at(static_cast<double>(q) / n, px, py, pc, ps);
      if (!pose_free(px, py, pc, ps)) return false;
    }
    return true;
  }

  // A pose between states index - 1 and index (e.g. where the speed changes sign inside a step,
  // which is no farther along the motion than state index): free when state index is covered, else
  // the fast check; it covers nothing.
  bool free_inside(int index, double x, double y, double c, double s) const {
    return index <= covered_ || pose_free(x, y, c, s);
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

  bool pose_free(double x, double y, double c, double s) const {
    const double clearance = checker_.map().clearance.clearance_m(x, y);
    return clearance > circumscribed_m_ || checker_.is_free_with_clearance(x, y, c, s, clearance);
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
