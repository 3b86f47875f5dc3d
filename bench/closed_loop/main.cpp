// bigha-closed-loop: drives the KinodynamicCar on race-2 through seeded waypoint missions, replanning
// through a bighad at 25 Hz (simulated time), for IGHA* and Bi-IGHA* at several expansion budgets
// per plan (issue #6, "Closed-loop driving"; the paper's claim H5). See --help and docs/CLOSED_LOOP.md.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../experiments/machine_info.hpp"
#include "../experiments/progress.hpp"
#include "bigha/cli_support/app.hpp"
#include "bigha/client/client.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/wire/participant.hpp"
#include "child_daemon.hpp"
#include "drive.hpp"
#include "mission.hpp"
#include "report.hpp"

#ifndef BIGHA_BIGHAD_PATH
#define BIGHA_BIGHAD_PATH "bighad"
#endif
#ifndef BIGHA_DEFAULT_DATA_DIR
#define BIGHA_DEFAULT_DATA_DIR "../shared/data"
#endif
#ifndef BIGHA_MISSIONS_DIR
#define BIGHA_MISSIONS_DIR "bench/closed_loop/missions"
#endif

namespace {

using namespace bigha;
using namespace bigha::closed_loop;
using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0, kExitMissionFailed = 1, kExitUsage = 2, kExitDaemon = 3;
const char* kMapCredit = "map: race-2, IGHAStar repository (BSD 3-Clause), from BeamNG terrain";

const char* kFooter =
    "Drives a simulated kinodynamic car on race-2 through waypoint missions, replanning through bighad\n"
    "every 40 ms of simulated time (docs/CLOSED_LOOP.md). Missions: the study's stored missions\n"
    "(missions/race-2_study.csv, or race-2_smoke.csv with --smoke; x y theta v in REP 103) unless\n"
    "--missions-file or --sample. --bridges: what the car does with Bi-IGHA*'s paper-mode bridges:\n"
    "interpolate (drive along their states) or drivable (only bridges some control could cover; vehicle.hpp).\n"
    "--smoke: one short mission (2 waypoints 12..18 m apart), both planners at 5000, --require-success.\n"
    "Exit status: 0 done, 1 a mission failed under --require-success, 2 bad arguments or input, 3 daemon or DDS failure.";
struct Args {
  MissionSpec spec;
  SimOptions sim;
  std::vector<uint64_t> budgets = {5000, 2500, 1250};
  std::vector<PlannerKind> planners = {PlannerKind::kForward, PlannerKind::kBidirectional};
  std::string out_dir = "out/closed_loop";
  int domain_id = 193;
  bool daemon_running = false;
  std::string bighad = BIGHA_BIGHAD_PATH;
  std::string data_dir = BIGHA_DEFAULT_DATA_DIR;
  std::string map_path;
  std::string missions_file;  // empty: the stored missions of the study (or of --smoke)
  bool sample = false;
  bool missions_given = false;
  bool require_success = false;
  bool trace = false;
};

struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Parses the command line into `a`; returns the exit status when the program should not go on.
std::optional<int> parse_args(int argc, char** argv, Args& a) {
  namespace cs = bigha::cli_support;
  a.sim.tolerance = GoalTolerance{2.0, 2.0, kPi, 20.0};  // 2 m box, any heading, any speed of the model's range
  a.spec.tolerance = a.sim.tolerance;
  bool smoke = false;
  std::string budgets, planners, bridges, near_meet, lcr, hysteresis, heuristic;
  CLI::App app{"bigha-closed-loop: drives a simulated kinodynamic car through missions, replanning through bighad",
               "bigha-closed-loop"};
  cs::set_common_options(app);
  app.footer(kFooter);
  CLI::Option* missions = app.add_option("--missions", a.spec.missions, "missions per configuration (the first N of a file)")
                              ->check(cs::count("missions", 1))->capture_default_str();
  CLI::Option* file = app.add_option("--missions-file", a.missions_file, "the missions to drive");
  CLI::Option* sample = app.add_flag("--sample", a.sample, "draw new missions instead (sample_missions)")->excludes(file);
  const auto sampling = [&](CLI::Option* o) { return o->needs(sample); };
  sampling(app.add_option("--waypoints", a.spec.waypoints, "waypoints per mission")->check(cs::count("waypoints", 1))
               ->capture_default_str());
  sampling(app.add_option("--min-leg-m", a.spec.min_leg_m, "shortest leg, metres")->check(cs::positive("metres"))
               ->capture_default_str());
  sampling(app.add_option("--max-leg-m", a.spec.max_leg_m, "longest leg, metres")->check(cs::positive("metres"))
               ->capture_default_str());
  sampling(app.add_option("--seed", a.spec.seed, "mission seed; every configuration drives the same missions")
               ->check(cs::count("(seed)"))->capture_default_str());
  app.add_option("--budgets", budgets, "expansions per plan, both directions together (default 5000,2500,1250)")
      ->check(cs::number_list(1, 64, "expansions per plan, comma-separated", true));
  app.add_option("--planners", planners, "igha (forward IGHA*) and/or bi (Bi-IGHA*), comma-separated (default igha,bi)")
      ->check(cs::list_of({"igha", "forward", "bi"}));
  app.add_option("--window-m", a.sim.window_m, "side of the robot-centred map window, metres")
      ->check(cs::positive("metres"))->capture_default_str();
  app.add_option("--max-mission-s", a.sim.max_mission_s, "simulated time limit of a mission, seconds")
      ->check(cs::positive("seconds"))->capture_default_str();
  app.add_option("--near-meet", near_meet, "how Bi-IGHA* joins its searches (default exact)")->check(cs::one_of({"exact", "paper"}));
  app.add_option("--lcr", lcr, "near-meet radius X_M,Y_M,THETA_RAD,V_MPS (default 1,1,pi/2,2.5)")
      ->check(cs::number_list(4, 4, "X_M,Y_M,THETA_RAD,V_MPS", true));
  app.add_option("--hysteresis", hysteresis, "IGHA*'s H for both planners, N or inf (default inf)")
      ->check(cs::one_of({"inf"}) | cs::count("pops"));
  app.add_option("--bridges", bridges, "interpolate (default) or drivable")->check(cs::one_of({"interpolate", "drivable"}));
  app.add_flag("--warm-start", a.sim.warm_start, "each plan replaces the last with warm_start (issue 24)");
  app.add_option("--heuristic", heuristic, "model (default) or obstacle")->check(cs::one_of({"model", "obstacle"}));
  app.add_flag("--partial-path", a.sim.partial_path, "drive the partial path of a plan without a solution (issue 24)");
  app.add_option("--out", a.out_dir, "missions.jsonl, table.md and one PNG per configuration of mission 0")->capture_default_str();
  app.add_option("--domain-id", a.domain_id, "DDS domain of the daemon")->check(cs::domain_id())->capture_default_str();
  app.add_flag("--daemon-running", a.daemon_running, "use a bighad already running on that domain");
  app.add_option("--bighad", a.bighad, "the daemon binary to start")->capture_default_str();
  app.add_option("--data-dir", a.data_dir, "folder of the real maps")->capture_default_str();
  app.add_option("--map", a.map_path, "the map (default DATA_DIR/maps/offroad/race-2.npy, with its _height.npy)");
  app.add_flag("--smoke", smoke, "one short mission, both planners at 5000, --require-success");
  app.add_flag("--require-success", a.require_success, "exit 1 unless every mission succeeds");
  app.add_flag("--trace", a.trace, "also write OUT/trace_<config>_mission<k>.csv, one line per tick");
  if (auto status = cs::parse(app, argc, argv)) return status;
  a.missions_given = missions->count() > 0;
  if (!budgets.empty()) {
    a.budgets.clear();
    for (double b : cs::numbers(budgets)) {
      if (b < 1 || b != static_cast<double>(static_cast<uint64_t>(b))) throw UsageError("--budgets: whole numbers >= 1 of expansions");
      a.budgets.push_back(static_cast<uint64_t>(b));
    }
  }
  if (!planners.empty()) {
    a.planners.clear();
    std::stringstream words(planners);
    for (std::string p; std::getline(words, p, ',');) a.planners.push_back(p == "bi" ? PlannerKind::kBidirectional : PlannerKind::kForward);
  }
  if (bridges == "drivable") a.sim.bridges = BridgePolicy::kDrivable;
  else if (bridges == "interpolate") a.sim.bridges = BridgePolicy::kInterpolate;
  if (!near_meet.empty()) a.sim.near_meet = *parse_near_meet_mode(near_meet);
  if (!lcr.empty()) a.sim.lcr = cs::numbers(lcr);
  if (!hysteresis.empty()) a.sim.hysteresis = hysteresis == "inf" ? -1 : std::stoi(hysteresis);
  if (!heuristic.empty()) a.sim.heuristic = *parse_heuristic_kind(heuristic);
  if (a.missions_file.empty()) {
    a.missions_file = std::string(BIGHA_MISSIONS_DIR) + (smoke ? "/race-2_smoke.csv" : "/race-2_study.csv");
  }
  if (smoke) {
    a.spec.missions = 1;
    a.spec.waypoints = 2;
    a.spec.min_leg_m = 12;
    a.spec.max_leg_m = 18;
    a.budgets = {5000};
    a.planners = {PlannerKind::kForward, PlannerKind::kBidirectional};
    a.require_success = true;
  }
  if (a.spec.min_leg_m > a.spec.max_leg_m) throw UsageError("--min-leg-m must not exceed --max-leg-m");
  if (a.sim.window_m < 4 * a.sim.goal_margin_m) throw UsageError("--window-m must be at least 10 metres");
  if (a.map_path.empty()) a.map_path = a.data_dir + "/maps/offroad/race-2.npy";
  return std::nullopt;
}

// Named after this process, so that requests reach this daemon and no other on the domain.
std::string own_daemon_name() { return "closed-loop-" + std::to_string(getpid()); }

std::string daemon_config() {
  return "name: \"" + own_daemon_name() + "\" pool: \"default\" slots: 1 queue_bound: 4\n"
         "limits { max_map_cells: 4194304 max_maps: 4 max_path_states: 100000 max_expansions: 1000000 "
         "max_deadline_ms: 60000 max_id_length: 128 "
         // The simulation runs faster than real time: its 25 Hz of simulated time is up to a few hundred
         // requests per wall-clock second when plans are quick. The per-client rate limit (50/s, burst 25,
         // for clients on a wall clock) refused up to 63% of a configuration's plans before, so how many
         // plans a configuration got depended on how fast the machine was; here it never binds, and a
         // refusal for capacity is re-sent (drive.cpp) and counted, never taken as the planner's failure.
         "max_requests_per_s_per_client: 1000000 max_request_burst_per_client: 1000000 }\n"
         // A client counts a daemon silent for three periods as gone: 2 s keeps a daemon on a loaded
         // machine alive; map versions are reported at once whatever the period.
         "status_period_s: 2.0 log_level: \"warn\"\n";
}

void clean_shared_memory() {
  if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
    // Not fatal: the tool may be missing; stale segments only waste memory.
  }
}

int run(const Args& a) {
  const auto t_start = Clock::now();
  // ---- the map and the model on it (ground truth)
  if (!std::filesystem::exists(a.map_path)) {
    std::fprintf(stderr, "bigha-closed-loop: map %s not found: give --data-dir (the folder holding maps/offroad/race-2.npy "
                         "and race-2_height.npy) or --map\n", a.map_path.c_str());
    return kExitUsage;
  }
  GridMap grid;
  try {
    grid = load_map(a.map_path, 0.1);  // race-2: 0.1 m/cell; <stem>_height.npy is loaded as elevation
  } catch (const MapLoadError& e) {
    std::fprintf(stderr, "bigha-closed-loop: %s\n", e.what());
    return kExitUsage;
  }
  if (!grid.has_elevation()) {
    std::fprintf(stderr, "bigha-closed-loop: %s has no elevation layer (its _height.npy is missing); the kinodynamic car "
                         "needs one\n", a.map_path.c_str());
    return kExitUsage;
  }
  const MapSnapshotPtr full = MapSnapshot::build(std::move(grid), "race-2", 1);
  const CarState dummy{full->grid.x_of(0), full->grid.y_of(0), 0, 0};
  const KinodynamicCar car(full, a.sim.footprint, dummy, dummy, a.sim.tolerance);
  World world{full, &car};

  std::vector<Mission> missions;
  if (a.sample) {
    std::fprintf(stderr, "closed-loop: sampling %d missions of %d waypoints (seed %llu)...\n", a.spec.missions,
                 a.spec.waypoints, static_cast<unsigned long long>(a.spec.seed));
    MissionSpec spec = a.spec;
    spec.footprint = a.sim.footprint;
    missions = sample_missions(full, car, spec);
  } else {
    try {
      missions = read_missions_file(a.missions_file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bigha-closed-loop: %s\n", e.what());
      return kExitUsage;
    }
    if (a.missions_given || a.spec.missions < static_cast<int>(missions.size())) {
      if (a.spec.missions > static_cast<int>(missions.size())) {
        std::fprintf(stderr, "bigha-closed-loop: --missions %d: %s holds %zu\n", a.spec.missions, a.missions_file.c_str(),
                     missions.size());
        return kExitUsage;
      }
      missions.resize(static_cast<std::size_t>(a.spec.missions));
    }
    std::fprintf(stderr, "closed-loop: %zu missions from %s\n", missions.size(), a.missions_file.c_str());
  }

  std::vector<PlannerConfig> configs;
  for (PlannerKind p : a.planners)
    for (uint64_t b : a.budgets) configs.push_back({p, b});

  // ---- the daemon and the client
  clean_shared_memory();
  std::unique_ptr<support::ChildDaemon> daemon;
  if (!a.daemon_running) {
    daemon = std::make_unique<support::ChildDaemon>(a.bighad, daemon_config(), a.domain_id, "bigha_closed_loop");
    std::fprintf(stderr, "closed-loop: started bighad (pid %d) on DDS domain %d\n", daemon->pid(), a.domain_id);
  }
  int exit_code = kExitOk;
  try {
    ClientOptions co;
    co.domain_id = a.domain_id;
    co.client_id = "closed-loop-" + std::to_string(getpid());
    if (daemon) co.daemon = own_daemon_name();
    co.discovery_timeout_s = 20;
    co.answer_timeout_s = 20;
    Client client(co);
    if (client.daemons(20).empty()) {
      throw ClientError("no bighad answered on DDS domain " + std::to_string(a.domain_id) +
                        (a.daemon_running ? " (--daemon-running: start one there)" : ""));
    }
    WindowPublisher windows(client, a.sim.map_id, a.sim.map_wait_s);

    std::filesystem::create_directories(a.out_dir);
    std::ofstream jsonl(a.out_dir + "/missions.jsonl");
    if (!jsonl) throw std::runtime_error("cannot write " + a.out_dir + "/missions.jsonl");

    std::vector<std::vector<MissionResult>> results(configs.size());
    const std::size_t total = configs.size() * missions.size();
    std::size_t done = 0;
    const auto t_loop = Clock::now();
    // Mission-major: a change of the machine's load hits every configuration alike.
    for (const Mission& mission : missions) {
      for (std::size_t c = 0; c < configs.size(); ++c) {
        const auto t0 = Clock::now();
        const std::string prefix = configs[c].slug() + "-m" + std::to_string(mission.index);
        std::ofstream trace;
        if (a.trace) {
          const std::string path = a.out_dir + "/trace_" + configs[c].slug() + "_mission" + std::to_string(mission.index) + ".csv";
          trace.open(path);
          if (!trace) throw std::runtime_error("cannot write " + path);
        }
        MissionResult r = drive_mission(client, windows, world, mission, configs[c], a.sim, prefix, a.trace ? &trace : nullptr);
        jsonl << mission_json(r, mission, a.spec.seed, a.sim) << "\n" << std::flush;
        if (mission.index == missions.front().index) {
          write_mission_png(a.out_dir + "/" + configs[c].slug() + "_mission" + std::to_string(mission.index) + ".png",
                            full->grid, mission, r, a.sim, kMapCredit);
        }
        ++done;
        const double elapsed = std::chrono::duration<double>(Clock::now() - t_loop).count();
        std::fprintf(stderr,
                     "closed-loop: mission %zu/%zu (%s %llu, mission %d): %s in %.2f s simulated, %d plans, %.1f%% without "
                     "solution, %.0f s wall; elapsed %s, ETA %s\n",
                     done, total, configs[c].name().c_str(), static_cast<unsigned long long>(configs[c].expansions_per_plan),
                     mission.index, std::string(to_string(r.end)).c_str(), r.time_s, r.plans,
                     r.plans ? 100.0 * r.plans_without_solution / r.plans : 0.0,
                     std::chrono::duration<double>(Clock::now() - t0).count(),
                     experiments::format_duration_s(elapsed).c_str(),
                     experiments::format_duration_s(elapsed * static_cast<double>(total - done) / static_cast<double>(done)).c_str());
        if (r.end != MissionEnd::kSuccess) std::fprintf(stderr, "closed-loop:   %s\n", r.message.c_str());
        results[c].push_back(std::move(r));
      }
    }

    std::vector<ConfigSummary> rows;
    bool all_ok = true;
    for (std::size_t c = 0; c < configs.size(); ++c) {
      rows.push_back(summarise(configs[c], results[c]));
      all_ok = all_ok && rows.back().successes == rows.back().missions;
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
    std::ostringstream md;
    md << "Closed-loop study on race-2: " << missions.size() << " missions of " << a.spec.waypoints << " waypoints ("
       << a.spec.min_leg_m << "-" << a.spec.max_leg_m << " m legs), seed " << a.spec.seed << ", window " << a.sim.window_m
       << " m, bridges " << (a.sim.bridges == BridgePolicy::kDrivable ? "only if drivable" : "interpolated") << ", 25 Hz simulated; " << experiments::format_duration_s(wall_s) << " wall on "
       << experiments::machine_description() << ".\n\n"
       << markdown_table(rows);
    std::ofstream(a.out_dir + "/table.md") << md.str();
    std::printf("%s", text_table(rows).c_str());
    std::printf("closed-loop: %zu missions x %zu configurations in %s; results in %s/ (missions.jsonl, table.md, PNGs)\n",
                missions.size(), configs.size(), experiments::format_duration_s(wall_s).c_str(), a.out_dir.c_str());
    if (a.require_success && !all_ok) {
      std::fprintf(stderr, "closed-loop: a mission failed (--require-success)\n");
      exit_code = kExitMissionFailed;
    }
    // With its own daemon (daemon_config) nothing should be refused for capacity; a refusal means the
    // results depend on the machine's speed again (the plan was re-sent, but its tick waited in wall time).
    int capacity_retries = 0;
    for (const auto& per_config : results)
      for (const MissionResult& r : per_config) capacity_retries += r.capacity_retries;
    if (capacity_retries > 0) {
      std::fprintf(stderr, "closed-loop: the daemon refused %d plans for capacity (OVER_CAPACITY; re-sent)%s\n",
                   capacity_retries, a.daemon_running ? "" : ": its own daemon's limits should never bind");
      if (a.require_success && !a.daemon_running) exit_code = kExitMissionFailed;
    }
  } catch (const std::exception& e) {
    // The daemon did not answer (ClientError), or answered with something unusable.
    std::fprintf(stderr, "bigha-closed-loop: %s\n", e.what());
    if (daemon) {
      const std::string log = daemon->log();
      std::fprintf(stderr, "---- end of the bighad log ----\n%s\n---- end ----\n",
                   log.substr(log.size() > 4000 ? log.size() - 4000 : 0).c_str());
    }
    exit_code = kExitDaemon;
  }
  if (daemon) {
    const int rc = daemon->terminate(std::chrono::seconds(10));
    if (rc != 0 && exit_code == kExitOk) {
      std::fprintf(stderr, "bigha-closed-loop: bighad exited with %d\n", rc);
      exit_code = kExitDaemon;
    }
    if (exit_code == kExitDaemon) std::fprintf(stderr, "bigha-closed-loop: the bighad log is kept in %s\n", daemon->dir().c_str());
    else daemon->remove_files();
  }
  clean_shared_memory();
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    Args args;
    if (auto status = parse_args(argc, argv, args)) return *status;
    return run(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "bigha-closed-loop: %s (see --help)\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bigha-closed-loop: %s\n", e.what());
    return kExitUsage;
  }
}
