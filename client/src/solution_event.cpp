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

PlanPartialPath as_partial_path(const Solution& s) {
  const PlanSolutionEvent e = as_plan_event(s);
  PlanPartialPath p;
  p.cost = e.cost;
  p.path = e.path;
  p.times_s = e.times_s;
  p.pieces = e.pieces;
  p.executable = e.executable;
  p.depth = e.depth;
  p.expansions_forward = e.expansions_forward;
  p.expansions_backward = e.expansions_backward;
  return p;
}

}  // namespace bigha
