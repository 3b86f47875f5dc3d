#include "path_json.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bigha/core/models/model_info.hpp"

namespace bigha::cli {

const char* cost_unit(const std::string& model) {
  const ModelInfo* m = find_model(model);
  return m ? m->cost_unit.data() : "m";  // the registry's units are string literals: NUL-terminated
}

std::vector<std::string> state_keys(const std::string& model) {
  const ModelInfo* m = find_model(model);
  if (!m) return {};
  return {m->state_names.begin(), m->state_names.end()};
}

namespace {
// The one document of a path: a solution's, or (partial) a partial path's, marked as one.
nlohmann::ordered_json document(const std::string& model, double cost, bool executable,
                                const std::vector<std::vector<double>>& path, const std::vector<double>& times_s,
                                bool partial) {
  const std::vector<std::string> keys = state_keys(model);
  nlohmann::ordered_json doc;
  doc["model"] = model;
  doc["frame"] = kPathFrame;
  doc["cost"] = cost;
  doc["cost_unit"] = cost_unit(model);
  doc["executable"] = executable;
  if (partial) {
    doc["source"] = "partial";
    doc["partial"] = true;
    doc["reaches_goal"] = false;
  }
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < path.size(); ++i) {
    nlohmann::ordered_json s;
    s["t"] = i < times_s.size() ? times_s[i] : 0.0;
    for (std::size_t k = 0; k < keys.size() && k < path[i].size(); ++k) s[keys[k]] = path[i][k];
    states.push_back(std::move(s));
  }
  doc["states"] = std::move(states);
  return doc;
}

void write_document(const std::string& file, const nlohmann::ordered_json& doc) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("--path-out " + file + ": cannot write: " + std::strerror(errno));
  out << doc.dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error("--path-out " + file + ": write failed: " + std::strerror(errno));
}
}  // namespace

nlohmann::ordered_json path_document(const std::string& model, const PlanSolutionEvent& path) {
  return document(model, path.cost, path.executable, path.path, path.times_s, false);
}

nlohmann::ordered_json path_document(const std::string& model, const PlanPartialPath& path) {
  return document(model, path.cost, path.executable, path.path, path.times_s, true);
}

std::string path_json(const std::string& model, const PlanSolutionEvent& path) {
  return path_document(model, path).dump(2) + "\n";
}

void write_path_json(const std::string& file, const std::string& model, const PlanSolutionEvent& path) {
  write_document(file, path_document(model, path));
}

void write_path_json(const std::string& file, const std::string& model, const PlanPartialPath& path) {
  write_document(file, path_document(model, path));
}

PreviousPath read_path_json(const std::string& file, const std::string& model) {
  std::string where = "--warm-start ";
  where += file;
  where += ": ";
  auto bad = [&](const std::string& field, const std::string& what) {
    std::string m = where;
    m += field;
    m += ": ";
    m += what;
    return std::invalid_argument(m);
  };
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(where + "cannot read: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(where + "not a JSON document (" + e.what() + ")");
  }
  if (!doc.is_object()) throw std::invalid_argument(where + "not a --path-out document (a JSON object)");
  if (!doc.contains("model") || !doc["model"].is_string()) throw bad("model", "missing or not a string");
  const std::string file_model = doc["model"].get<std::string>();
  if (file_model != model) throw bad("model", file_model + ", the plan's model is " + model);
  if (doc.contains("frame") && doc["frame"] != kPathFrame) throw bad("frame", "must be \"map\"");
  if (!doc.contains("states") || !doc["states"].is_array() || doc["states"].empty())
    throw bad("states", "missing, not an array or empty");
  const std::vector<std::string> keys = state_keys(model);
  PreviousPath p;
  const auto& states = doc["states"];
  for (std::size_t i = 0; i < states.size(); ++i) {
    std::string at = "states[";
    at += std::to_string(i);
    at += "]";
    const auto& s = states[i];
    if (!s.is_object()) throw bad(at, "not an object");
    auto number = [&](const std::string& key) {
      const std::string field = at + "." + key;
      if (!s.contains(key)) throw bad(field, "missing");
      if (!s[key].is_number()) throw bad(field, "not a number");
      return s[key].get<double>();
    };
    p.times_s.push_back(number("t"));
    std::vector<double> state;
    for (const std::string& k : keys) state.push_back(number(k));
    p.states.push_back(std::move(state));
  }
  return p;
}

}  // namespace bigha::cli
