#pragma once
// Seeded random feasible-looking problems on a map: start and goal collision free and at least
// `min_distance_m` apart. Feasibility is decided by the planners themselves (a problem counts when
// any planner of a study solves it). `accept` (optional) can reject states the footprint check lets
// through, e.g. ones the planner's validate_problem refuses (slopes, speed limits).
#include <cstdint>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"
#include "bigha/core/models/model_info.hpp"
#include "bigha/core/planner.hpp"

namespace bigha::bench {

struct SampledProblem {
  int index;
  std::vector<double> start, goal;
};

// Uniform doubles from raw 64-bit draws (std::uniform_real_distribution is not portable across
// standard libraries, and problem sets must be reproducible everywhere).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

using StateFilter = std::function<bool(const std::vector<double>&)>;

// One state of `model` drawn uniformly over the map (heading uniform; the kinodynamic car's speed
// 2..5 m/s forward), drawn again until the footprint (`fast`'s) is free and `accept` (optional)
// takes it. Loops forever on a map without such a state.
inline std::vector<double> sample_free_state(std::mt19937_64& rng, const FastCollisionChecker& fast,
                                             const std::string& model, const StateFilter& accept = {}) {
  const GridMap& g = fast.map().grid;
  const ModelInfo* info = find_model(model);
  if (!info) throw std::invalid_argument("sample_free_state: unknown model " + model);
  const int dim = static_cast<int>(info->dim);
  while (true) {
    std::vector<double> s(static_cast<std::size_t>(dim), 0.0);
    s[0] = g.origin_x_m + uniform01(rng) * g.width_m();
    s[1] = g.origin_y_m + uniform01(rng) * g.height_m();
    if (dim >= 3) s[2] = -kPi + uniform01(rng) * kTwoPi;
    if (info->sampled_speed_index < info->dim) {  // the kinodynamic car: 2..5 m/s forward
      const auto [lo, hi] = info->sampled_speed_mps;
      s[info->sampled_speed_index] = lo + uniform01(rng) * (hi - lo);
    }
    const bool free = !info->uses_footprint ? g.is_free_point(s[0], s[1]) : fast.is_free(s[0], s[1], s[2]);
    if (free && (!accept || accept(s))) return s;
  }
}

inline std::vector<SampledProblem> sample_problems(const MapSnapshotPtr& map, const std::string& model, int count,
                                                   uint64_t seed, double min_distance_m = 20.0,
                                                   Footprint footprint = {}, const StateFilter& accept = {}) {
  std::mt19937_64 rng(seed);
  const FastCollisionChecker fast(map, footprint);
  auto draw = [&]() { return sample_free_state(rng, fast, model, accept); };
  std::vector<SampledProblem> out;
  for (int i = 0; i < count; ++i) {
    SampledProblem p{i, draw(), {}};
    do {
      p.goal = draw();
    } while (std::hypot(p.goal[0] - p.start[0], p.goal[1] - p.start[1]) < min_distance_m);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace bigha::bench
