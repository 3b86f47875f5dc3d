#pragma once
// Arguments of `bigha plan`, shared by offline planning and planning through the daemon.
#include <stdexcept>
#include <string>
#include <vector>

#include "bigha/core/planner.hpp"

namespace bigha::cli {

// A command-line mistake; main() prints "bigha: <message>" and exits with status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PlanArgs {
  std::string map_path;           // --map FILE (empty: the embedded generated map)
  double resolution_m = 0.1;      // --resolution M_PER_CELL, for formats without one
  bool allow_unknown = false;     // --allow-unknown: paths may cross the map's unknown cells
  std::string builtin_map = "city";  // which generated map when no --map: city | terrain
  bool daemon = false;            // --daemon: plan through bighad instead of in-process
  std::string map_id;             // --map-id ID (daemon mode)
  int domain_id = 0;              // --domain-id N (default $BIGHA_DOMAIN_ID, else 0)
  double timeout_s = 10.0;        // --timeout S: how long to wait for the daemon
  std::string security_dir;       // --security DIR: secure mode (DDS Security) with this participant's files
  PlanProblem problem;            // --model, --start, --goal, --tolerance, --start-tolerance
  PlanOptions options;            // --planner, --schedule, --near-meet, --max-expansions, --deadline-ms, --lcr, ...
  std::string png_path;           // --png FILE
  std::string path_out;           // --path-out FILE: the best path as JSON (path_json.hpp)
  bool json = false;              // --json: one JSON object per line
  bool have_start = false, have_goal = false;
};

// Parses the words after "plan". Throws UsageError naming the bad flag or value.
PlanArgs parse_plan_args(const std::vector<std::string>& args);
// The usage text of `bigha plan`.
std::string plan_usage();

}  // namespace bigha::cli
