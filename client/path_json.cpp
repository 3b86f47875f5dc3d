#include "path_json.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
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

nlohmann::ordered_json path_document(const std::string& model, const PlanSolutionEvent& path) {
  const std::vector<std::string> keys = state_keys(model);
  nlohmann::ordered_json doc;
  doc["model"] = model;
  doc["frame"] = kPathFrame;
  doc["cost"] = path.cost;
  doc["cost_unit"] = cost_unit(model);
  doc["executable"] = path.executable;
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < path.path.size(); ++i) {
    nlohmann::ordered_json s;
    s["t"] = i < path.times_s.size() ? path.times_s[i] : 0.0;
    for (std::size_t k = 0; k < keys.size() && k < path.path[i].size(); ++k) s[keys[k]] = path.path[i][k];
    states.push_back(std::move(s));
  }
  doc["states"] = std::move(states);
  return doc;
}

std::string path_json(const std::string& model, const PlanSolutionEvent& path) {
  return path_document(model, path).dump(2) + "\n";
}

void write_path_json(const std::string& file, const std::string& model, const PlanSolutionEvent& path) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("--path-out " + file + ": cannot write: " + std::strerror(errno));
  out << path_json(model, path);
  out.close();
  if (!out) throw std::runtime_error("--path-out " + file + ": write failed: " + std::strerror(errno));
}

}  // namespace bigha::cli
