#pragma once
// `bigha plan --path-out FILE`: the best path as one JSON document,
//   {"model": ..., "frame": "map", "cost": ..., "cost_unit": "m"|"s", "executable": ...,
//    "states": [{"t": ..., "x": ..., "y": ..., ...}, ...]}
// with the model's own state keys only: point2d x, y; kinematic_car x, y, theta; kinodynamic_car
// x, y, theta, v; hovercraft x, y, theta, vx, vy, omega. Metres, radians, seconds, m/s, rad/s.
// A partial path's document (--partial-path, PlanOptions::partial_path) is the same with
// "source": "partial", "partial": true, "reaches_goal": false after "executable".
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bigha/core/planner.hpp"

namespace bigha::cli {

// "m" for the models that cost path length, "s" for those that cost time.
const char* cost_unit(const std::string& model);

// The state keys of a model, in state order (empty for an unknown model).
std::vector<std::string> state_keys(const std::string& model);

// The frame every state is in: the map's, REP 103 (x east, y north, theta counter-clockwise; t seconds
// from the start).
inline constexpr const char* kPathFrame = "map";

// The document (also the "path" of --json-path solution events).
nlohmann::ordered_json path_document(const std::string& model, const PlanSolutionEvent& path);
nlohmann::ordered_json path_document(const std::string& model, const PlanPartialPath& path);

// The document as text (two-space indentation).
std::string path_json(const std::string& model, const PlanSolutionEvent& path);

// Writes it to `file`; throws std::runtime_error naming the file when that fails.
void write_path_json(const std::string& file, const std::string& model, const PlanSolutionEvent& path);
void write_path_json(const std::string& file, const std::string& model, const PlanPartialPath& path);

// `bigha plan --warm-start FILE`: reads such a document back as a warm start's previous path for a plan
// of `model` (the states with their time stamps; cost and executable are recomputed by the planner).
// Throws std::invalid_argument naming the flag, the file and the field, e.g.
// "--warm-start p.json: states[3].theta: missing" or "--warm-start p.json: model: kinodynamic_car, the
// plan's model is kinematic_car".
PreviousPath read_path_json(const std::string& file, const std::string& model);

}  // namespace bigha::cli
