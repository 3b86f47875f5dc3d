#pragma once
// The paths Bi-IGHA* emits (planned_path.hpp plus where they came from), and the builder that
// assembles them by integrating the model: a path is never copied from the search tree's vertex
// states (stored in single precision) but re-integrated in double precision from the exact start,
// control by control, so every step is a step of the model by construction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/search/planned_path.hpp"
#include "bigha/core/search/search_kinds.hpp"

namespace bigha {

template <SearchModel M>
struct BiPath : PlannedPath<typename M::State> {
  using State = typename M::State;
  SolutionSource source = SolutionSource::kForwardGoal;
  State meet_forward{}, meet_backward{};  // the two branches' ends at the join (the same for kForwardGoal)
  PathDepth depth;
};

// Appends motions to a path, keeping states, time stamps, pieces and cost consistent.
template <SearchModel M>
class PathBuilder {
 public:
  using State = typename M::State;

  PathBuilder(const M& model, BiPath<M>& path) : model_(model), p_(path) {}

  void start_at(const State& s) {
    p_.states.assign(1, s);
    p_.times_s.assign(1, 0.0);
    p_.pieces.clear();
    p_.cost = 0;
    p_.executable = true;
  }
  const State& last() const { return p_.states.back(); }

  // Everything appended after mark() can be taken back with rewind(): a join tries several endings.
  struct Mark {
    std::size_t states, pieces;
    double cost;
    bool executable;
    PathDepth depth;
  };
  Mark mark() const { return {p_.states.size(), p_.pieces.size(), p_.cost, p_.executable, p_.depth}; }
  void rewind(const Mark& m) {
    p_.states.resize(m.states);
    p_.times_s.resize(m.states);
    p_.pieces.resize(m.pieces);
    p_.cost = m.cost;
    p_.executable = m.executable;
    p_.depth = m.depth;
  }

  // Integrates `control` forward in time from the last state. False (and nothing appended) when
  // the edge is infeasible from there.
  bool append_edge(int control) {
    State out;
    const double cost = model_.propagate(last(), control, Direction::kForward, out);
    if (!(cost < std::numeric_limits<double>::infinity())) return false;
    samples_.clear();
    model_.edge_samples(last(), control, Direction::kForward, samples_);
    connect_work_steps += 2 * samples_.size();  // propagate and edge_samples: a join's work too
    const uint32_t first = last_index();
    double t = p_.times_s.back();
    for (const State& s : samples_) {
      t += step_duration(control, cost, samples_.size());
      p_.states.push_back(s);
      p_.times_s.push_back(t);
    }
    add_piece(PieceKind::kEdge, control, first, cost);
    return true;
  }

  // A connection whose first state is the last state of the path (connect(last(), v, kForward)).
  template <class C>
  void append_connection(const C& c) {
    const uint32_t first = last_index();
    double t = p_.times_s.back();
    for (std::size_t i = 1; i < c.states.size(); ++i) {
      t += model_.steer_duration_s(c.steers[i - 1]);
      p_.states.push_back(c.states[i]);
      p_.times_s.push_back(t);
    }
    add_piece(PieceKind::kConnection, -1, first, c.cost);
    if (c.states.size() > 2) p_.depth.connection += static_cast<uint32_t>(c.states.size() - 2);
  }

  // The paper mode's straight bridge to `to`: interpolated states at most 0.25 m apart, charged the
  // model's lower bound, timed by the model's bridge duration. Makes the path non-executable. False
  // (and nothing appended) when one of those states is not valid: the sweep test of the bridge
  // (straight_line_free) samples other poses along it, and a pose between its samples can touch an
  // obstacle (measured: R3 problem 5 of the paper200 study).
  bool append_bridge(const State& to) {
    const Mark before = mark();
    const State from = last();
    const double length = std::hypot(to[0] - from[0], to[1] - from[1]);
    const int n = std::clamp(static_cast<int>(std::ceil(length / 0.25)), 1, 10000);
    const double duration = bridge_duration(from, to);
    const uint32_t first = last_index();
    const double t0 = p_.times_s.back();
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      State s;
      for (std::size_t i = 0; i < M::kDim; ++i) {
        s[i] = M::kPeriodic[i] ? wrap_angle(from[i] + f * angle_diff(to[i], from[i])) : from[i] + f * (to[i] - from[i]);
      }
      if (k == n) s = to;
      if (!model_.is_valid(s)) {
        rewind(before);
        return false;
      }
      p_.states.push_back(s);
      p_.times_s.push_back(t0 + f * duration);
    }
    add_piece(PieceKind::kBridge, -1, first, model_.cost_lower_bound(from, to));
    p_.executable = false;
    return true;
  }

 private:
  uint32_t last_index() const { return static_cast<uint32_t>(p_.states.size() - 1); }
  void add_piece(PieceKind kind, int control, uint32_t first, double cost) {
    p_.pieces.push_back(PathPiece{kind, control, first, last_index(), cost});
    p_.cost += cost;
  }
  // Seconds per integration step: the model's own, else (test models) the edge's cost spread evenly.
  double step_duration(int control, double edge_cost, std::size_t steps) const {
    if constexpr (requires { model_.edge_step_duration_s(control); }) {
      return model_.edge_step_duration_s(control);
    } else {
      return edge_cost / static_cast<double>(std::max<std::size_t>(1, steps));
    }
  }
  double bridge_duration(const State& a, const State& b) const {
    if constexpr (requires { model_.bridge_duration_s(a, b); }) {
      return model_.bridge_duration_s(a, b);
    } else {
      return model_.cost_lower_bound(a, b);
    }
  }

  const M& model_;
  BiPath<M>& p_;
  std::vector<State> samples_;
};

}  // namespace bigha
