#include "study_loader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "bigha/core/planner.hpp"

namespace bigha::experiments {
namespace {

class Collector : public google::protobuf::io::ErrorCollector {
 public:
  explicit Collector(std::string file) : file_(std::move(file)) {}
  void AddError(int line, int column, const std::string& message) override {
    if (errors_.empty()) errors_ = file_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string file_, errors_;
};

void check(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw StudyError(path + ": " + what);
}

}  // namespace

std::string LoadedStudy::problem_path(const System& s) const {
  return (std::filesystem::path(folder) / s.problem_file()).lexically_normal().string();
}

LoadedStudy load_study(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw StudyError(path + ": cannot open the study file");
  std::stringstream text;
  text << in.rdbuf();
  LoadedStudy out;
  google::protobuf::TextFormat::Parser parser;
  Collector errors(path);
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text.str(), &out.study)) {
    throw StudyError(errors.errors().empty() ? path + ": not a valid study" : errors.errors());
  }
  out.folder = std::filesystem::path(path).parent_path().string();
  if (out.folder.empty()) out.folder = ".";
  const Study& st = out.study;
  check(!st.name().empty(), path, "field 'name' is empty");
  check(st.systems_size() > 0, path, "no 'systems'");
  check(st.planners_size() > 0, path, "no 'planners'");
  check(st.max_expansions_per_direction() > 0, path, "'max_expansions_per_direction' must be > 0");
  std::set<std::string> names;
  for (const System& s : st.systems()) {
    const std::string where = "system '" + s.name() + "': ";
    check(!s.name().empty(), path, "a system has an empty 'name'");
    check(names.insert("system:" + s.name()).second, path, where + "duplicate name");
    const int dim = model_state_dim(s.model());
    check(dim > 0, path, where + "unknown 'model' '" + s.model() + "'");
    check(s.maps_size() > 0, path, where + "no 'maps'");
    check(!s.problem_file().empty(), path, where + "'problem_file' is empty");
    check(s.lcr_size() == 0 || s.lcr_size() == dim, path,
          where + "'lcr' needs " + std::to_string(dim) + " values for " + s.model());
    for (double r : s.lcr()) check(r > 0 && std::isfinite(r), path, where + "'lcr' values must be positive");
    check(s.edge_cost() > 0, path, where + "'edge_cost' must be > 0");
    for (const MapSpec& m : s.maps()) {
      check(!m.name().empty() && !m.path().empty(), path, where + "a map needs 'name' and 'path'");
      check(m.resolution_m() > 0, path, where + "map '" + m.name() + "': 'resolution_m' must be > 0");
      check(m.share() >= 0, path, where + "map '" + m.name() + "': 'share' must be >= 0");
    }
  }
  for (const Planner& p : st.planners()) {
    check(!p.name().empty(), path, "a planner has an empty 'name'");
    check(p.name().find_first_of(",\"\\ ") == std::string::npos, path,
          "planner '" + p.name() + "': names may not hold commas, quotes, backslashes or spaces");
    check(names.insert("planner:" + p.name()).second, path, "planner '" + p.name() + "': duplicate name");
    check(p.lcr_volume_scale() >= 0, path, "planner '" + p.name() + "': 'lcr_volume_scale' must be >= 0");
    check(p.near_meet().empty() || parse_near_meet_mode(p.near_meet()).has_value(), path,
          "planner '" + p.name() + "': 'near_meet' must be \"exact\" or \"paper\"");
    check(p.near_meet().empty() || uses_near_meet(p.kind()), path,
          "planner '" + p.name() + "': 'near_meet' applies only to BI_IGHA and IGHA_BACKWARD (its joins to the start)");
    check(p.heuristic().empty() || parse_heuristic_kind(p.heuristic()).has_value(), path,
          "planner '" + p.name() + "': 'heuristic' must be \"model\" or \"obstacle\"");
    check(p.heuristic().empty() || p.kind() != SST, path, "planner '" + p.name() + "': 'heuristic' applies only to the IGHA* variants");
    if (p.kind() == SST) check(p.time_limit_s() > 0, path, "planner '" + p.name() + "': SST needs 'time_limit_s' > 0");
  }
  return out;
}

bool uses_near_meet(PlannerKind kind) { return kind == BI_IGHA || kind == IGHA_BACKWARD; }

std::string near_meet_label(const Planner& planner) {
  if (!uses_near_meet(planner.kind())) return "none";
  return planner.near_meet().empty() ? "exact" : planner.near_meet();
}

std::vector<double> scaled_lcr(const System& system, const Planner& planner) {
  std::vector<double> lcr(system.lcr().begin(), system.lcr().end());
  const double scale = planner.lcr_volume_scale() > 0 ? planner.lcr_volume_scale() : 1.0;
  const double per_dim = lcr.empty() ? 1.0 : std::pow(scale, 1.0 / static_cast<double>(lcr.size()));
  for (double& r : lcr) r *= per_dim;
  return lcr;
}

}  // namespace bigha::experiments
