#include "events.hpp"

#include <cstdio>

#include "path_json.hpp"

namespace bigha::cli {

Json solution_event(const PlanSolutionEvent& e, const std::string& model, bool with_path) {
  Json j;
  j["event"] = "solution";
  j["sequence"] = e.sequence;
  j["cost"] = e.cost;
  j["cost_unit"] = cost_unit(model);
  j["source"] = to_string(e.source);
  j["expansions"] = e.expansions_forward + e.expansions_backward;
  j["expansions_forward"] = e.expansions_forward;
  j["expansions_backward"] = e.expansions_backward;
  j["level"] = std::max(e.level_forward, e.level_backward);
  j["level_forward"] = e.level_forward;
  j["level_backward"] = e.level_backward;
  j["path_states"] = e.path.size();
  j["executable"] = e.executable;
  j["depth"] = e.depth.total();
  j["depth_forward"] = e.depth.forward;
  j["depth_backward"] = e.depth.backward;
  j["depth_connection"] = e.depth.connection;
  j["vertices_forward"] = e.vertices_forward;
  j["vertices_backward"] = e.vertices_backward;
  j["join_attempts"] = e.joins.attempts;
  j["join_successes"] = e.joins.successes;
  j["elapsed_ms"] = e.elapsed_ms;
  if (with_path) j["path"] = path_document(model, e);
  return j;
}

Json partial_event(const PlanPartialPath& p, const std::string& model, bool with_path) {
  Json j;
  j["event"] = "partial";
  j["source"] = "partial";
  j["reaches_goal"] = false;
  j["cost"] = p.cost;
  j["cost_unit"] = cost_unit(model);
  j["path_states"] = p.path.size();
  j["braking_states"] = p.braking_states;
  j["heuristic_to_goal"] = p.heuristic_to_goal;
  j["heuristic_start"] = p.heuristic_start;
  j["depth_forward"] = p.depth.forward;
  j["candidates_tried"] = p.candidates_tried;
  j["expansions"] = p.expansions_forward + p.expansions_backward;
  j["expansions_forward"] = p.expansions_forward;
  j["expansions_backward"] = p.expansions_backward;
  if (with_path) j["path"] = path_document(model, p);
  return j;
}

Json done_event(const PlanResult& r) {
  Json j;
  j["event"] = "done";
  j["status"] = to_string(r.status);
  j["solutions"] = r.solutions;
  j["best_cost"] = r.best ? Json(r.best->cost) : Json(nullptr);
  j["expansions"] = r.expansions_forward + r.expansions_backward;
  j["expansions_forward"] = r.expansions_forward;
  j["expansions_backward"] = r.expansions_backward;
  j["join_attempts"] = r.joins.attempts;
  j["join_successes"] = r.joins.successes;
  j["elapsed_ms"] = r.elapsed_ms;
  j["message"] = r.message;
  if (r.best) j["best_source"] = to_string(r.best->source);  // "previous": the warm start is still the path to drive
  if (!r.warm_start.empty()) {
    j["warm_start"] = r.warm_start;
    j["warm_start_emitted"] = r.warm_start_emitted;
    j["warm_start_ms"] = r.warm_start_ms;
  }
  if (!r.partial_reason.empty()) j["partial_reason"] = r.partial_reason;  // --partial-path without one
  return j;
}

Json error_event(int exit_code, const std::string& message) {
  Json j;
  j["event"] = "error";
  j["exit_code"] = exit_code;
  j["message"] = message;
  return j;
}

int fail(bool json, int exit_code, const std::string& message) {
  if (json) {
    emit(error_event(exit_code, message));
  } else {
    std::fprintf(stderr, "bigha: %s\n", message.c_str());
  }
  return exit_code;
}

void emit(const Json& event) {
  const std::string line = event.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

}  // namespace bigha::cli
