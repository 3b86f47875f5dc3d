#pragma once
// Partial paths (PlanOptions::partial_path, planner.hpp): when a plan ends without a solution, the
// drivable path from the exact start to the vertex of the Forward tree nearest the goal region by
// the search's heuristic, among the vertices the vehicle can come to rest from in the free space.
//
// Built by the solutions' own code: the branch is re-integrated from the exact start
// (BiIgha::forward_path, as a kForwardGoal solution), the model's braking motion (stop_motion,
// connection.hpp) appended as a connection piece, and the whole checked by validate_path with the
// goal test off (the same exact collision checks, limits and costs as a solution). Never a
// solution: nothing here touches the incumbent, the solution count or the callbacks.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/search/bi_igha.hpp"
#include "bigha/core/search/bi_path.hpp"
#include "bigha/core/search/path_validator.hpp"

namespace bigha {

// Vertices tried, nearest the goal region first: a vertex whose braking collides (a fast car near a
// wall) gives way to the next; the bound keeps the work after the search to a few milliseconds.
inline constexpr int kPartialPathCandidates = 64;

template <SearchModel M>
struct PartialPathSearch {
  std::optional<BiPath<M>> path;  // start .. vertex .. rest; validated without the goal test
  std::string reason;             // why there is none (empty when path is set)
  double heuristic_start = 0;     // the model's heuristic to the goal region at the start (cost units)
  double heuristic_end = 0;       // ... and at the path's last state
  uint32_t braking_states = 0;    // states of the braking motion at the path's end (0: the vertex is at rest)
  uint32_t candidates_tried = 0;
};

// The partial path of a finished search (call after BiIgha::run()).
template <ConnectingModel M>
PartialPathSearch<M> find_partial_path(const BiIgha<M>& bi, const M& model, const MapSnapshotPtr& map,
                                       int max_candidates = kPartialPathCandidates) {
  PartialPathSearch<M> r;
  const Igha<M>* forward = bi.forward();
  if (!forward) {
    r.reason = "the backward planner has no tree rooted at the start";
    return r;
  }
  r.heuristic_start = model.heuristic(model.start(), Direction::kForward);
  struct Candidate {
    double h, g;
    uint32_t id;
  };
  std::vector<Candidate> cands;
  const auto& pool = forward->pool();
  for (uint32_t id = 0; id < pool.size(); ++id) {
    if (pool[id].h < r.heuristic_start) cands.push_back({pool[id].h, pool[id].g, id});
  }
  if (cands.empty()) {
    r.reason = "no vertex of the Forward tree is nearer the goal region than the start";
    return r;
  }
  // Nearest first; among equals the cheaper, then the older vertex (deterministic).
  const auto nearer = [](const Candidate& a, const Candidate& b) {
    return a.h != b.h ? a.h < b.h : (a.g != b.g ? a.g < b.g : a.id < b.id);
  };
  const std::size_t head = std::min<std::size_t>(cands.size(), static_cast<std::size_t>(std::max(max_candidates, 1)));
  std::partial_sort(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(head), cands.end(), nearer);
  PathValidationOptions no_goal;
  no_goal.require_goal = false;
  uint32_t cannot_stop = 0;
  std::string refused;  // the validator's first refusal, for the reason
  for (std::size_t k = 0; k < head; ++k) {
    ++r.candidates_tried;
    std::optional<BiPath<M>> p = bi.forward_path(cands[k].id);
    if (!p) continue;
    const auto stop = model.stop_motion(p->states.back());
    if (!stop) {
      ++cannot_stop;
      continue;
    }
    if (stop->states.size() > 1) PathBuilder<M>(model, *p).append_connection(*stop);
    const double h_end = model.heuristic(p->states.back(), Direction::kForward);
    if (!(h_end < r.heuristic_start)) continue;  // braking carried it no nearer than the start
    const PathValidation v = validate_path(model, map, *p, no_goal);
    if (!v.ok) {
      if (refused.empty()) refused = v.message;
      continue;
    }
    r.braking_states = static_cast<uint32_t>(stop->states.size() - 1);
    r.heuristic_end = h_end;
    r.path = std::move(*p);
    return r;
  }
  r.reason = "none of the " + std::to_string(head) + " vertices nearest the goal region gives a drivable path that ends at rest (" +
             std::to_string(cannot_stop) + " cannot stop in the free space" + (refused.empty() ? "" : "; refused: " + refused) + ")";
  return r;
}

}  // namespace bigha
