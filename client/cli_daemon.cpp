#include "cli_daemon.hpp"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "bigha/client/client.hpp"
#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/render.hpp"
#include "json_text.hpp"
#include "path_json.hpp"
#include "plan_args.hpp"
#include "plan_offline.hpp"

namespace bigha::cli {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitRefused = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNoPath = 3;
constexpr int kExitNoDaemon = 4;

const char* kMapPublishUsage =
    "usage: bigha map publish FILE --id ID [--resolution M_PER_CELL] [--allow-unknown] [--version V]\n"
    "                         [--domain-id N] [--pool POOL] [--timeout S] [--security DIR]\n"
    "Sends a map file (.map, .png, .pgm, .npy, .yaml) to the daemons of a pool and waits until they\n"
    "hold it. Without --version the map gets one above the newest version any daemon reports.\n"
    "--allow-unknown: plans on this map may cross its unknown cells (a map.yaml's pixels between the\n"
    "thresholds); by default they are obstacles.\n"
    "--security DIR: secure mode (DDS Security) with this participant's files (a map publisher's).\n";
const char* kStatusUsage =
    "usage: bigha status [--domain-id N] [--pool POOL] [--timeout S] [--json] [--security DIR]\n"
    "Shows every live daemon of the pool: uptime, requests, maps and versions, expansions/s.\n"
    "--security DIR: secure mode (DDS Security) with this participant's files.\n";

// In secure mode, says on stderr which certificate the client uses.
void announce_secure_mode(const Client& client, const ClientOptions& options) {
  if (client.security_subject().empty()) return;
  std::fprintf(stderr, "bigha: secure mode (DDS Security) as '%s', files in %s\n", client.security_subject().c_str(),
               options.security_dir.c_str());
}


double parse_seconds(const std::string& flag, const std::string& text) {
  double v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || !(v > 0)) {
    throw UsageError(flag + ": '" + text + "' is not a positive number of seconds");
  }
  return v;
}

uint64_t parse_unsigned(const std::string& flag, const std::string& text) {
  uint64_t v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size()) throw UsageError(flag + ": '" + text + "' is not a non-negative integer");
  return v;
}

int domain_from(const std::string& text) {
  const uint64_t v = parse_unsigned("--domain-id", text);
  if (v > 232) throw UsageError("--domain-id must be in 0..232");
  return static_cast<int>(v);
}

// An empty --security would silently mean "plain mode": refused, as bighad and `bigha plan` do.
const std::string& security_folder(const std::string& value) {
  if (value.empty()) throw UsageError("--security needs a folder (the one with cert.pem, key.pem and the CAs)");
  return value;
}

std::string pool_from_env() {
  const char* env = std::getenv("BIGHA_POOL");
  return env != nullptr && *env != '\0' ? env : "default";
}

// ---- bigha plan --daemon -------------------------------------------------------------------------
void print_status(const StatusUpdate& u, bool json) {
  if (json) {
    std::printf("{\"event\":\"status\",\"request_id\":\"%s\",\"daemon\":\"%s\",\"status\":\"%s\",\"error\":\"%s\","
                "\"message\":\"%s\",\"map_version\":%llu",
                json_escape(u.request_id).c_str(), json_escape(u.daemon).c_str(), std::string(to_string(u.status)).c_str(),
                std::string(to_string(u.code)).c_str(), json_escape(u.message).c_str(),
                static_cast<unsigned long long>(u.map_version));
    if (is_terminal(u.status)) {
      std::printf(",\"solutions\":%u,\"best_cost\":%.6f,\"expansions_forward\":%llu,\"expansions_backward\":%llu,"
                  "\"planning_ms\":%.3f,\"total_ms\":%.3f",
                  u.solutions, u.best_cost, static_cast<unsigned long long>(u.expansions_forward),
                  static_cast<unsigned long long>(u.expansions_backward), u.planning_ms, u.total_ms);
    }
    std::printf("}\n");
  } else if (!is_terminal(u.status)) {
    std::printf("request %s %s by %s (map version %llu)\n", u.request_id.c_str(), std::string(to_string(u.status)).c_str(),
                u.daemon.c_str(), static_cast<unsigned long long>(u.map_version));
  } else {
    std::printf("%s", std::string(to_string(u.status)).c_str());
    if (u.code != ErrorCode::kNone) std::printf(" (%s)", std::string(to_string(u.code)).c_str());
    if (u.status != RequestStatus::kRejected && u.status != RequestStatus::kTimedOut) {
      std::printf(": %u solution(s), best cost %.3f, %llu expansions, planning %.1f ms, total %.1f ms, map version %llu",
                  u.solutions, u.best_cost, static_cast<unsigned long long>(u.expansions_forward + u.expansions_backward),
                  u.planning_ms, u.total_ms, static_cast<unsigned long long>(u.map_version));
    }
    if (!u.message.empty()) std::printf("%s%s", u.status == RequestStatus::kRejected ? ": " : "; ", u.message.c_str());
    std::printf("\n");
  }
  std::fflush(stdout);
}

// The map the daemon plans on, when this machine can have it too (for the demo defaults and --png).
MapSnapshotPtr local_copy_of_map(const PlanArgs& a) {
  if (!a.map_path.empty()) {
    GridMap grid = load_map(a.map_path, a.resolution_m);
    grid.allow_unknown = a.allow_unknown;
    return MapSnapshot::build(std::move(grid), a.map_id);
  }
  // The daemon's embedded configuration generates these with seed 7, as `bigha plan` does offline.
  if (a.map_id == "city") return MapSnapshot::build(generate_city_map(7), a.map_id);
  if (a.map_id == "terrain") return MapSnapshot::build(generate_terrain_map(7), a.map_id);
  return nullptr;
}

int run_plan(const std::vector<std::string>& words) {
  PlanArgs a = parse_plan_args(words);
  if (a.map_id.empty()) throw UsageError("plan --daemon needs --map-id ID (a map the daemon holds, e.g. city)");
  // Checked before planning, not after: the picture needs a local copy of the map.
  if (!a.png_path.empty() && a.map_path.empty() && a.map_id != "city" && a.map_id != "terrain") {
    throw UsageError("--png needs the map on this machine: add --map FILE (the file the daemon holds as '" + a.map_id + "')");
  }
  if (!a.have_start || !a.have_goal) {
    DemoProblem demo;
    if (a.map_id == "city") {
      demo = city_demo_problem(7);
    } else if (a.map_id == "terrain") {
      demo = terrain_demo_problem();
      if (a.problem.model == "kinematic_car") demo.start.resize(3), demo.goal.resize(3);
    } else {
      throw UsageError("--start and --goal are required for map '" + a.map_id + "' (only city and terrain have demo problems)");
    }
    auto fit = [&](std::vector<double> s) {
      s.resize(static_cast<std::size_t>(model_state_dim(a.problem.model)), 0.0);
      return s;
    };
    if (!a.have_start) a.problem.start = fit(demo.start);
    if (!a.have_goal) a.problem.goal = fit(demo.goal);
  }
  ClientOptions options;
  options.domain_id = a.domain_id;
  options.pool = pool_from_env();
  options.discovery_timeout_s = a.timeout_s;
  options.answer_timeout_s = a.timeout_s;
  options.security_dir = a.security_dir;
  Client client(options);
  announce_secure_mode(client, options);

  PlanRequest request;
  request.map_id = a.map_id;
  request.problem = a.problem;
  request.options = a.options;
  const std::string model = a.problem.model;
  const bool json = a.json;
  PlanHandle handle;
  try {
    handle = client.plan(
        request, [&](const Solution& s) { print_solution(as_plan_event(s), model, json); },
        [&](const StatusUpdate& u) {
          if (!is_terminal(u.status)) print_status(u, json);
        });
  } catch (const ClientError& e) {
    std::fprintf(stderr, "bigha: %s\n", e.what());
    return kExitNoDaemon;
  }
  const PlanOutcome& outcome = handle.wait();
  print_status(outcome.final_status, json);
  if (!a.path_out.empty()) {
    if (auto best = outcome.best()) {
      write_path_json(a.path_out, model, as_plan_event(*best));
      if (!json) std::printf("wrote %s\n", a.path_out.c_str());
    } else {
      std::fprintf(stderr, "bigha: --path-out %s: no path to write\n", a.path_out.c_str());
    }
  }

  if (!a.png_path.empty()) {
    MapSnapshotPtr map = local_copy_of_map(a);
    if (!map) {
      std::fprintf(stderr, "bigha: --png needs the map on this machine: add --map FILE (the file the daemon holds as '%s')\n",
                   a.map_id.c_str());
    } else {
      PlanResult r;
      r.status = outcome.final_status.status == RequestStatus::kSucceeded ? PlanStatus::kSolved : PlanStatus::kNoPathInBudget;
      if (auto best = outcome.best()) r.best = as_plan_event(*best);
      r.solutions = static_cast<uint32_t>(outcome.solutions.size());
      r.expansions_forward = outcome.final_status.expansions_forward;
      r.expansions_backward = outcome.final_status.expansions_backward;
      r.elapsed_ms = outcome.final_status.planning_ms;
      write_plan_png(a.png_path, *map, a.problem, r, model + " on '" + a.map_id + "' via " + outcome.final_status.daemon);
      if (!json) std::printf("wrote %s\n", a.png_path.c_str());
    }
  }
  switch (outcome.final_status.status) {
    case RequestStatus::kSucceeded: return kExitOk;
    case RequestStatus::kTimedOut: return kExitNoDaemon;
    default: return outcome.final_status.code == ErrorCode::kNoPathInBudget ? kExitNoPath : kExitRefused;
  }
}

// ---- bigha map publish ---------------------------------------------------------------------------
int run_map_publish(const std::vector<std::string>& words) {
  std::string file, id, pool = pool_from_env(), security_dir;
  double resolution_m = 0.1, timeout_s = 10.0;
  bool allow_unknown = false;
  uint64_t version = 0;
  int domain_id = -1;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= words.size()) throw UsageError(w + " needs a value\n" + kMapPublishUsage);
      return words[++i];
    };
    if (w == "--id") id = value();
    else if (w == "--resolution") resolution_m = parse_seconds("--resolution", value());
    else if (w == "--version") version = parse_unsigned("--version", value());
    else if (w == "--allow-unknown") allow_unknown = true;
    else if (w == "--domain-id") domain_id = domain_from(value());
    else if (w == "--pool") pool = value();
    else if (w == "--timeout") timeout_s = parse_seconds("--timeout", value());
    else if (w == "--security") security_dir = security_folder(value());
    else if (w == "--help" || w == "-h") throw UsageError(kMapPublishUsage);
    else if (!w.empty() && w[0] == '-') throw UsageError("unknown option '" + w + "'\n" + kMapPublishUsage);
    else if (file.empty()) file = w;
    else throw UsageError("only one FILE, got '" + file + "' and '" + w + "'");
  }
  if (file.empty() || id.empty()) throw UsageError(std::string("map publish needs FILE and --id ID\n") + kMapPublishUsage);
  GridMap grid;
  try {
    grid = load_map(file, resolution_m);
    grid.allow_unknown = allow_unknown;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bigha: %s\n", e.what());
    return kExitRefused;
  }
  ClientOptions options;
  options.domain_id = domain_id;
  options.pool = pool;
  options.discovery_timeout_s = timeout_s;
  options.security_dir = security_dir;
  try {
    Client client(options);
  announce_secure_mode(client, options);
    const auto t0 = std::chrono::steady_clock::now();
    version = client.publish_map(id, grid, version);
    std::string rejection;
    const bool applied = client.wait_for_map_version(id, version, timeout_s, &rejection);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!applied && !rejection.empty()) {
      std::fprintf(stderr, "bigha: map '%s' version %llu was refused by %s\n", id.c_str(),
                   static_cast<unsigned long long>(version), rejection.c_str());
      return kExitRefused;
    }
    if (!applied) {
      std::fprintf(stderr, "bigha: map '%s' version %llu was delivered but no daemon reported it within %.1f s; see the daemon's log\n",
                   id.c_str(), static_cast<unsigned long long>(version), timeout_s);
      return kExitRefused;
    }
    std::printf("map '%s' version %llu published (%d x %d cells, %.3f m/cell%s) and applied in %.1f ms\n", id.c_str(),
                static_cast<unsigned long long>(version), grid.width, grid.height, grid.resolution_m,
                grid.has_elevation() ? ", with elevation" : "", ms);
  } catch (const ClientError& e) {
    std::fprintf(stderr, "bigha: %s\n", e.what());
    return kExitNoDaemon;
  }
  return kExitOk;
}

// ---- bigha status --------------------------------------------------------------------------------
int run_status(const std::vector<std::string>& words) {
  ClientOptions options;
  options.pool = pool_from_env();
  double timeout_s = 5.0;
  bool json = false;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= words.size()) throw UsageError(w + " needs a value\n" + kStatusUsage);
      return words[++i];
    };
    if (w == "--domain-id") options.domain_id = domain_from(value());
    else if (w == "--pool") options.pool = value();
    else if (w == "--timeout") timeout_s = parse_seconds("--timeout", value());
    else if (w == "--json") json = true;
    else if (w == "--security") options.security_dir = security_folder(value());
    else if (w == "--help" || w == "-h") throw UsageError(kStatusUsage);
    else throw UsageError("unknown option '" + w + "'\n" + kStatusUsage);
  }
  Client client(options);
  announce_secure_mode(client, options);
  auto daemons = client.daemons(timeout_s);
  if (daemons.empty()) {
    std::fprintf(stderr, "bigha: no bighad answered on DDS domain %d, pool '%s' within %.1f s\n", client.domain_id(),
                 options.pool.c_str(), timeout_s);
    return kExitNoDaemon;
  }
  auto mb = [](uint64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); };
  for (const auto& d : daemons) {
    if (json) {
      std::printf("{\"daemon\":\"%s\",\"pool\":\"%s\",\"uptime_s\":%.1f,\"slots\":%u,\"active\":%u,\"queued\":%u,"
                  "\"requests_total\":%llu,\"expansions_per_s\":%.1f,\"memory_budget_mb\":%.1f,\"memory_charged_mb\":%.1f,"
                  "\"maps_charged_mb\":%.1f,\"samples_refused\":%llu,\"maps\":[",
                  json_escape(d.name).c_str(), json_escape(d.pool).c_str(), d.uptime_s, d.slots, d.active_requests,
                  d.queued_requests, static_cast<unsigned long long>(d.requests_total), d.expansions_per_s,
                  mb(d.memory_budget_bytes), mb(d.memory_charged_bytes), mb(d.maps_charged_bytes),
                  static_cast<unsigned long long>(d.samples_refused));
      for (std::size_t i = 0; i < d.maps.size(); ++i) {
        std::printf("%s{\"id\":\"%s\",\"epoch\":%u,\"version\":%llu,\"width\":%u,\"height\":%u,\"owner\":\"%s\"}",
                    i ? "," : "", json_escape(d.maps[i].id).c_str(), d.maps[i].epoch,
                    static_cast<unsigned long long>(d.maps[i].version), d.maps[i].width, d.maps[i].height,
                    json_escape(d.maps[i].owner).c_str());
      }
      std::printf("]}\n");
    } else {
      std::printf("%s (pool %s): up %.0f s, %u/%u slots busy, %u queued, %llu requests, %.0f expansions/s\n",
                  d.name.c_str(), d.pool.c_str(), d.uptime_s, d.active_requests, d.slots, d.queued_requests,
                  static_cast<unsigned long long>(d.requests_total), d.expansions_per_s);
      std::printf("  memory %.0f of %.0f MB charged (maps %.0f MB); %llu samples refused, %llu solutions dropped\n",
                  mb(d.memory_charged_bytes), mb(d.memory_budget_bytes), mb(d.maps_charged_bytes),
                  static_cast<unsigned long long>(d.samples_refused), static_cast<unsigned long long>(d.solutions_dropped));
      for (const auto& m : d.maps) {
        std::printf("  map %-16s epoch %u version %-6llu %u x %u cells, owner %s\n", m.id.c_str(), m.epoch,
                    static_cast<unsigned long long>(m.version), m.width, m.height, m.owner.c_str());
      }
    }
  }
  return kExitOk;
}

}  // namespace

int run_daemon_subcommand(const std::vector<std::string>& args) {
  try {
    if (args.empty()) throw UsageError("expected plan, map publish or status");
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "plan") return run_plan(rest);
    if (args[0] == "status") return run_status(rest);
    if (args[0] == "map") {
      if (rest.empty() || rest[0] != "publish") throw UsageError(std::string("map takes the subcommand publish\n") + kMapPublishUsage);
      return run_map_publish({rest.begin() + 1, rest.end()});
    }
    throw UsageError("unknown command '" + args[0] + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "bigha: %s\n", e.what());
    return kExitUsage;
  } catch (const ClientError& e) {
    std::fprintf(stderr, "bigha: %s\n", e.what());
    return kExitNoDaemon;
  }
}

}  // namespace bigha::cli
