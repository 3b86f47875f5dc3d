#pragma once
// plan() with every emitted solution kept, in order (the callback may run on a search thread).
#include <mutex>
#include <vector>

#include "bigha/core/planner.hpp"

namespace bigha::testing {

struct Collected {
  std::vector<PlanSolutionEvent> events;
  PlanResult result;
};

inline Collected solve(const MapSnapshotPtr& map, const PlanProblem& p, const PlanOptions& o) {
  Collected c;
  std::mutex mu;
  c.result = plan(map, p, o, [&](const PlanSolutionEvent& e) {
    std::lock_guard<std::mutex> lock(mu);
    c.events.push_back(e);
  });
  return c;
}

}  // namespace bigha::testing
