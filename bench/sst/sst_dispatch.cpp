// Model construction for SST through the model registry: the same models, default parameters and
// footprint the planner facade uses, and each model's state space bounds (registry.hpp).
#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>

#include "bigha/core/models/registry.hpp"
#include "sst_planner.hpp"

namespace bigha::sst {
namespace {

// The longest distance one edge of each model can travel in the distance SST uses (its steering
// step); a model without one has no SST set-up.
double max_edge_length(const KinematicCar& m) {
  double speed = 0;
  for (double v : m.params().speeds_mps) speed = std::max(speed, std::abs(v));
  return speed * m.params().dt_s * m.params().steps_per_edge;
}
double max_edge_length(const KinodynamicCar& m) { return m.params().dt_s * m.params().steps_per_edge; }
double max_edge_length(const Hovercraft& m) { return m.params().dt_s * m.params().steps_per_edge; }

}  // namespace

SstOutcome run_sst_problem(const MapSnapshotPtr& map, const PlanProblem& p, const SstOptions& options) {
  SstOutcome bad;
  const int dim = model_state_dim(p.model);
  if (dim == 0 || static_cast<int>(p.start.size()) != dim || static_cast<int>(p.goal.size()) != dim) {
    bad.error = "sst: unknown model or wrong state size for " + p.model;
    return bad;
  }
  try {
    std::optional<SstOutcome> out = for_model(p.model, [&]<class M>() -> SstOutcome {
      if constexpr (requires(const M& m) { max_edge_length(m); }) {
        const M m(map, p.footprint, to_model_state<M>(p.start), to_model_state<M>(p.goal), p.tolerance);
        typename M::State lo{}, hi{};
        state_bounds(m, map->grid, lo, hi);
        return run_sst(m, lo, hi, max_edge_length(m), options);
      } else {
        SstOutcome none;
        none.error = "sst: no SST set-up for model " + p.model;
        return none;
      }
    });
    if (out) return std::move(*out);
  } catch (const std::exception& e) {
    bad.error = std::string("sst: ") + e.what();
    return bad;
  }
  bad.error = "sst: no SST set-up for model " + p.model;
  return bad;
}

}  // namespace bigha::sst
