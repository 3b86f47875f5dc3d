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
#include <sstream>
#include <string>
#include <vector>

#include "../experiments/machine_info.hpp"
#include "../experiments/progress.hpp"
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

const char* kUsage =
    "usage: bigha-closed-loop [--missions N] [--missions-file FILE | --sample [--waypoints N] [--min-leg-m M]\n"
    "                         [--max-leg-m M] [--seed N]]\n"
    "                         [--budgets A,B,..] [--planners igha,bi]\n"
    "                         [--window-m M] [--max-mission-s S] [--bridges interpolate|drivable] [--out DIR]\n"
    "                         [--near-meet exact|paper] [--lcr X,Y,THETA,V] [--hysteresis N|inf]\n"
    "                         [--domain-id N] [--daemon-running]\n"
    "                         [--bighad PATH] [--data-dir DIR] [--map FILE] [--smoke] [--require-success] [--trace]\n"
    "Drives a simulated kinodynamic car on race-2 through waypoint missions, replanning through bighad\n"
    "every 40 ms of simulated time (docs/CLOSED_LOOP.md).\n"
    "  --missions N       missions per configuration (default 15; the first N of a missions file)\n"
    "  --missions-file F  the missions to drive (default: the study's stored missions, missions/race-2_study.csv,\n"
    "                     or race-2_smoke.csv with --smoke; x y theta v in REP 103)\n"
    "  --sample           draw new missions instead (sample_missions), with:\n"
    "  --waypoints N      waypoints per mission (default 3), legs --min-leg-m..--max-leg-m apart (15..40)\n"
    "  --seed N           mission seed (default 1); every configuration drives the same missions\n"
    "  --budgets LIST     expansions per plan, both directions together (default 5000,2500,1250)\n"
    "  --planners LIST    igha (forward IGHA*) and/or bi (Bi-IGHA*) (default igha,bi)\n"
    "  --window-m M       side of the robot-centred map window, metres (default 30)\n"
    "  --max-mission-s S  simulated time limit of a mission (default 60)\n"
    "  --near-meet MODE   how Bi-IGHA* joins its searches: exact (default: drivable connections) or paper\n"
    "                     (the paper's straight bridges, driven as --bridges says)\n"
    "  --lcr LIST         near-meet radius (m, m, rad, m/s; default the planner's 1,1,pi/2,2.5)\n"
    "  --hysteresis N     IGHA*'s H for both planners (default inf)\n"
    "  --bridges POLICY   what the car does with Bi-IGHA*'s bridges: interpolate (drive along their states,\n"
    "                     default) or drivable (only bridges some control could cover: it takes the\n"
    "                     cheapest solution with no undrivable bridge in its first tick; see vehicle.hpp)\n"
    "  --out DIR          missions.jsonl, table.md and one PNG per configuration of mission 0\n"
    "                     (default out/closed_loop)\n"
    "  --domain-id N      DDS domain of the daemon (default 193)\n"
    "  --daemon-running   use a bighad already running on that domain instead of starting one\n"
    "  --bighad PATH      the daemon binary to start (default: the one built with this tool)\n"
    "  --data-dir DIR     folder of the real maps (default: the build's BIGHA_DATA_DIR)\n"
    "  --map FILE         the map (default DATA_DIR/maps/offroad/race-2.npy, with its _height.npy)\n"
    "  --smoke            one short mission (2 waypoints 12..18 m apart), both planners at 5000, --require-success\n"
    "  --require-success  exit 1 unless every mission succeeds\n"
    "  --trace            also write OUT/trace_<config>_mission<k>.csv: one line per tick (vehicle, goal, plan)\n"
    "Exit status: 0 done, 1 a mission failed under --require-success, 2 bad arguments or input, 3 daemon or DDS failure.\n";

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

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

uint64_t parse_count(const std::string& flag, const std::string& text, uint64_t min) {
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-' || v < min) {
    throw UsageError(flag + ": '" + text + "' is not an integer >= " + std::to_string(min));
  }
  return v;
}

double parse_positive(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v > 0) || !std::isfinite(v)) throw UsageError(flag + ": '" + text + "' is not a positive number");
  return v;
}

Args parse_args(int argc, char** argv) {
  Args a;
  a.sim.tolerance = GoalTolerance{2.0, 2.0, kPi, 20.0};  // 2 m box, any heading, any speed of the model's range
  a.spec.tolerance = a.sim.tolerance;
  bool smoke = false;
  std::string sampling_flag;  // the last flag that only sampling uses
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(f + " needs a value");
      return argv[++i];
    };
    if (f == "--help" || f == "-h") {
      std::printf("%s", kUsage);
      std::exit(kExitOk);
    } else if (f == "--missions") {
      a.spec.missions = static_cast<int>(parse_count(f, value(), 1));
      a.missions_given = true;
    } else if (f == "--missions-file") {
      a.missions_file = value();
    } else if (f == "--sample") {
      a.sample = true;
    } else if (f == "--waypoints") {
      sampling_flag = f;
      a.spec.waypoints = static_cast<int>(parse_count(f, value(), 1));
    } else if (f == "--min-leg-m") {
      sampling_flag = f;
      a.spec.min_leg_m = parse_positive(f, value());
    } else if (f == "--max-leg-m") {
      sampling_flag = f;
      a.spec.max_leg_m = parse_positive(f, value());
    } else if (f == "--seed") {
      sampling_flag = f;
      a.spec.seed = parse_count(f, value(), 0);
    } else if (f == "--budgets") {
      a.budgets.clear();
      for (const auto& b : split(value())) a.budgets.push_back(parse_count(f, b, 1));
      if (a.budgets.empty()) throw UsageError("--budgets needs at least one number");
    } else if (f == "--planners") {
      a.planners.clear();
      for (const auto& p : split(value())) {
        if (p == "igha" || p == "forward") a.planners.push_back(PlannerKind::kForward);
        else if (p == "bi") a.planners.push_back(PlannerKind::kBidirectional);
        else throw UsageError("--planners takes igha and/or bi, got '" + p + "'");
      }
      if (a.planners.empty()) throw UsageError("--planners needs at least one planner");
    } else if (f == "--bridges") {
      const std::string v = value();
      if (v == "interpolate") a.sim.bridges = BridgePolicy::kInterpolate;
      else if (v == "drivable") a.sim.bridges = BridgePolicy::kDrivable;
      else throw UsageError("--bridges takes interpolate or drivable, got '" + v + "'");
    } else if (f == "--near-meet") {
      const std::string v = value();
      const auto m = parse_near_meet_mode(v);
      if (!m) throw UsageError("--near-meet takes exact or paper, got '" + v + "'");
      a.sim.near_meet = *m;
    } else if (f == "--lcr") {
      a.sim.lcr.clear();
      std::stringstream ss(value());
      for (std::string item; std::getline(ss, item, ',');) a.sim.lcr.push_back(parse_positive("--lcr", item));
      if (a.sim.lcr.size() != 4) throw UsageError("--lcr takes 4 radii: X_M,Y_M,THETA_RAD,V_MPS");
    } else if (f == "--hysteresis") {
      const std::string v = value();
      a.sim.hysteresis = v == "inf" ? -1 : static_cast<int>(parse_count("--hysteresis", v, 0));
    } else if (f == "--window-m") {
      a.sim.window_m = parse_positive(f, value());
    } else if (f == "--max-mission-s") {
      a.sim.max_mission_s = parse_positive(f, value());
    } else if (f == "--out") {
      a.out_dir = value();
    } else if (f == "--domain-id") {
      try {
        a.domain_id = wire::parse_domain_id(value());
      } catch (const std::exception& e) {
        throw UsageError(std::string("--domain-id: ") + e.what());
      }
    } else if (f == "--daemon-running") {
      a.daemon_running = true;
    } else if (f == "--bighad") {
      a.bighad = value();
    } else if (f == "--data-dir") {
      a.data_dir = value();
    } else if (f == "--map") {
      a.map_path = value();
    } else if (f == "--smoke") {
      smoke = true;
    } else if (f == "--require-success") {
      a.require_success = true;
    } else if (f == "--trace") {
      a.trace = true;
    } else {
      throw UsageError("unknown argument '" + f + "'");
    }
  }
  if (!sampling_flag.empty() && !a.sample) throw UsageError(sampling_flag + " draws missions: give --sample too");
  if (a.sample && !a.missions_file.empty()) throw UsageError("--sample and --missions-file exclude each other");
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
  return a;
}

// Named after this process, so that requests reach this daemon and no other on the domain.
std::string own_daemon_name() { return "closed-loop-" + std::to_string(getpid()); }

std::string daemon_config() {
  return "name: \"" + own_daemon_name() + "\" pool: \"default\" slots: 1 queue_bound: 4\n"
         "limits { max_map_cells: 4194304 max_maps: 4 max_path_states: 100000 max_expansions: 1000000 "
         "max_deadline_ms: 60000 max_id_length: 128 }\n"
         "defaults { max_expansions_per_direction: 50000 deadline_ms: 10000 }\n"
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
    return run(parse_args(argc, argv));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "bigha-closed-loop: %s\n%s", e.what(), kUsage);
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bigha-closed-loop: %s\n", e.what());
    return kExitUsage;
  }
}
