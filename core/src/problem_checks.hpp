#pragma once
// The problem checks of the planner facade (planner.cpp): everything validate_problem and plan()
// check before and after building the model. Internal to bigha_core: not installed, not part of the
// public API (bigha/core/planner.hpp).
#include <string>
#include <vector>

#include "bigha/core/planner.hpp"

namespace bigha::plan_checks {

using E = PlanErrorCode;
inline PlanError err(E code, std::string message) { return PlanError{code, std::move(message)}; }

// "(1, 2, 3)": a state in a message.
std::string describe(const std::vector<double>& s);

// Everything that can be checked without building the model: model name, state sizes and numbers,
// tolerances, vehicle parameters, start and goal on the map, options.
PlanError validate_without_model(const MapSnapshot& map, const PlanProblem& p, const PlanOptions& o);

// The model's own limits (e.g. speed bounds) at start and goal.
template <class M>
PlanError check_model_limits(const M& model, const PlanProblem& p) {
  if (!model.is_valid(model.start()))
    return err(E::kInvalidState, "start " + describe(p.start) + " violates the " + p.model + "'s state limits");
  if (!model.is_valid(model.goal()))
    return err(E::kInvalidState, "goal " + describe(p.goal) + " violates the " + p.model + "'s state limits");
  return {};
}

}  // namespace bigha::plan_checks
