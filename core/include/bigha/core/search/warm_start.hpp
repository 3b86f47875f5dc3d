#pragma once
// Warm start: joins a request's start to a previous path and rebuilds it as a path of this plan
// (DESIGN.md, "Warm start"; planner.hpp, PlanProblem::previous).
//
//   1. The previous path's motions are recovered from its states and time stamps alone: at each
//      state the first control whose edge reproduces the next states (the validator's tolerances:
//      1e-6 per dimension, 1e-9 s per step), else one step of an exact connection (infer_steer,
//      reproduced by steer_step). A step that is neither is not a motion of the model: refused.
//   2. Join: the start is one of its states (within kWarmStartOnPathTolerance per dimension): the
//      motions from that state on are kept; else the model's exact connection (connect, the one
//      near-meet joins use: collision-checked by the motion rule) from the start to one of the
//      kWarmStartJoinCandidates nearest states (by the model's cost lower bound), the cheapest
//      drivable result kept.
//   3. The kept motions are driven again from the exact start (or the connection's end): every edge
//      re-integrated and checked (propagate), every connection step re-integrated and checked
//      (steer_feasible), on this map. A blocked motion is reported with the previous path's state
//      index where it begins.
//   4. The result must end in the goal region and pass validate_path (path_validator.hpp) on this
//      map; its cost is the validator's recomputed cost.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/search/bi_path.hpp"
#include "bigha/core/search/path_validator.hpp"

namespace bigha {

template <SearchModel M>
struct WarmStartJoin {
  std::optional<BiPath<M>> path;  // source kPrevious, cost the validator's; empty when not usable
  std::string what;               // how it was joined ("the start is its state 40"), or why it is not usable
};

namespace warm_detail {

template <class M>
struct Motion {
  int control = -1;              // >= 0: an edge of this control; -1: one connection step
  std::size_t first = 0, last = 0;  // state indices in the previous path
  typename M::Steer steer{};     // a connection step's
};

template <class M>
std::string recover_motions(const M& model, const std::vector<typename M::State>& s, const std::vector<double>& t,
                            std::size_t from, std::vector<Motion<M>>& out) {
  using State = typename M::State;
  const PathValidationOptions tol;
  std::vector<State> samples;
  out.clear();
  std::size_t i = from;
  while (i + 1 < s.size()) {
    bool edge = false;
    for (int c = 0; c < model.num_controls() && !edge; ++c) {
      samples.clear();
      model.edge_samples(s[i], c, Direction::kForward, samples);
      if (samples.empty() || i + samples.size() >= s.size()) continue;
      const double dt = model.edge_step_duration_s(c);
      bool same = true;
      for (std::size_t k = 0; k < samples.size() && same; ++k) {
        same = state_gap(samples[k], s[i + 1 + k], M::kPeriodic) <= tol.state_tolerance &&
               std::abs(t[i + 1 + k] - t[i + k] - dt) <= tol.time_tolerance;
      }
      if (!same) continue;
      out.push_back({c, i, i + samples.size(), {}});
      i += samples.size();
      edge = true;
    }
    if (edge) continue;
    const auto u = model.infer_steer(s[i], s[i + 1], t[i + 1] - t[i]);
    if (!u || !(state_gap(model.steer_step(s[i], *u, Direction::kForward), s[i + 1], M::kPeriodic) <= tol.state_tolerance)) {
      std::string m = "state ";
      m += std::to_string(i + 1);
      m += " is not reached from state ";
      m += std::to_string(i);
      m += " by a motion of the model";
      return m;
    }
    out.push_back({-1, i, i + 1, *u});
    ++i;
  }
  return {};
}

template <class M>
std::string blocked(const Motion<M>& m) {
  std::string s = "blocked at state ";
  s += std::to_string(m.first);
  s += " (the motion to state ";
  s += std::to_string(m.last);
  s += " collides or breaks a limit on this map)";
  return s;
}

// Drives the motions from the builder's last state; empty, or where a motion is blocked.
template <class M>
std::string replay(const M& model, const std::vector<Motion<M>>& motions, PathBuilder<M>& b) {
  using State = typename M::State;
  std::size_t k = 0;
  while (k < motions.size()) {
    if (motions[k].control >= 0) {
      if (!b.append_edge(motions[k].control)) return blocked(motions[k]);
      ++k;
      continue;
    }
    Connection<State, typename M::Steer> c;  // a run of connection steps: one connection piece
    c.states.push_back(b.last());
    for (; k < motions.size() && motions[k].control < 0; ++k) {
      const State next = model.steer_step(c.states.back(), motions[k].steer, Direction::kForward);
      if (!model.steer_feasible(c.states.back(), motions[k].steer, next)) return blocked(motions[k]);
      c.states.push_back(next);
      c.steers.push_back(motions[k].steer);
    }
    c.cost = model.connection_cost(c.states, c.steers);
    b.append_connection(c);
  }
  return {};
}

}  // namespace warm_detail

// The previous path (states and times in the model's units) joined to model.start() on `map`.
template <ConnectingModel M>
WarmStartJoin<M> join_previous_path(const M& model, const MapSnapshotPtr& map,
                                    const std::vector<std::vector<double>>& states, const std::vector<double>& times_s,
                                    double on_path_tolerance, int join_candidates) {
  using State = typename M::State;
  using namespace warm_detail;
  WarmStartJoin<M> r;
  auto no = [&](const std::string& why) {
    r.what = "not used: ";
    r.what += why;
    return r;
  };
  const std::size_t n = states.size();
  if (n == 0) return no("the previous path has no states");
  if (times_s.size() != n) return no("the previous path has " + std::to_string(n) + " states but " + std::to_string(times_s.size()) + " time stamps");
  std::vector<State> s;
  s.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "state " + std::to_string(i);
    if (states[i].size() != static_cast<std::size_t>(M::kDim))
      return no(at + " has " + std::to_string(states[i].size()) + " values, the model's states " + std::to_string(M::kDim));
    for (double v : states[i])
      if (!std::isfinite(v)) return no(at + " holds a non-finite number");
    if (!std::isfinite(times_s[i]) || (i > 0 && !(times_s[i] >= times_s[i - 1])))
      return no("the time stamp of " + at + " is not finite or decreases");
    State x{};
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = states[i][k];
    s.push_back(x);
  }
  const State& start = model.start();

  // Builds the path: the start, the connection (if any), then the motions from state `at`.
  auto build = [&](std::size_t at, const Connection<State, typename M::Steer>* c, std::string& why) -> std::optional<BiPath<M>> {
    std::vector<Motion<M>> motions;
    if (std::string e = recover_motions(model, s, times_s, at, motions); !e.empty()) {
      why = e;
      return std::nullopt;
    }
    BiPath<M> p;
    PathBuilder<M> b(model, p);
    b.start_at(start);
    if (c) b.append_connection(*c);
    if (std::string e = replay(model, motions, b); !e.empty()) {
      why = e;
      return std::nullopt;
    }
    if (!model.in_target(b.last(), Direction::kForward)) {
      why = "it ends at " + validation_detail::describe(b.last()) + ", outside the goal region";
      return std::nullopt;
    }
    p.source = SolutionSource::kPrevious;
    p.meet_forward = p.meet_backward = b.last();
    p.depth = PathDepth{};  // no search vertex in it
    const PathValidation v = validate_path(model, map, p);
    if (!v.ok) {
      why = "the joined path fails validation: " + v.message;
      return std::nullopt;
    }
    p.cost = v.recomputed_cost;
    return p;
  };

  for (std::size_t i = 0; i < n; ++i) {
    if (!(state_gap(s[i], start, M::kPeriodic) <= on_path_tolerance)) continue;
    std::string why;
    r.path = build(i, nullptr, why);
    if (!r.path) return no(why);
    r.what = "the start is its state " + std::to_string(i);
    return r;
  }

  // Off the path: the model's exact connection to one of its nearest states.
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t i = 0; i < n; ++i) near.push_back({model.cost_lower_bound(start, s[i]), i});
  const std::size_t k = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, join_candidates)));
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  std::string first_failure;
  int connected = 0;
  std::size_t joined_at = 0, connection_states = 0;
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t at = near[j].second;
    const auto c = model.connect(start, s[at], Direction::kForward, std::numeric_limits<double>::infinity());
    if (!c || c->states.size() < 2) continue;
    ++connected;
    std::string why;
    std::optional<BiPath<M>> p = build(at, &*c, why);
    if (!p) {
      if (first_failure.empty()) first_failure = "joined to state " + std::to_string(at) + ", " + why;
      continue;
    }
    if (!r.path || p->cost < r.path->cost) {
      r.path = std::move(p);
      joined_at = at;
      connection_states = c->states.size();
    }
  }
  if (r.path) {
    r.what = "an exact connection of " + std::to_string(connection_states) + " states joins the start to its state " +
             std::to_string(joined_at);
    return r;
  }
  if (connected == 0) {
    return no("the start is not on it and no exact connection of the model reaches any of its " + std::to_string(k) +
              " nearest states");
  }
  return no(first_failure);
}

}  // namespace bigha
