#include "cli_daemon.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "bigha/client/client.hpp"
#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/render.hpp"
#include "bigha/cli_support/app.hpp"
#include "events.hpp"
#include "path_json.hpp"
#include "plan_args.hpp"
#include "plan_offline.hpp"

namespace bigha::cli {
namespace {

// In secure mode, says on stderr which certificate the client uses.
void announce_secure_mode(const Client& client, const ClientOptions& options) {
  if (client.security_subject().empty()) return;
  std::fprintf(stderr, "bigha: secure mode (DDS Security) as '%s', files in %s\n", client.security_subject().c_str(),
               options.security_dir.c_str());
}


std::string pool_from_env() {
  const char* env = std::getenv("BIGHA_POOL");
  return env != nullptr && *env != '\0' ? env : "default";
}

// ---- bigha plan --daemon -------------------------------------------------------------------------
// Search-tree vertices `--png` asks the daemon for; it caps them at its limits.max_debug_tree_vertices
// (the embedded configuration's 2000; the wire's bound is 20000).
constexpr uint32_t kDaemonPngTreeVertices = 20000;
// The outcome word of a terminal status, in the vocabulary of offline "done" events.
std::string request_outcome(const StatusUpdate& u) {
  switch (u.status) {
    case RequestStatus::kSucceeded: return std::string(to_string(PlanStatus::kSolved));
    case RequestStatus::kCanceled: return std::string(to_string(PlanStatus::kStopped));
    case RequestStatus::kRejected: return "rejected";
    case RequestStatus::kTimedOut: return "timed_out";
    default: return u.code == ErrorCode::kNoPathInBudget ? std::string(to_string(PlanStatus::kNoPathInBudget)) : "aborted";
  }
}

Json status_event(const StatusUpdate& u) {
  Json j;
  if (!is_terminal(u.status)) {
    j["event"] = "status";
    j["status"] = to_string(u.status);
  } else {
    j["event"] = "done";
    j["status"] = request_outcome(u);
    j["solutions"] = u.solutions;
    j["best_cost"] = u.solutions > 0 ? Json(u.best_cost) : Json(nullptr);
    j["expansions"] = u.expansions_forward + u.expansions_backward;
    j["expansions_forward"] = u.expansions_forward;
    j["expansions_backward"] = u.expansions_backward;
    j["elapsed_ms"] = u.planning_ms;
    j["message"] = u.message;
    j["error"] = to_string(u.code);
    j["request_status"] = to_string(u.status);
    j["total_ms"] = u.total_ms;
  }
  j["request_id"] = u.request_id;
  j["daemon"] = u.daemon;
  j["map_version"] = u.map_version;
  return j;
}

void print_status(const StatusUpdate& u, bool json) {
  if (json) {
    emit(status_event(u));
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

// The daemon's partial path (as_partial_path: the wire does not carry braking_states or the
// heuristic values, so they are left out of the JSON event).
void print_daemon_partial(const Solution& s, const std::string& model, bool json, bool with_path) {
  if (!json) {
    std::printf("partial path (not a solution: it does not reach the goal region): cost %.3f %s, %zu states, ending at rest\n",
                s.cost, cost_unit(model), s.path.size());
    std::fflush(stdout);
    return;
  }
  Json j = partial_event(as_partial_path(s), model, with_path);
  for (const char* key : {"braking_states", "heuristic_to_goal", "heuristic_start", "depth_forward", "candidates_tried"}) {
    j.erase(key);  // offline only: the wire's solution does not carry them
  }
  j["path_states_planned"] = s.path_states_planned;
  j["request_id"] = s.request_id;
  j["daemon"] = s.daemon;
  j["map_version"] = s.map_version;
  emit(j);
}

void print_daemon_solution(const Solution& s, const std::string& model, bool json, bool with_path) {
  if (!json) {
    print_solution(as_plan_event(s), model, false);
    return;
  }
  Json j = solution_event(as_plan_event(s), model, with_path);
  // The wire's solution does not carry these (yet): leave them out rather than print zeros.
  for (const char* key : {"depth", "depth_forward", "depth_backward", "depth_connection", "vertices_forward",
                          "vertices_backward", "join_attempts", "join_successes"}) {
    j.erase(key);
  }
  j["path_states_planned"] = s.path_states_planned;
  j["request_id"] = s.request_id;
  j["daemon"] = s.daemon;
  j["map_version"] = s.map_version;
  emit(j);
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

// ---- bigha map publish ---------------------------------------------------------------------------
int run_map_publish(const MapPublishArgs& args) {
  const std::string& file = args.file;
  const std::string& id = args.id;
  const double timeout_s = args.timeout_s;
  const bool json = args.json;
  uint64_t version = args.version;
  GridMap grid;
  try {
    grid = load_map(file, args.resolution_m);
    grid.allow_unknown = args.allow_unknown;
  } catch (const std::exception& e) {
    return fail(json, kExitInput, e.what());
  }
  ClientOptions options;
  options.domain_id = args.domain_id;
  options.pool = args.pool;
  options.discovery_timeout_s = timeout_s;
  options.security_dir = args.security_dir;
  try {
    Client client(options);
    announce_secure_mode(client, options);
    const auto t0 = std::chrono::steady_clock::now();
    version = client.publish_map(id, grid, version);
    std::string rejection;
    const bool applied = client.wait_for_map_version(id, version, timeout_s, &rejection);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!applied && !rejection.empty()) {
      return fail(json, kExitInput, "map '" + id + "' version " + std::to_string(version) + " was refused by " + rejection);
    }
    if (!applied) {
      return fail(json, kExitInput, "map '" + id + "' version " + std::to_string(version) +
                                        " was delivered but no daemon reported it within " + std::to_string(timeout_s) +
                                        " s; see the daemon's log");
    }
    std::printf("map '%s' version %llu published (%d x %d cells, %.3f m/cell%s) and applied in %.1f ms\n", id.c_str(),
                static_cast<unsigned long long>(version), grid.width, grid.height, grid.resolution_m,
                grid.has_elevation() ? ", with elevation" : "", ms);
  } catch (const ClientError& e) {
    return fail(json, kExitNoDaemon, e.what());
  }
  return kExitOk;
}

int run_status(const StatusArgs& args) {
  ClientOptions options;
  options.pool = args.pool;
  options.domain_id = args.domain_id;
  options.security_dir = args.security_dir;
  const double timeout_s = args.timeout_s;
  const bool json = args.json;
  Client client(options);
  announce_secure_mode(client, options);
  auto daemons = client.daemons(timeout_s);
  if (daemons.empty()) {
    return fail(json, kExitNoDaemon, "no bighad answered on DDS domain " + std::to_string(client.domain_id()) + ", pool '" +
                                         options.pool + "' within " + std::to_string(timeout_s) + " s");
  }
  auto mb = [](uint64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); };
  for (const auto& d : daemons) {
    if (json) {
      Json j;
      j["event"] = "daemon";
      j["daemon"] = d.name;
      j["pool"] = d.pool;
      j["uptime_s"] = d.uptime_s;
      j["slots"] = d.slots;
      j["active"] = d.active_requests;
      j["queued"] = d.queued_requests;
      j["requests_total"] = d.requests_total;
      j["expansions_per_s"] = d.expansions_per_s;
      j["memory_budget_mb"] = mb(d.memory_budget_bytes);
      j["memory_charged_mb"] = mb(d.memory_charged_bytes);
      j["maps_charged_mb"] = mb(d.maps_charged_bytes);
      j["samples_refused"] = d.samples_refused;
      j["maps"] = Json::array();
      for (const auto& m : d.maps) {
        j["maps"].push_back({{"id", m.id}, {"epoch", m.epoch}, {"version", m.version}, {"width", m.width},
                             {"height", m.height}, {"owner", m.owner}});
      }
      j["vehicles"] = Json::array();
      for (const auto& v : d.vehicles) {
        Json radius = std::isfinite(v.min_turning_radius_m) ? Json(v.min_turning_radius_m) : Json(nullptr);
        Json footprint = {{"length_m", v.footprint.length_m}, {"width_m", v.footprint.width_m}};
        if (v.footprint.is_polygon()) footprint["polygon_m"] = v.footprint.polygon_m;
        j["vehicles"].push_back({{"name", v.name}, {"model", v.model}, {"footprint", footprint},
                                 {"min_turning_radius_m", radius}, {"max_speed_mps", v.max_speed_mps}});
      }
      emit(j);
    } else {
      std::printf("%s (pool %s): up %.0f s, %u/%u slots busy, %u queued, %llu requests, %.0f expansions/s\n",
                  d.name.c_str(), d.pool.c_str(), d.uptime_s, d.active_requests, d.slots, d.queued_requests,
                  static_cast<unsigned long long>(d.requests_total), d.expansions_per_s);
      std::printf("  memory %.0f of %.0f MB charged (maps %.0f MB); %llu samples refused, %llu solutions dropped\n",
                  mb(d.memory_charged_bytes), mb(d.memory_budget_bytes), mb(d.maps_charged_bytes),
                  static_cast<unsigned long long>(d.samples_refused), static_cast<unsigned long long>(d.solutions_dropped));
      for (const auto& m : d.maps) {
        std::printf("  map %-16s epoch %u version %-6llu %u x %u cells, owner %s\n", m.id.c_str(), m.epoch,
                    static_cast<unsigned long long>(m.version), m.width, m.height,
                    m.owner.empty() ? "none (its publisher left; the next publisher may claim it)" : m.owner.c_str());
      }
      for (const auto& v : d.vehicles) {
        const std::string turns = v.min_turning_radius_m == 0 ? std::string("turns on the spot")
                                  : std::isfinite(v.min_turning_radius_m)
                                      ? "turning radius " + std::to_string(v.min_turning_radius_m).substr(0, 5) + " m"
                                      : std::string("drives only straight");
        const std::string outline = v.footprint.is_polygon() ? std::to_string(v.footprint.polygon_m.size()) + "-gon in " : "";
        std::printf("  vehicle %-20s %s, footprint %s%.2f x %.2f m, %s, up to %.1f m/s\n", v.name.c_str(), v.model.c_str(),
                    outline.c_str(), v.footprint.length_m, v.footprint.width_m, turns.c_str(), v.max_speed_mps);
      }
    }
  }
  return kExitOk;
}

// --vehicle-name: the profile as a live daemon of the pool lists it (its model and footprint, for the
// demo problem's state size and the picture). Not listed: nullopt, and the daemon answers
// UNKNOWN_VEHICLE naming the profiles it holds.
std::optional<DaemonInfo::Vehicle> listed_vehicle(const Client& client, const std::string& name, double timeout_s) {
  for (const DaemonInfo& d : client.daemons(timeout_s)) {
    for (const auto& v : d.vehicles) {
      if (v.name == name) return v;
    }
  }
  return std::nullopt;
}

Json validity_event(const PathValidity& v) {
  Json j = {{"event", "validity"}, {"request_id", v.request_id}, {"daemon", v.daemon}, {"map_version", v.map_version},
            {"valid", v.valid}, {"sequence", v.sequence}, {"check_ms", v.check_ms}};
  j["first_invalid_index"] = v.valid ? Json(nullptr) : Json(v.first_invalid_index);
  j["reason"] = v.reason;
  return j;
}

void print_validity(const PathValidity& v, bool json) {
  if (json) {
    emit(validity_event(v));
  } else if (v.valid) {
    std::printf("path of request %s (solution %u) valid on map version %llu (checked %.2f ms after it was applied)\n",
                v.request_id.c_str(), v.sequence, static_cast<unsigned long long>(v.map_version), v.check_ms);
  } else {
    std::printf("path of request %s (solution %u) INVALID on map version %llu from state %d: %s (checked %.2f ms after it was applied)\n",
                v.request_id.c_str(), v.sequence, static_cast<unsigned long long>(v.map_version), v.first_invalid_index,
                v.reason.c_str(), v.check_ms);
  }
  std::fflush(stdout);
}

std::atomic<bool> interrupted{false};

// --watch: after SUCCEEDED the watch goes on (the vehicle drives the path): print every validity (also
// those of map versions applied while it planned) until Ctrl-C, then end the watch.
void watch_until_interrupted(Client& client, const PlanHandle& handle, bool json) {
  auto on_signal = [](int) { interrupted.store(true); };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::size_t seen = 0;
  while (!interrupted.load()) {
    const std::size_t now = handle.wait_validities(seen, std::chrono::milliseconds(200));
    if (now <= seen) continue;
    const auto all = handle.validities();
    // The handle keeps the last 1,024: print what came since `seen`.
    for (std::size_t i = all.size() - std::min(all.size(), now - seen); i < all.size(); ++i) print_validity(all[i], json);
    seen = now;
  }
  try {
    client.cancel(handle.request_id());
  } catch (const ClientError&) {
  }
}

}  // namespace

int run_daemon_plan(PlanArgs a) {
  const bool json = a.json;
  if (a.map_id.empty()) throw UsageError("--map-id: plan --daemon needs --map-id ID (a map the daemon holds, e.g. city)");
  // Checked before planning, not after: the picture needs a local copy of the map.
  if (!a.png_path.empty() && a.map_path.empty() && a.map_id != "city" && a.map_id != "terrain") {
    throw UsageError("--png: needs the map on this machine: add --map FILE (the file the daemon holds as '" + a.map_id + "')");
  }
  ClientOptions options;
  options.domain_id = a.domain_id;
  options.pool = pool_from_env();
  options.discovery_timeout_s = a.timeout_s;
  options.answer_timeout_s = a.timeout_s;
  options.security_dir = a.security_dir;
  std::optional<Client> client;
  try {
    client.emplace(options);
    announce_secure_mode(*client, options);
  } catch (const ClientError& e) {
    return fail(json, kExitNoDaemon, e.what());
  }
  if (!a.vehicle_name.empty()) {
    if (const auto v = listed_vehicle(*client, a.vehicle_name, a.timeout_s)) {
      if (!a.model_given) a.problem.model = v->model;  // else the daemon checks that they agree
      if (!a.footprint_given) a.problem.footprint = v->footprint;
    }
  }
  if (!a.have_start || !a.have_goal) {
    DemoProblem demo;
    if (a.map_id == "city") {
      demo = city_demo_problem(7);
    } else if (a.map_id == "terrain") {
      demo = terrain_demo_problem();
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
  PlanRequest request;
  request.map_id = a.map_id;
  request.problem = a.problem;
  request.options = a.options;
  request.vehicle = a.vehicle_name;
  request.override_footprint = a.footprint_given;
  request.watch = a.watch;
  // --png draws both search trees, as offline: a sample of them arrives with the final status.
  if (!a.png_path.empty()) request.debug_tree_max_vertices = kDaemonPngTreeVertices;
  const std::string model = a.problem.model;
  const bool with_path = a.json_path;
  PlanHandle handle;
  try {
    handle = client->plan(
        request, [&](const Solution& s) { print_daemon_solution(s, model, json, with_path); },
        [&](const StatusUpdate& u) {
          if (!is_terminal(u.status)) print_status(u, json);
        });
  } catch (const ClientError& e) {
    return fail(json, kExitNoDaemon, e.what());
  }
  const PlanOutcome& outcome = handle.wait();
  if (outcome.partial) print_daemon_partial(*outcome.partial, model, json, with_path);
  print_status(outcome.final_status, json);
  if (!a.path_out.empty()) {
    if (auto best = outcome.best()) {
      write_path_json(a.path_out, model, as_plan_event(*best));
      if (!json) std::printf("wrote %s\n", a.path_out.c_str());
    } else if (outcome.partial) {  // marked partial: it does not reach the goal
      write_path_json(a.path_out, model, as_partial_path(*outcome.partial));
      if (!json) std::printf("wrote %s (the partial path)\n", a.path_out.c_str());
    } else {
      fail(json, kExitNoPath, "--path-out " + a.path_out + ": no path to write");
    }
  }

  if (!a.png_path.empty()) {
    MapSnapshotPtr map = local_copy_of_map(a);
    PlanResult r;
    r.status = outcome.final_status.status == RequestStatus::kSucceeded ? PlanStatus::kSolved : PlanStatus::kNoPathInBudget;
    if (auto best = outcome.best()) r.best = as_plan_event(*best);
    if (outcome.partial) r.partial = as_partial_path(*outcome.partial);
    r.solutions = outcome.final_status.solutions;  // found by the daemon, as offline; the title says how many arrived
    r.expansions_forward = outcome.final_status.expansions_forward;
    r.expansions_backward = outcome.final_status.expansions_backward;
    r.elapsed_ms = outcome.final_status.planning_ms;
    r.tree = outcome.final_status.tree;
    write_plan_png(a.png_path, *map, a.problem, r,
                   model + " on '" + a.map_id + "' via " + outcome.final_status.daemon + " (" +
                       std::to_string(outcome.solutions.size()) + " of its solutions received)");
    if (!json) std::printf("wrote %s\n", a.png_path.c_str());
  }
  if (a.watch && outcome.final_status.status == RequestStatus::kSucceeded) watch_until_interrupted(*client, handle, json);
  switch (outcome.final_status.status) {
    case RequestStatus::kSucceeded: return kExitOk;
    case RequestStatus::kTimedOut: return kExitNoDaemon;
    default: return outcome.final_status.code == ErrorCode::kNoPathInBudget ? kExitNoPath : kExitInput;
  }
}

void add_daemon_commands(CLI::App& app, DaemonCommands& c) {
  namespace cs = bigha::cli_support;
  c.publish.pool = c.status_args.pool = pool_from_env();
  c.map = app.add_subcommand("map", "maps of the daemons: bigha map publish --help");
  c.map->require_subcommand(1);
  c.map->footer(kExitStatusHelp);
  CLI::App* pub = c.map_publish = c.map->add_subcommand("publish", "send a map file to the daemons of a pool and wait until they hold it");
  pub->footer(std::string("Without --version the map gets one above the newest version any daemon reports.\n"
                          "--allow-unknown: plans on this map may cross its unknown cells (a map.yaml's pixels\n"
                          "between the thresholds); by default they are obstacles.\n") + kExitStatusHelp);
  pub->add_option("FILE", c.publish.file, "map file: .map, .png, .pgm, .npy, map.yaml")->required();
  pub->add_option("--id", c.publish.id, "the map's id on the daemons")->required();
  pub->add_option("--resolution", c.publish.resolution_m, "metres per cell, for formats that carry none")
      ->check(cs::positive("metres per cell"))->capture_default_str();
  pub->add_flag("--allow-unknown", c.publish.allow_unknown, "plans may cross the map's unknown cells");
  pub->add_option("--version", c.publish.version, "the map version (default: above the newest any daemon holds)")
      ->check(cs::count("(version)"));
  pub->add_option("--domain-id", c.publish.domain_id, "DDS domain (default $BIGHA_DOMAIN_ID, else 0)")->check(cs::domain_id());
  pub->add_option("--pool", c.publish.pool, "daemon pool (default $BIGHA_POOL, else default)");
  pub->add_option("--timeout", c.publish.timeout_s, "seconds to wait for the daemons")->check(cs::positive("seconds"))
      ->capture_default_str();
  pub->add_option("--security", c.publish.security_dir, "secure mode (DDS Security) with a map publisher's files")
      ->check(cs::non_empty("a folder (the one with cert.pem, key.pem and the CAs)"));
  pub->add_flag("--json", c.publish.json, "errors as JSON events on stdout");

  CLI::App* st = c.status = app.add_subcommand("status", "show every live daemon of the pool: uptime, requests, maps");
  st->footer(kExitStatusHelp);
  st->add_option("--domain-id", c.status_args.domain_id, "DDS domain (default $BIGHA_DOMAIN_ID, else 0)")->check(cs::domain_id());
  st->add_option("--pool", c.status_args.pool, "daemon pool (default $BIGHA_POOL, else default)");
  st->add_option("--timeout", c.status_args.timeout_s, "seconds to wait for answers")->check(cs::positive("seconds"))
      ->capture_default_str();
  st->add_flag("--json", c.status_args.json, "one JSON event per daemon (docs/EVENTS.md)");
  st->add_option("--security", c.status_args.security_dir, "secure mode (DDS Security) with this participant's files")
      ->check(cs::non_empty("a folder (the one with cert.pem, key.pem and the CAs)"));
}

bool daemon_command_json(const DaemonCommands& c) {
  return (c.status != nullptr && c.status->parsed() && c.status_args.json) ||
         (c.map_publish != nullptr && c.map_publish->parsed() && c.publish.json);
}

int run_daemon_command(const DaemonCommands& c) {
  try {
    if (c.map_publish->parsed()) return run_map_publish(c.publish);
    return run_status(c.status_args);
  } catch (const ClientError& e) {
    return fail(daemon_command_json(c), kExitNoDaemon, e.what());
  }
}

}  // namespace bigha::cli
