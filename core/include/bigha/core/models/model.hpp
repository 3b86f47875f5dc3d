#pragma once
// The contract between a vehicle model and the search. The search is a template over a SearchModel,
// so successor generation inlines; a model is bound to one problem (map, start, goal region).
//
// Units: metres, radians, seconds, metres per second. Angles are wrapped to [-pi, pi).
// Directions: the Forward search grows from the start towards the goal region, integrating forward
// in time; the Backward search grows from the goal towards the start, integrating backward in time.
#include <array>
#include <concepts>
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace bigha {

enum class Direction : uint8_t { kForward = 0, kBackward = 1 };

inline constexpr Direction opposite(Direction d) {
  return d == Direction::kForward ? Direction::kBackward : Direction::kForward;
}
inline constexpr std::string_view to_string(Direction d) {
  return d == Direction::kForward ? "forward" : "backward";
}

template <class M>
concept SearchModel = requires(const M& m, const typename M::State& s, typename M::State& out, int control,
                               Direction dir, std::vector<typename M::State>& samples, std::mt19937_64& rng) {
  // A fixed-size state: std::array<double, kDim>.
  requires std::same_as<typename M::State, std::array<double, M::kDim>>;
  { M::kName } -> std::convertible_to<std::string_view>;
  // Which dimensions are angles (periodic over [-pi, pi)).
  { M::kPeriodic } -> std::convertible_to<std::array<bool, M::kDim>>;

  { m.num_controls() } -> std::convertible_to<int>;
  // Integrates control `control` from s for one edge. Forward: out is reached from s. Backward: out
  // is the state from which applying the control forward in time reaches s. Returns the edge's cost
  // (> 0, the same in both directions), or +infinity when any integration step leaves the map,
  // collides or violates a limit of the model.
  { m.propagate(s, control, dir, out) } -> std::same_as<double>;
  // The same edge's intermediate integration states (excluding s, including the end state), in the
  // order of integration, appended to samples. For rendering and path validation, not the hot path.
  { m.edge_samples(s, control, dir, samples) } -> std::same_as<void>;

  // Admissible estimate of the cost still needed: Forward, from s to the goal region; Backward, from
  // the start to s.
  { m.heuristic(s, dir) } -> std::same_as<double>;
  // Forward: s lies in the goal region. Backward: s lies in the start region (the start tolerance
  // around the start state; by default the start state itself).
  { m.in_target(s, dir) } -> std::same_as<bool>;
  // A random state of the goal region (for extra Backward roots); need not be valid.
  { m.sample_goal(rng) } -> std::same_as<typename M::State>;
  // Inside the map, collision free (fast check) and within the model's state limits.
  { m.is_valid(s) } -> std::same_as<bool>;
  // A lower bound of the cost of any motion from the first state to the second: near-meet candidates
  // are ranked by g_forward + g_backward + this bound (and the paper mode charges it for a bridge).
  { m.cost_lower_bound(s, s) } -> std::same_as<double>;

  { m.start() } -> std::convertible_to<typename M::State>;
  { m.goal() } -> std::convertible_to<typename M::State>;
  // Level-0 cell edge per dimension (metres, radians, m/s) for the resolution hierarchy.
  { m.level0_cell() } -> std::convertible_to<std::array<double, M::kDim>>;
};

// Helpers shared by the models' state handling.
template <std::size_t N>
inline constexpr std::array<double, N> filled(double v) {
  std::array<double, N> a{};
  a.fill(v);
  return a;
}

}  // namespace bigha
