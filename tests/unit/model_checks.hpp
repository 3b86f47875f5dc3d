#pragma once
// What every vehicle model must satisfy (the SearchModel contract, model.hpp), as checks over random
// states of a model; test_model_contract.cpp runs them on each model's default problem and the
// per-model files on its variants. Failures name the model (M::kName) and the control.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "bigha/core/models/start_memo.hpp"
#include "model_fixtures.hpp"

namespace bigha::model_test {

// backward(forward(s, u), u) == s, the same cost both ways, and feasibility agrees: a finite Forward
// edge s -> s' is a finite Backward edge s' -> s and vice versa.
template <class M>
void check_reversal(const M& m, int trials, double tol, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int finite_fwd = 0, finite_bwd = 0, infinite = 0;
  for (int t = 0; t < trials; ++t) {
    const auto s = random_valid_state(m, rng);
    for (int u = 0; u < m.num_controls(); ++u) {
      typename M::State a{}, back{};
      const double cf = m.propagate(s, u, Direction::kForward, a);
      if (std::isfinite(cf)) {
        ++finite_fwd;
        ASSERT_GT(cf, 0);
        ASSERT_TRUE(angles_wrapped<M>(a));
        const double cb = m.propagate(a, u, Direction::kBackward, back);
        ASSERT_TRUE(std::isfinite(cb)) << M::kName << " control " << u << ": Forward feasible, Backward not";
        ASSERT_DOUBLE_EQ(cf, cb);
        ASSERT_LE(state_distance<M>(back, s), tol) << M::kName << " control " << u;
      } else {
        ++infinite;
      }
      const double cb = m.propagate(s, u, Direction::kBackward, a);
      if (std::isfinite(cb)) {
        ++finite_bwd;
        ASSERT_TRUE(angles_wrapped<M>(a));
        const double cf2 = m.propagate(a, u, Direction::kForward, back);
        ASSERT_TRUE(std::isfinite(cf2)) << M::kName << " control " << u << ": Backward feasible, Forward not";
        ASSERT_DOUBLE_EQ(cb, cf2);
        ASSERT_LE(state_distance<M>(back, s), tol) << M::kName << " control " << u;
      }
    }
  }
  // Both outcomes occur often enough for the checks to mean something.
  EXPECT_GT(finite_fwd, trials);
  EXPECT_GT(finite_bwd, trials);
  EXPECT_GT(infinite, trials / 20);
  std::printf("%s: %d forward and %d backward feasible edges reversed, %d infeasible\n", M::kName.data(), finite_fwd,
              finite_bwd, infinite);
}

// edge_samples replays propagate: as many samples as integration steps, the last one propagate's
// result bit for bit (the same integrator), and every sample valid with wrapped angles.
template <class M>
void check_samples(const M& m, int trials, std::size_t steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int t = 0; t < trials; ++t) {
    const auto s = random_valid_state(m, rng);
    for (int u = 0; u < m.num_controls(); ++u) {
      for (Direction dir : {Direction::kForward, Direction::kBackward}) {
        typename M::State out{};
        if (!std::isfinite(m.propagate(s, u, dir, out))) continue;
        std::vector<typename M::State> samples;
        m.edge_samples(s, u, dir, samples);
        ASSERT_EQ(samples.size(), steps) << M::kName << " control " << u;
        ASSERT_TRUE(same_bits(samples.back(), out)) << M::kName << " control " << u << " " << to_string(dir)
                                                    << ": last sample is not propagate's end state";
        for (const auto& q : samples) {
          ASSERT_TRUE(m.is_valid(q)) << M::kName << " sample not valid";
          ASSERT_TRUE(angles_wrapped<M>(q));
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, trials);
}

// propagate is a function of (state, control, direction): the same answer, bit for bit, when asked
// again after edges from other states (the per-thread start memos), and from a copy of the model.
template <class M>
void check_determinism(const M& m, int trials, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const M copy = m;
  auto prev = random_valid_state(m, rng);
  int finite = 0;
  for (int t = 0; t < trials; ++t) {
    const auto s = random_valid_state(m, rng);
    for (int u = 0; u < m.num_controls(); ++u) {
      for (Direction dir : {Direction::kForward, Direction::kBackward}) {
        typename M::State a{}, b{}, c{}, other{};
        const double ca = m.propagate(s, u, dir, a);
        m.propagate(prev, u, dir, other);  // another start state in between
        const double cb = m.propagate(s, u, dir, b);
        const double cc = copy.propagate(s, u, dir, c);
        ASSERT_TRUE(same_bits(std::array<double, 1>{ca}, std::array<double, 1>{cb})) << M::kName << " control " << u;
        ASSERT_TRUE(same_bits(std::array<double, 1>{ca}, std::array<double, 1>{cc})) << M::kName << " control " << u;
        if (!std::isfinite(ca)) continue;
        ++finite;
        ASSERT_TRUE(same_bits(a, b)) << M::kName << " control " << u << " " << to_string(dir);
        ASSERT_TRUE(same_bits(a, c)) << M::kName << " control " << u << " " << to_string(dir);
      }
    }
    prev = s;
  }
  EXPECT_GT(finite, trials);
}

// cost_lower_bound never exceeds the true cost of a motion: single edges both ways, and chains of
// edges (the bound between the chain's ends against the sum of its costs).
template <class M>
void check_lower_bound(const M& m, int chains, int max_edges, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int p = 0; p < chains; ++p) {
    const auto s = random_valid_state(m, rng);
    const Direction dir = rng() % 2 ? Direction::kForward : Direction::kBackward;
    auto q = s;
    double cost = 0;
    const int n = 1 + static_cast<int>(rng() % max_edges);
    for (int e = 0; e < n; ++e) {
      const int u = static_cast<int>(rng() % m.num_controls());
      typename M::State next{};
      const double c = m.propagate(q, u, dir, next);
      if (!std::isfinite(c)) break;
      cost += c;
      q = next;
      // Forward the motion runs s -> q, Backward q -> s.
      const double lb = dir == Direction::kForward ? m.cost_lower_bound(s, q) : m.cost_lower_bound(q, s);
      ASSERT_GE(lb, 0.0) << M::kName;
      ASSERT_LE(lb, cost + 1e-9) << M::kName << " " << to_string(dir) << " chain of " << e + 1 << " edges";
      ++checked;
    }
  }
  EXPECT_GT(checked, chains);
}

// A concrete feasible path: from a random valid s, a random sequence of feasible edges. The model is
// then re-created with that path's end as goal (and s as start); h(s_i) Forward must not exceed the
// remaining cost from s_i, and h Backward at s_i not the cost from s to s_i.
template <class M, class Make>
void check_heuristic_on_paths(const M& proto, const Make& make_with, int paths, int max_edges, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  double worst_ratio = 0;
  for (int p = 0; p < paths; ++p) {
    const auto s = random_valid_state(proto, rng);
    std::vector<typename M::State> states = {s};
    std::vector<double> costs = {0};
    const int n = 1 + static_cast<int>(rng() % max_edges);
    int control = static_cast<int>(rng() % proto.num_controls());
    for (int e = 0; e < n; ++e) {
      // Keep a control for a while (long arcs), sometimes switch.
      if (rng() % 3 == 0) control = static_cast<int>(rng() % proto.num_controls());
      typename M::State next{};
      const double c = proto.propagate(states.back(), control, Direction::kForward, next);
      if (!std::isfinite(c)) break;
      states.push_back(next);
      costs.push_back(costs.back() + c);
    }
    if (states.size() < 2) continue;
    const M m = make_with(states.front(), states.back());
    ASSERT_TRUE(m.in_target(states.back(), Direction::kForward)) << M::kName;
    ASSERT_TRUE(m.in_target(states.front(), Direction::kBackward)) << M::kName;
    ASSERT_EQ(m.heuristic(states.back(), Direction::kForward), 0.0) << M::kName;
    ASSERT_EQ(m.heuristic(states.front(), Direction::kBackward), 0.0) << M::kName;
    for (std::size_t i = 0; i < states.size(); ++i) {
      const double to_go = costs.back() - costs[i];
      const double hf = m.heuristic(states[i], Direction::kForward);
      ASSERT_LE(hf, to_go + 1e-9) << M::kName << " forward h at step " << i << " of " << states.size() - 1;
      const double hb = m.heuristic(states[i], Direction::kBackward);
      ASSERT_LE(hb, costs[i] + 1e-9) << M::kName << " backward h at step " << i;
      if (to_go > 0) worst_ratio = std::max(worst_ratio, hf / to_go);
      ++checked;
    }
  }
  EXPECT_GT(checked, paths);
  std::printf("%s: heuristic <= cost on %d path states (largest h / cost-to-go %.3f)\n", M::kName.data(), checked,
              worst_ratio);
}

// h == 0 on goal-region samples (Forward); in_target holds for them; the start is the Backward
// target and the goal the Forward one.
template <class M>
void check_zero_in_region(const M& m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 2000; ++i) {
    const auto g = m.sample_goal(rng);
    ASSERT_TRUE(m.in_target(g, Direction::kForward)) << M::kName;
    ASSERT_EQ(m.heuristic(g, Direction::kForward), 0.0) << M::kName;
  }
  ASSERT_TRUE(m.in_target(m.start(), Direction::kBackward)) << M::kName;
  ASSERT_EQ(m.heuristic(m.start(), Direction::kBackward), 0.0) << M::kName;
  ASSERT_EQ(m.heuristic(m.goal(), Direction::kForward), 0.0) << M::kName;
}

// Over random states: h == 0 exactly in the target regions and h > 0 outside them (so the search's
// goal test and its heuristic agree); both outcomes occur (half the states are drawn near the goal
// region and the start).
template <class M>
void check_region_tests(const M& m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int inside = 0, outside = 0;
  for (int i = 0; i < 4000; ++i) {
    auto s = random_valid_state(m, rng);
    if (i % 2 == 0) {
      // Near a region: the goal sample or the start, moved by up to 0.5 in position (metres).
      s = i % 4 == 0 ? m.sample_goal(rng) : m.start();
      std::uniform_real_distribution<double> jitter(-0.5, 0.5);
      s[0] += jitter(rng);
      s[1] += jitter(rng);
    }
    for (Direction dir : {Direction::kForward, Direction::kBackward}) {
      const bool in = m.in_target(s, dir);
      const double h = m.heuristic(s, dir);
      ASSERT_GE(h, 0.0) << M::kName;
      if (in) {
        ASSERT_EQ(h, 0.0) << M::kName << " " << to_string(dir) << ": in the target region with h > 0";
        ++inside;
      } else {
        ASSERT_GT(h, 0.0) << M::kName << " " << to_string(dir) << ": outside the target region with h == 0";
        ++outside;
      }
    }
  }
  EXPECT_GT(inside, 20) << M::kName;
  EXPECT_GT(outside, 2000) << M::kName;
}

// stop_motion (connection.hpp): either nothing, or a motion from s, bit for bit, of steps the model
// reproduces (steer_step) and accepts (steer_feasible), costed by connection_cost, whose end is at
// rest (stop_motion there is no motion). `braked`: how many moving states came to rest by braking.
template <class M>
void check_stop_motion(const M& m, int trials, uint64_t seed, int& braked) {
  std::mt19937_64 rng(seed);
  int at_rest = 0, refused = 0;
  braked = 0;
  for (int t = 0; t < trials; ++t) {
    const auto s = random_valid_state(m, rng);
    const auto c = m.stop_motion(s);
    if (!c) {
      ++refused;
      continue;
    }
    ASSERT_FALSE(c->states.empty()) << M::kName;
    ASSERT_EQ(c->states.front(), s) << M::kName;
    ASSERT_EQ(c->states.size(), c->steers.size() + 1) << M::kName;
    for (std::size_t i = 0; i < c->steers.size(); ++i) {
      const auto again = m.steer_step(c->states[i], c->steers[i], Direction::kForward);
      ASSERT_LE(state_distance<M>(again, c->states[i + 1]), 1e-9) << M::kName << " braking step " << i;
      ASSERT_TRUE(m.steer_feasible(c->states[i], c->steers[i], c->states[i + 1])) << M::kName << " braking step " << i;
    }
    ASSERT_NEAR(c->cost, m.connection_cost(c->states, c->steers), 1e-12) << M::kName;
    const auto rest = m.stop_motion(c->states.back());
    ASSERT_TRUE(rest && rest->states.size() == 1) << M::kName << ": the braking motion does not end at rest";
    (c->steers.empty() ? at_rest : braked) += 1;
  }
  std::printf("%s: %d states at rest, %d braked to rest, %d cannot stop\n", M::kName.data(), at_rest, braked, refused);
}

}  // namespace bigha::model_test
