#pragma once
// `bigha plan` without --daemon: load (or generate) the map, plan in-process, stream solutions.
#include "plan_args.hpp"

namespace bigha::cli {

// Returns the process exit status: 0 solved, 1 bad input (map, states), 3 no path.
int run_offline_plan(PlanArgs args);

// Shared by offline and daemon planning: how solutions and the final line are printed.
void print_solution(const PlanSolutionEvent& e, const std::string& model, bool json, bool with_path = false);
void print_done(const PlanResult& r, bool json);
// --partial-path: the partial path of a plan without a solution (a "partial" event with --json).
void print_partial(const PlanPartialPath& p, const std::string& model, bool json, bool with_path);

}  // namespace bigha::cli
