#pragma once
// validate_path(model, map, path): is this a path the vehicle can drive? Independent of how the
// planner built it, from the states, their times and the pieces alone (planned_path.hpp):
//   - the first state is the model's start state, exactly; the last one lies in the goal region
//     (unless options.require_goal is off: a partial path, planner.hpp, ends anywhere drivable);
//   - the pieces cover the states in order; times start at 0 and never decrease;
//   - a kEdge piece is its control integrated from its first state: every state within 1e-6 of the
//     model's own integration (edge_samples), the edge feasible (propagate: footprint, limits), each
//     step lasting the model's step duration, the piece's cost the edge's cost;
//   - a kConnection piece: every step is one integration step of a control inside the model's
//     limits (recovered from the pair of states and their times, then integrated again: within
//     1e-6), feasible (steer_feasible: limits, the footprint by the motion rule), its cost the
//     model's connection cost;
//   - a kBridge piece (paper mode) is refused unless options.allow_bridges, and then only checked
//     for collisions along the straight line;
//   - every state is free by the exact check (FCL for footprints; the exact segment test for the
//     point robot) and within the model's state limits;
//   - the recomputed cost equals the path's cost to 1e-6 relative; executable says whether a bridge
//     is in it.
// The first failure is reported with the state index and what failed.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/models/point2d.hpp"
#include "bigha/core/search/planned_path.hpp"

namespace bigha {

struct PathValidationOptions {
  bool allow_bridges = false;        // paper mode: accept kBridge pieces (checked for collisions only)
  bool require_goal = true;          // the last state lies in the goal region (off: partial paths)
  double state_tolerance = 1e-6;     // per dimension: metres, radians, m/s, rad/s
  double cost_tolerance = 1e-6;      // relative
  double time_tolerance = 1e-9;      // seconds, per step
};

struct PathValidation {
  bool ok = false;
  std::string message;               // empty when ok; else the first failure
  std::size_t first_invalid_index = 0;  // when not ok: the state the first failure names (the message's "state N")
  std::size_t steps_checked = 0;     // consecutive pairs reproduced
  std::size_t bridge_pieces = 0;     // kBridge pieces met (accepted only with allow_bridges)
  double recomputed_cost = 0;
};

namespace validation_detail {

template <class S>
std::string describe(const S& s) {
  std::ostringstream o;
  o << "(";
  for (std::size_t i = 0; i < s.size(); ++i) o << (i ? ", " : "") << s[i];
  o << ")";
  return o.str();
}

// The exact check of one state (and, for the point robot, of the segment that reaches it).
template <class M>
class ExactCheck {
 public:
  ExactCheck(const M& model, const MapSnapshotPtr& map) : map_(map) {
    if constexpr (requires { model.checker(); }) fcl_ = std::make_unique<ExactCollisionChecker>(map, model.checker().footprint());
  }
  bool free(const typename M::State& prev, const typename M::State& s, bool has_prev) const {
    if (fcl_) return fcl_->is_free(s[0], s[1], s[2]);
    return map_->grid.is_free_point(s[0], s[1]) &&
           (!has_prev || segment_free(map_->grid, prev[0], prev[1], s[0], s[1]));
  }

 private:
  MapSnapshotPtr map_;
  std::unique_ptr<ExactCollisionChecker> fcl_;
};

}  // namespace validation_detail

template <ConnectingModel M>
PathValidation validate_path(const M& model, const MapSnapshotPtr& map, const PlannedPath<typename M::State>& path,
                             const PathValidationOptions& options = {}) {
  using State = typename M::State;
  using validation_detail::describe;
  PathValidation r;
  auto fail = [&](std::size_t index, const std::string& what) {
    r.ok = false;
    r.first_invalid_index = index;
    r.message = "state " + std::to_string(index) + ": " + what;
    return r;
  };
  const std::vector<State>& s = path.states;
  const std::size_t n = s.size();
  if (n == 0) return fail(0, "the path has no states");
  if (path.times_s.size() != n) return fail(0, "the path has " + std::to_string(n) + " states but " +
                                                   std::to_string(path.times_s.size()) + " time stamps");
  if (s.front() != model.start()) return fail(0, describe(s.front()) + " is not the start state " + describe(model.start()));
  if (path.times_s.front() != 0.0) return fail(0, "the first time stamp is not 0 s");
  if (options.require_goal && !model.in_target(s.back(), Direction::kForward)) return fail(n - 1, describe(s.back()) + " is not in the goal region");

  const validation_detail::ExactCheck<M> exact(model, map);
  for (std::size_t i = 0; i < n; ++i) {
    if (!model.is_valid(s[i])) return fail(i, describe(s[i]) + " breaks the model's state limits or collides");
    if (!exact.free(i ? s[i - 1] : s[i], s[i], i > 0)) return fail(i, describe(s[i]) + " collides (exact check)");
    if (i > 0 && !(path.times_s[i] >= path.times_s[i - 1])) return fail(i, "the time stamp decreases");
  }

  const double tol = options.state_tolerance;
  uint32_t expect_first = 0;
  bool any_bridge = false;
  double cost = 0;
  std::vector<State> samples;
  for (const PathPiece& piece : path.pieces) {
    if (piece.first != expect_first || !(piece.last > piece.first) || piece.last >= n) {
      return fail(piece.first, "pieces do not cover the states in order (piece " + std::to_string(piece.first) + ".." +
                                   std::to_string(piece.last) + ")");
    }
    expect_first = piece.last;
    double piece_cost = 0;
    switch (piece.kind) {
      case PieceKind::kEdge: {
        if (piece.control < 0 || piece.control >= model.num_controls()) return fail(piece.first, "edge with no valid control");
        State out;
        piece_cost = model.propagate(s[piece.first], piece.control, Direction::kForward, out);
        if (!(piece_cost < std::numeric_limits<double>::infinity())) {
          return fail(piece.first, "edge of control " + std::to_string(piece.control) + " from here is infeasible");
        }
        samples.clear();
        model.edge_samples(s[piece.first], piece.control, Direction::kForward, samples);
        if (samples.size() != piece.last - piece.first) return fail(piece.first, "edge has the wrong number of states");
        for (std::size_t k = 0; k < samples.size(); ++k) {
          const std::size_t i = piece.first + 1 + k;
          if (!(state_gap(samples[k], s[i], M::kPeriodic) <= tol)) {
            return fail(i, "not reproduced by control " + std::to_string(piece.control) + " (model gives " +
                               describe(samples[k]) + ")");
          }
          const double dt = path.times_s[i] - path.times_s[i - 1];
          if (!(std::abs(dt - model.edge_step_duration_s(piece.control)) <= options.time_tolerance)) {
            return fail(i, "step lasts " + std::to_string(dt) + " s, not the model's integration step");
          }
          ++r.steps_checked;
        }
        break;
      }
      case PieceKind::kConnection: {
        const std::vector<State> states(s.begin() + piece.first, s.begin() + piece.last + 1);
        std::vector<typename M::Steer> steers;
        for (std::size_t i = piece.first; i < piece.last; ++i) {
          const double dt = path.times_s[i + 1] - path.times_s[i];
          const auto u = model.infer_steer(s[i], s[i + 1], dt);
          if (!u) return fail(i + 1, "no step of the model leads here in " + std::to_string(dt) + " s");
          const State again = model.steer_step(s[i], *u, Direction::kForward);
          if (!(state_gap(again, s[i + 1], M::kPeriodic) <= tol)) {
            return fail(i + 1, "not reproduced by one step of the model (it gives " + describe(again) + ")");
          }
          if (!model.steer_feasible(s[i], *u, s[i + 1])) return fail(i + 1, "connection step breaks a limit or collides");
          steers.push_back(*u);
          ++r.steps_checked;
        }
        piece_cost = model.connection_cost(states, steers);
        break;
      }
      case PieceKind::kBridge: {
        any_bridge = true;
        ++r.bridge_pieces;
        if (!options.allow_bridges) return fail(piece.first, "a straight bridge (paper mode): not a motion of the model");
        if (!model.straight_line_free(s[piece.first], s[piece.last])) return fail(piece.first, "bridge collides");
        piece_cost = model.cost_lower_bound(s[piece.first], s[piece.last]);
        break;
      }
    }
    if (!(std::abs(piece_cost - piece.cost) <= options.cost_tolerance * std::max(1.0, std::abs(piece.cost)))) {
      return fail(piece.first, std::string(to_string(piece.kind)) + " costs " + std::to_string(piece_cost) + ", reported " +
                                   std::to_string(piece.cost));
    }
    cost += piece_cost;
  }
  if (expect_first != n - 1) return fail(expect_first, "pieces end before the last state");
  r.recomputed_cost = cost;
  if (!(std::abs(cost - path.cost) <= options.cost_tolerance * std::max(1.0, std::abs(path.cost)))) {
    return fail(n - 1, "recomputed cost " + std::to_string(cost) + " differs from the reported " + std::to_string(path.cost));
  }
  if (path.executable == any_bridge) return fail(0, any_bridge ? "says executable but holds a bridge" : "says not executable without a bridge");
  r.ok = true;
  return r;
}

}  // namespace bigha
