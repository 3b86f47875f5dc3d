// A daemon's solution as the core's solution event: what the CLI prints and what validate_solution
// (bigha/core/planner.hpp) checks.
#include "bigha/client/client.hpp"

namespace bigha {

PlanSolutionEvent as_plan_event(const Solution& s) {
  PlanSolutionEvent e;
  e.sequence = s.sequence;
  e.cost = s.cost;
  e.source = s.source;
  e.path = s.path;
  e.times_s = s.times_s;
  e.pieces = s.pieces;
  e.executable = s.executable;
  e.level_forward = s.level_forward;
  e.level_backward = s.level_backward;
  e.expansions_forward = s.expansions_forward;
  e.expansions_backward = s.expansions_backward;
  e.elapsed_ms = s.elapsed_ms;
  return e;
}

}  // namespace bigha
