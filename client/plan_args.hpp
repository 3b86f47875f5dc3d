#pragma once
// Arguments of `bigha plan`, shared by offline planning and planning through the daemon: one option
// set (add_plan_options) that both paths parse, so the daemon sees every option the offline planner has.
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bigha/core/planner.hpp"

namespace bigha::cli {

// The exit statuses of every bigha command (also in --help and the README).
constexpr int kExitOk = 0;        // solved / done
constexpr int kExitInput = 1;     // bad input: a file, a state, a refusal by the daemon
constexpr int kExitUsage = 2;     // a flag or value on the command line
constexpr int kExitNoPath = 3;    // no path within the budget
constexpr int kExitNoDaemon = 4;  // no daemon answered in time, or DDS / security set-up failed
extern const char* const kExitStatusHelp;

// A command-line mistake found after parsing; reported like a parse error, exit status 2.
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
  PlanOptions options;            // --planner, --schedule, --near-meet, --heuristic, --max-expansions, --deadline-ms, --lcr, ...
  std::string png_path;           // --png FILE
  std::string path_out;           // --path-out FILE: the best path as JSON (path_json.hpp)
  std::string warm_start;         // --warm-start FILE: a --path-out document, the previous path (problem.previous)
  bool json = false;              // --json: one JSON event per line (docs/EVENTS.md)
  bool json_path = false;         // --json-path: solution events carry the path
  bool watch = false;             // --watch (with --daemon): after SUCCEEDED, print the path's validity on every map version until Ctrl-C
  bool have_start = false, have_goal = false;
  // The vehicle profile's name: offline --vehicle FILE's (its model, footprint and parameters are in
  // problem); with --daemon --vehicle-name NAME, one of the daemon's profiles (sent by name).
  std::string vehicle_name;
  bool model_given = false, footprint_given = false;  // --model, --footprint

  // The option texts before conversion (lists, words); finish_plan_args() turns them into the above.
  struct Text {
    std::string model, start, goal, tolerance, start_tolerance, footprint, planner, schedule, near_meet,
        variant, heuristic, lcr, hysteresis, vehicle, vehicle_name;
  } text;
};

// Adds the options of `bigha plan` to `cmd`, writing into `a` when parsed.
void add_plan_options(CLI::App& cmd, PlanArgs& a);
// Converts what add_plan_options() parsed; throws UsageError naming the flag for what the parser
// alone cannot see (combinations of flags), std::invalid_argument for a bad --vehicle profile.
void finish_plan_args(PlanArgs& a);

}  // namespace bigha::cli
