#pragma once
// Runs one planner on one problem and formats the result as one JSON line.
//
// Fields (units in the names): study, system, model, map, problem, planner, kind, hysteresis
// (-1 = infinity), lcr_scale, lcr, fixed_level, budget_per_direction, edge_cost, status, solved,
// first_cost, best_cost, exp_f, exp_b (expansions per direction; for SST, propagations in exp_f),
// vertices, wall_ms, levels_f / levels_b (expansions per level), near_meet (exact | paper), heuristic
// (model | obstacle),
// valid_solutions / invalid_solutions (emitted paths passing or failing validate_solution; paper
// mode: all but its bridges; `check` refuses a results file with a failing one), first_invalid ("solution
// K: " and the validator's message for the first failing path, K counting from 0; empty when none),
// join_attempts, join_successes, solutions (one row per improving solution: [exp_f, exp_b, cost,
// level_f, level_b, elapsed_ms, source, executable, depth_f, depth_b, depth_connection, vertices_f,
// vertices_b]; source 0 forward goal, 1 backward goal, 2 near-meet, 3 SST; SST rows stop at source),
// commit, host.
#include <string>

#include "study_data.hpp"

namespace bigha::experiments {

struct RunInfo {
  std::string commit, host;
};

std::string run_one(const LoadedStudy& study, const SystemData& system, const ProblemRow& problem,
                    const Planner& planner, const RunInfo& info);

// True when this build can run the planner (SST needs OMPL).
bool planner_available(const Planner& planner);

}  // namespace bigha::experiments
