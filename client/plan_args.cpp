#include "plan_args.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <cstdlib>

#include "bigha/cli_support/app.hpp"
#include "path_json.hpp"
#include "bigha/core/vehicle_profile.hpp"

namespace bigha::cli {

const char* const kExitStatusHelp =
    "Exit status: 0 solved (or done), 1 bad input (a file, a state, a refusal by the daemon), 2 usage\n"
    "(a flag or value), 3 no path within the budget, 4 no daemon answered in time (or the DDS / security\n"
    "set-up failed).";

namespace {

namespace cs = bigha::cli_support;

const char* const kStateFormat = "x_m,y_m,theta_rad[,...] (the model's state: point2d x,y; cars x,y,theta[,v_mps]; "
                                 "hovercraft x,y,theta,vx_mps,vy_mps,omega_radps)";
const char* const kRegionFormat = "ALONG_M,CROSS_M,HEADING_RAD[,SPEED_MPS]";

const char* const kPlanFooter =
    "States are in metres, radians and metres per second in REP 103: x east (right on the map's picture),\n"
    "y north (up), theta counter-clockwise from +x. The map's origin is its lower-left corner: map.yaml's\n"
    "`origin`, (0, 0) for .map, .png, .pgm and .npy files. Unknown cells of a map.yaml are obstacles unless\n"
    "--allow-unknown. Without --map the embedded generated map is used (no files needed) with its demo\n"
    "start and goal. --max-expansions is per direction (default 50000; 0 = unlimited offline, the daemon's\n"
    "limit through it). --start-tolerance: where the backward search may stop around the start (default\n"
    "0,0,0,0: the start itself); every path still begins at the exact start. --near-meet exact (default):\n"
    "the two searches join through an exact motion of the model, so every path is drivable; paper: the\n"
    "paper's straight bridges within the LCR (for reproduction; such solutions say \"executable\": false).\n"
    "--heuristic obstacle: the model's heuristic or the shortest distance around the obstacles (through the\n"
    "free space shrunk by the footprint's inscribed radius), whichever is larger; offline built per plan,\n"
    "with --daemon kept by the daemon across requests to the same goal on the same map version.\n"
    "--path-out FILE writes the best path as JSON: model, cost, cost_unit, executable and its states with\n"
    "the model's own keys (t, x, y[, theta][, v][, vx, vy, omega]; s, m, rad, m/s, rad/s). --json prints\n"
    "one event per line (docs/EVENTS.md, docs/events.schema.json), errors included; --json-path adds the\n"
    "path to every solution event. --warm-start FILE (a --path-out document of the same model) joins the\n"
    "start to that path and, if it is still drivable on the map and ends in the goal region, reports it as\n"
    "solution 0 (source previous) before searching; later solutions must be cheaper than (1 - M) times its\n"
    "cost, M = --warm-start-margin (default 0.05). --partial-path: a plan that ends without a solution (budget\n"
    "spent or search space exhausted, not stopped; planner forward or bi) reports the drivable path from the\n"
    "start to the forward vertex nearest the goal region among those the vehicle can stop at, braking to rest\n"
    "appended: never a solution (exit status 3); --path-out writes it marked \"partial\": true, \"reaches_goal\":\n"
    "false; --png draws it dashed. --security DIR plans through a daemon in secure mode (DDS Security)\n"
    "with the certificate, key, CAs and signed governance and permissions in DIR.\n";

void set_region(const std::string& text, auto& region) {
  const auto t = cs::numbers(text);
  region.along_track_m = t[0];
  region.cross_track_m = t[1];
  region.heading_rad = t[2];
  if (t.size() == 4) region.speed_mps = t[3];
}

}  // namespace

void add_plan_options(CLI::App& cmd, PlanArgs& a) {
  cmd.footer(std::string(kPlanFooter) + kExitStatusHelp);
  // The map.
  cmd.add_option("--map", a.map_path, "map file: .map, .png, .pgm, .npy, map.yaml");
  cmd.add_option("--resolution", a.resolution_m, "metres per cell, for formats that carry none")
      ->check(cs::positive("metres per cell"))->capture_default_str();
  cmd.add_flag("--allow-unknown", a.allow_unknown, "paths may cross the map's unknown cells");
  cmd.add_option("--builtin", a.builtin_map, "generated map without --map")->check(cs::one_of({"city", "terrain"}))
      ->capture_default_str();
  // The problem.
  cmd.add_option("--model", a.text.model, "vehicle model (default kinematic_car; kinodynamic_car on terrain)")
      ->check(cs::one_of(model_names()));
  cmd.add_option("--start", a.text.start, "start state")->check(cs::number_list(2, 6, kStateFormat));
  cmd.add_option("--goal", a.text.goal, "goal state")->check(cs::number_list(2, 6, kStateFormat));
  cmd.add_option("--tolerance", a.text.tolerance, "goal region (default 2,2,0.2)")
      ->check(cs::number_list(3, 4, kRegionFormat));
  cmd.add_option("--start-tolerance", a.text.start_tolerance, "where the backward search may stop around the start")
      ->check(cs::number_list(3, 4, kRegionFormat, true));
  cmd.add_option("--footprint", a.text.footprint, "vehicle rectangle LENGTH_M,WIDTH_M (default 2.6,1.6; overrides --vehicle's)")
      ->check(cs::number_list(2, 2, "LENGTH_M,WIDTH_M (positive)", true));
  cmd.add_option("--vehicle", a.text.vehicle, "vehicle profile (YAML: model, footprint, the model's parameters; docs/VEHICLES.md)")
      ->check(cs::non_empty("a profile file such as configs/vehicles/kinematic_car.yaml"));
  cmd.add_option("--vehicle-name", a.text.vehicle_name, "with --daemon: one of the daemon's vehicle profiles (bigha status lists them)")
      ->check(cs::non_empty("a profile name such as long_wheelbase_car"));
  // The planner.
  cmd.add_option("--planner", a.text.planner, "search direction(s)")->check(cs::one_of({"forward", "backward", "bi"}));
  cmd.add_option("--schedule", a.text.schedule, "how the two searches share time")->check(cs::one_of({"lockstep", "threads"}));
  cmd.add_option("--near-meet", a.text.near_meet, "how the searches join")->check(cs::one_of({"exact", "paper"}));
  cmd.add_option("--variant", a.text.variant, "search variant")->check(cs::one_of({"igha", "hastar", "hastar-m"}));
  cmd.add_option("--heuristic", a.text.heuristic, "model (default): the model's own; obstacle: also the distance around obstacles")
      ->check(cs::one_of({"model", "obstacle"}));
  cmd.add_option("--fixed-level", a.options.fixed_level, "level of --variant hastar")->check(cs::count("levels"))
      ->capture_default_str();
  cmd.add_option("--levels", a.options.num_levels, "resolution levels")->check(cs::count("levels"))->capture_default_str();
  cmd.add_option("--lcr", a.text.lcr, "local controllability radius per state dimension (default: the model's)")
      ->check(cs::number_list(1, 6, "one radius per state dimension, in the state's units", true));
  cmd.add_option("--hysteresis", a.text.hysteresis, "pops before dropping a level, N or inf (default inf)")
      ->check(cs::one_of({"inf", "infinity"}) | cs::count("pops"));
  cmd.add_option("--goal-samples", a.options.goal_samples, "extra backward roots sampled in the goal region")
      ->check(cs::count("samples"));
  cmd.add_option("--seed", a.options.seed, "random seed (goal samples)")->check(cs::count("(seed)"))->capture_default_str();
  // Budgets.
  cmd.add_option("--max-expansions", a.options.max_expansions_per_direction, "expansions per direction; 0 = unlimited (--daemon: its limit)")
      ->check(cs::count("expansions"))->capture_default_str();
  cmd.add_option("--max-total-expansions", a.options.max_expansions_total, "expansions of both directions; 0 = unlimited (--daemon: its limit)")
      ->check(cs::count("expansions"));
  cmd.add_option("--deadline-ms", a.options.deadline_ms, "wall-clock budget in milliseconds; 0 = none (--daemon: its limit)")
      ->check(cs::non_negative("milliseconds"));
  // Output.
  cmd.add_option("--png", a.png_path, "draw the map, both search trees and the best path");
  cmd.add_flag("--json", a.json, "one JSON event per line on stdout (docs/EVENTS.md)");
  cmd.add_flag("--json-path", a.json_path, "solution events carry the path (with --json)");
  cmd.add_option("--path-out", a.path_out, "write the best path as JSON to FILE");
  cmd.add_flag("--partial-path", a.options.partial_path,
               "without a solution, report the drivable path to rest nearest the goal (never a solution)");
  cmd.add_option("--warm-start", a.warm_start, "a previous path (a --path-out FILE) to start from")
      ->check(cs::non_empty("a file written by --path-out"));
  cmd.add_option("--warm-start-margin", a.options.warm_start_margin,
                 "fraction by which a new path must be cheaper than the warm start's to replace it")
      ->check(cs::non_negative("(a fraction of the cost, below 1)"))->capture_default_str();
  // Through the daemon.
  cmd.add_flag("--daemon", a.daemon, "plan through a running bighad instead of in-process");
  cmd.add_option("--map-id", a.map_id, "the daemon's map (with --daemon)");
  cmd.add_flag("--watch", a.watch,
               "with --daemon: keep printing whether the path is still valid on every map version, until Ctrl-C");
  cmd.add_option("--domain-id", a.domain_id, "DDS domain (default $BIGHA_DOMAIN_ID, else 0)")
      ->envname("BIGHA_DOMAIN_ID")->check(cs::domain_id());
  cmd.add_option("--timeout", a.timeout_s, "seconds to wait for the daemon")->check(cs::positive("seconds"))
      ->capture_default_str();
  cmd.add_option("--security", a.security_dir, "secure mode (DDS Security) with this participant's files")
      ->check(cs::non_empty("a folder (the one with cert.pem, key.pem and the CAs)"));
}

namespace {
// An output that cannot be written is refused before planning, not after minutes of it.
void check_writable(const char* flag, const std::string& file) {
  if (file.empty()) return;
  namespace fs = std::filesystem;
  const fs::path p(file);
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw UsageError(std::string(flag) + " " + file + ": is a folder; give a file name");
  if (!fs::is_directory(folder, ec))
    throw UsageError(std::string(flag) + " " + file + ": the folder " + folder.string() + " does not exist");
  const bool exists = fs::exists(p, ec);
  if (::access(exists ? p.c_str() : folder.c_str(), W_OK) != 0)
    throw UsageError(std::string(flag) + " " + file + ": cannot be written (" + std::strerror(errno) + ")");
}
}  // namespace

void finish_plan_args(PlanArgs& a) {
  const auto& t = a.text;
  if (!t.vehicle.empty() && a.daemon) {
    throw UsageError("--vehicle FILE: applies offline; with --daemon name one of the daemon's profiles with --vehicle-name NAME "
                     "(bigha status lists them)");
  }
  if (!t.vehicle_name.empty() && !a.daemon)
    throw UsageError("--vehicle-name: names one of a daemon's profiles and needs --daemon; offline use --vehicle FILE");
  a.model_given = !t.model.empty();
  a.footprint_given = !t.footprint.empty();
  if (!t.vehicle_name.empty()) a.vehicle_name = t.vehicle_name;
  if (!t.model.empty()) a.problem.model = t.model;
  else if (a.map_path.empty() && a.builtin_map == "terrain") a.problem.model = "kinodynamic_car";
  if (!t.vehicle.empty()) {  // a bad profile throws std::invalid_argument: exit status 1
    const VehicleProfile vehicle = load_vehicle_profile(t.vehicle);
    if (!t.model.empty()) check_profile_model(vehicle, t.model);
    apply_vehicle_profile(vehicle, a.problem);  // the profile's model, footprint and parameters
    a.vehicle_name = vehicle.name;
  }
  a.have_start = !t.start.empty();
  a.have_goal = !t.goal.empty();
  if (a.have_start) a.problem.start = cli_support::numbers(t.start);
  if (a.have_goal) a.problem.goal = cli_support::numbers(t.goal);
  if (!t.tolerance.empty()) set_region(t.tolerance, a.problem.tolerance);
  if (!t.start_tolerance.empty()) set_region(t.start_tolerance, a.problem.start_tolerance);
  if (!t.footprint.empty()) {
    const auto f = cli_support::numbers(t.footprint);
    if (f[0] <= 0 || f[1] <= 0) throw UsageError("--footprint: takes LENGTH_M,WIDTH_M, both > 0 metres");
    a.problem.footprint = Footprint{f[0], f[1]};  // a rectangle, also in place of a profile's polygon
  }
  if (!t.planner.empty()) a.options.planner = *parse_planner_kind(t.planner);
  if (!t.schedule.empty()) a.options.schedule = *parse_schedule(t.schedule);
  if (!t.near_meet.empty()) a.options.near_meet = *parse_near_meet_mode(t.near_meet);
  if (!t.variant.empty()) a.options.variant = *parse_search_variant(t.variant);
  if (!t.heuristic.empty()) a.options.heuristic = *parse_heuristic_kind(t.heuristic);
  if (!t.lcr.empty()) a.options.lcr = cli_support::numbers(t.lcr);
  if (!t.hysteresis.empty() && t.hysteresis != "inf" && t.hysteresis != "infinity") {
    const unsigned long long pops = std::stoull(t.hysteresis);
    if (pops > 1000000000ULL) throw UsageError("--hysteresis: at most 1000000000 pops, or inf");
    a.options.hysteresis = static_cast<int>(pops);
  }
  if (!a.security_dir.empty() && !a.daemon)
    throw UsageError("--security: applies only with --daemon (offline planning uses no DDS)");
  if (a.json_path && !a.json) throw UsageError("--json-path: applies only with --json");
  if (a.watch && !a.daemon) throw UsageError("--watch: applies only with --daemon (the daemon re-validates the path on its map versions)");
  if (!(a.options.warm_start_margin < 1)) throw UsageError("--warm-start-margin: a fraction of the cost in [0, 1)");
  if (!a.warm_start.empty()) {
    if (a.daemon) throw UsageError("--warm-start: offline only for now (the daemon takes no previous path yet)");
    a.problem.previous = read_path_json(a.warm_start, a.problem.model);  // std::invalid_argument: exit status 1
  }
  check_writable("--path-out", a.path_out);
  check_writable("--png", a.png_path);
}

}  // namespace bigha::cli
