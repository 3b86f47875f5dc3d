#pragma once
// Footprint checks of one edge's integration states, in integration order, with runs of states
// certified at once by the clearance field.
//
// If a state's centre has clearance c (a lower bound of its distance to any obstacle, the outside of
// the map included) and c exceeds the footprint's circumscribed radius R, then every later state
// whose centre lies within c - R of it is collision free too, with a positive margin, so the exact
// check (and FastCollisionChecker, which equals it except for poses that only touch) would call it
// free. Centres k steps later lie within k * step_reach of it (step_reach bounds one step's arc
// length), so the next ceil((c - R) / step_reach) - 1 states need no look-up at all. States that are
// not covered go to FastCollisionChecker::is_free_with_clearance (with the clearance just looked up
// and the heading's cosine and sine that the models carry). The answer is the same as checking
// every state.
#include <cmath>
#include <limits>

#include "bigha/core/collision.hpp"

namespace bigha {

class EdgeCollision {
 public:
  EdgeCollision(const FastCollisionChecker& checker, double circumscribed_m, double step_reach_m)
      : checker_(checker), circumscribed_m_(circumscribed_m), step_reach_m_(step_reach_m) {}

  // State `index` of the edge (0 = where the integration starts; indices increase by one per step),
  // pose (x, y) with heading cosine and sine (c, s).
  bool free(int index, double x, double y, double c, double s) {
    if (index <= covered_) return true;
    const double clearance = checker_.map().clearance.clearance_m(x, y);
    if (certify(index, clearance)) return true;
    return checker_.is_free_with_clearance(x, y, c, s, clearance);
  }

  // A pose between states index - 1 and index (e.g. where the speed changes sign inside a step,
  // which is no farther along the motion than state index): free when state index is covered, else
  // the fast check; it covers nothing.
  bool free_inside(int index, double x, double y, double c, double s) const {
    if (index <= covered_) return true;
    return checker_.is_free_with_clearance(x, y, c, s, checker_.map().clearance.clearance_m(x, y));
  }

  // Uses the clearance at state `index` (known valid, e.g. the edge's start vertex) to cover the
  // states after it, without checking it.
  void start_from(int index, double x, double y) { certify(index, checker_.map().clearance.clearance_m(x, y)); }
  // The same with the clearance at that state already looked up.
  void start_from_clearance(int index, double clearance) { certify(index, clearance); }

 private:
  bool certify(int index, double clearance) {
    const double margin = clearance - circumscribed_m_;
    if (!(margin > 0)) return false;
    const double steps = step_reach_m_ > 0 ? std::ceil(margin / step_reach_m_) - 1.0 : kBig;
    covered_ = index + (steps < kBig ? steps : kBig);
    return true;
  }

  static constexpr double kBig = 1e9;
  const FastCollisionChecker& checker_;
  double circumscribed_m_;
  double step_reach_m_;
  double covered_ = -1;  // states up to this index are known free
};

}  // namespace bigha
