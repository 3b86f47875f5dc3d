#pragma once
// The JSON Lines events of `bigha ... --json`: one schema for offline and daemon output
// (docs/EVENTS.md, docs/events.schema.json). Built with nlohmann-json; strings that are not UTF-8
// (a map id off the wire) are printed with U+FFFD in place of the bad bytes.
#include <string>

#include <nlohmann/json.hpp>

#include "bigha/core/planner.hpp"

namespace bigha::cli {

using Json = nlohmann::ordered_json;

// {"event":"solution", ...}; with_path adds "path": {"frame", "cost_unit", "states": [{"t", "x", ...}]}.
Json solution_event(const PlanSolutionEvent& e, const std::string& model, bool with_path);
// {"event":"partial", "source":"partial", "reaches_goal":false, ...}: --partial-path's path of a plan
// without a solution (PlanResult::partial); with_path adds its "path" document.
Json partial_event(const PlanPartialPath& p, const std::string& model, bool with_path);
// {"event":"done", ...} of an offline plan.
Json done_event(const PlanResult& r);
// {"event":"error","exit_code":N,"message":...}: what went wrong, with the exit status that follows.
Json error_event(int exit_code, const std::string& message);

// Reports a failure: an error event on stdout with --json, else "bigha: <message>" on stderr.
// Returns exit_code, for `return fail(...)`.
int fail(bool json, int exit_code, const std::string& message);

// Prints one event as one line on stdout and flushes.
void emit(const Json& event);

}  // namespace bigha::cli
