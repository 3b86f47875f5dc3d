#pragma once
// Exact connections: a motion of a model between two given states (DESIGN.md section 1, the ways to
// make a near-meet drivable). A model that can connect states offers, besides the SearchModel
// contract (model.hpp, concept ConnectingModel):
//
//   Steer                         one integration step of a continuous control within the model's
//                                 limits (the convex hull of its control set), with its duration
//   steer_step(s, u, dir)         integrates one such step (Backward: the state it starts from)
//   infer_steer(a, b, dt)         the step that would lead from a to b in dt seconds, if the model has
//                                 one of that shape (the caller checks that it reproduces b)
//   steer_feasible(a, u, b)       the step's control limits, the state limits at a and b, and the
//                                 footprint along the step by the motion rule (edge_collision.hpp)
//   connection_cost(...)          the true cost of a connection, costed like the model's edges
//   connect(u, v, dir, max_cost)  a feasible motion from u to v cheaper than max_cost, or nothing
//   edge_step_duration_s(c)       seconds per integration step of control c (the path's time stamps)
//   stop_motion(s)                how the vehicle comes to rest from s: the motion (a connection
//                                 starting at s, every step feasible by steer_feasible, ending at
//                                 rest), just {s} when s is at rest already (every state of a model
//                                 without speed), or nothing when the model's own braking from s
//                                 collides or breaks a limit (partial paths, planner.hpp)
//   straight_line_free(a, b)      the paper mode's straight bridge (a linear drift and turn) by the
//                                 motion rule, other state limits sampled every half cell (never
//                                 executable, but never through a wall either)
//
// Direction of a connection: kForward: the motion starts exactly at u (bit for bit) and ends at v or
// within the model's documented end tolerance of it; kBackward: it ends exactly at u and starts at (or
// near) v, integrated backward in time from u. In both cases states are in the order of real time.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/models/model.hpp"

namespace bigha {

// Integration steps spent in connect() on this thread (rollouts of a shooting solve, steps of a
// Reeds-Shepp path or segment checked), for the search's join budget: a deterministic measure of
// how much work joins take next to the expansions' own integration steps.
inline thread_local uint64_t connect_work_steps = 0;

template <class State, class Steer>
struct Connection {
  std::vector<State> states;  // real-time order, both ends included
  std::vector<Steer> steers;  // steers[i] drives states[i] to states[i + 1]
  double cost = 0;            // the model's units (metres or seconds)
};

// Samples per motion so that no point of a footprint of radius reach_m moves more than half a cell
// between two of them, for a motion that moves the centre by at most move_m and turns by turn_rad: the
// spacing at which bridges check the state limits other than the footprint (which the motion rule
// checks along the whole motion).
inline int sweep_subdivisions(double move_m, double turn_rad, double reach_m, double resolution_m) {
  const double travel = std::abs(move_m) + reach_m * std::abs(turn_rad);
  const double n = std::ceil(travel / (0.5 * resolution_m));
  return n < 1 ? 1 : (n > 1e6 ? 1000000 : static_cast<int>(n));
}

// Largest per-dimension difference of two states (angles on the circle).
template <std::size_t N>
inline double state_gap(const std::array<double, N>& a, const std::array<double, N>& b,
                        const std::array<bool, N>& periodic) {
  double d = 0;
  for (std::size_t i = 0; i < N; ++i) {
    double e = a[i] - b[i];
    if (periodic[i]) e = angle_diff(a[i], b[i]);
    d = std::max(d, std::abs(e));
  }
  return d;
}

// Turns a motion that starts at (or near) v and ends near u into one that ends exactly at u:
// re-integrates its steers backward in time from u (the models' steps are exact inverses up to
// rounding), then checks every step again. For connect(u, v, Direction::kBackward).
template <class M, class C>
bool anchor_at_end(const M& model, C& c, const typename M::State& u) {
  const std::size_t n = c.steers.size();
  c.states.assign(n + 1, u);
  for (std::size_t i = n; i-- > 0;) c.states[i] = model.steer_step(c.states[i + 1], c.steers[i], Direction::kBackward);
  for (std::size_t i = 0; i < n; ++i) {
    if (!model.steer_feasible(c.states[i], c.steers[i], c.states[i + 1])) return false;
  }
  return true;
}

// Whether Bi-IGHA*'s exact joins first try the Backward branch's own controls from u (control replay,
// no connection) before connect: a model says so with `static constexpr bool kJoinByReplayFirst`.
template <class M>
constexpr bool join_by_replay_first() {
  if constexpr (requires { M::kJoinByReplayFirst; }) {
    return M::kJoinByReplayFirst;
  } else {
    return false;
  }
}

// A model with exact connections.
template <class M>
concept ConnectingModel = SearchModel<M> && requires(const M& m, const typename M::State& s, const typename M::Steer& u,
                                                     Direction dir, double x, int control,
                                                     const std::vector<typename M::State>& states,
                                                     const std::vector<typename M::Steer>& steers) {
  { m.steer_step(s, u, dir) } -> std::same_as<typename M::State>;
  { m.infer_steer(s, s, x) } -> std::same_as<std::optional<typename M::Steer>>;
  { m.steer_duration_s(u) } -> std::convertible_to<double>;
  { m.steer_feasible(s, u, s) } -> std::same_as<bool>;
  { m.connection_cost(states, steers) } -> std::convertible_to<double>;
  { m.connect(s, s, dir, x) } -> std::same_as<std::optional<Connection<typename M::State, typename M::Steer>>>;
  { m.edge_step_duration_s(control) } -> std::convertible_to<double>;
  { m.straight_line_free(s, s) } -> std::same_as<bool>;
  { m.stop_motion(s) } -> std::same_as<std::optional<Connection<typename M::State, typename M::Steer>>>;
  { m.bridge_duration_s(s, s) } -> std::convertible_to<double>;
};

}  // namespace bigha
