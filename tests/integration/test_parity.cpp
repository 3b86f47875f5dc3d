// Offline/daemon parity (issue 14): the same problem planned in-process by the core's plan() and
// through a real bighad (loopback, this test's own DDS domain) gives the same result for every
// option combination `bigha plan` offers, in the lockstep schedule (deterministic): the product of
// planner x variant x near-meet, then each numeric option changed alone, for the kinematic car on
// the generated city and the kinodynamic car on the generated terrain. Compared exactly: status
// (and error code), best cost, expansions per direction, solutions, states of the best path.
// Prints the parity table (combination, offline cost, daemon cost, equal?).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/vehicle_profile.hpp"
#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;

namespace {

constexpr uint64_t kBudget = 1500;       // expansions per direction of every combination
constexpr uint64_t kDaemonLimit = 3000;  // the daemon's limits.max_expansions: what a budget of 0 means there

std::string parity_config(uint64_t max_expansions = kDaemonLimit) {
  std::ostringstream c;
  c << "name: \"parity\"\npool: \"default\"\nslots: 1\nqueue_bound: 4\n"
    << "limits { max_map_cells: 4194304 max_maps: 4 max_path_states: 100000 max_expansions: " << max_expansions
    << " max_deadline_ms: 60000 max_id_length: 64 max_requests_per_s_per_client: 1000"
    << " max_request_burst_per_client: 100 }\n"
    << "builtin_maps { id: \"city\" generated: \"city\" resolution_m: 0.1 seed: 7 }\n"
    << "builtin_maps { id: \"terrain\" generated: \"terrain\" resolution_m: 0.1 seed: 7 }\n"
    << "status_period_s: 0.5\nlog_level: \"info\"\n";
  for (const char* v : {"kinematic_car", "kinodynamic_car", "hovercraft", "long_wheelbase_car", "tapered_nose_car"}) {
    c << "vehicles { builtin: \"" << v << "\" }\n";
  }
  return c.str();
}

struct Combination {
  std::string name;
  PlanProblem problem;
  PlanOptions options;  // as sent to the daemon
  PlanOptions offline;  // as planned offline: the same, with a budget of 0 replaced by the daemon's limit
};

struct Scenario {
  std::string map_id;
  MapSnapshotPtr map;
  PlanProblem problem;
  std::vector<double> lcr;  // a non-default LCR for the model
};

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& ch : out) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return out;
}

// The daemon's terminal status for an offline result, as words: "SUCCEEDED", "ABORTED NO_PATH_IN_BUDGET",
// "REJECTED INVALID_OPTION" (the core's code by name: the service maps them one to one).
std::string expected_status(const PlanResult& r) {
  switch (r.status) {
    case PlanStatus::kSolved: return "SUCCEEDED";
    case PlanStatus::kInvalidInput: return "REJECTED " + upper(to_string(r.error));
    case PlanStatus::kStopped: return "CANCELED";
    default: return "ABORTED NO_PATH_IN_BUDGET";
  }
}

std::string daemon_status(const StatusUpdate& u) {
  std::string s = upper(to_string(u.status));
  if (u.code != ErrorCode::kNone) {
    s += ' ';
    s += to_string(u.code);
  }
  return s;
}

std::vector<Combination> combinations(const Scenario& s) {
  PlanOptions base;
  base.schedule = Schedule::kLockstep;
  base.max_expansions_per_direction = kBudget;
  std::vector<Combination> out;
  auto add = [&](const std::string& name, const std::function<void(PlanProblem&, PlanOptions&)>& change) {
    Combination c{s.map_id + " " + name, s.problem, base, base};
    change(c.problem, c.options);
    c.offline = c.options;
    if (c.offline.max_expansions_per_direction == 0) c.offline.max_expansions_per_direction = kDaemonLimit;
    if (c.offline.max_expansions_total == 0) c.offline.max_expansions_total = kDaemonLimit;
    out.push_back(std::move(c));
  };
  const std::pair<const char*, PlannerKind> planners[] = {
      {"forward", PlannerKind::kForward}, {"backward", PlannerKind::kBackward}, {"bi", PlannerKind::kBidirectional}};
  const std::pair<const char*, SearchVariant> variants[] = {
      {"igha", SearchVariant::kIgha}, {"hastar", SearchVariant::kHybridAStar}, {"hastar-m", SearchVariant::kRestartPerLevel}};
  const std::pair<const char*, NearMeetMode> meets[] = {{"exact", NearMeetMode::kExact}, {"paper", NearMeetMode::kPaper}};
  for (const auto& [pn, planner] : planners)
    for (const auto& [vn, variant] : variants)
      for (const auto& [mn, meet] : meets)
        add(std::string(pn) + "/" + vn + "/" + mn, [&](PlanProblem&, PlanOptions& o) {
          o.planner = planner;
          o.variant = variant;
          o.near_meet = meet;
        });
  // Each numeric option alone, on Bi-IGHA* exact (or the one-direction variant it belongs to).
  add("levels 3", [](PlanProblem&, PlanOptions& o) { o.num_levels = 3; });
  add("levels 17 (refused)", [](PlanProblem&, PlanOptions& o) { o.num_levels = 17; });
  add("hysteresis 0", [](PlanProblem&, PlanOptions& o) { o.hysteresis = 0; });
  add("hysteresis 40", [](PlanProblem&, PlanOptions& o) { o.hysteresis = 40; });
  add("lcr", [&](PlanProblem&, PlanOptions& o) { o.lcr = s.lcr; });
  add("goal_samples 3", [](PlanProblem&, PlanOptions& o) { o.goal_samples = 3; });
  add("goal_samples 3 seed 9", [](PlanProblem&, PlanOptions& o) { o.goal_samples = 3, o.seed = 9; });
  // The daemon's bounds come from its cache (built by the first, reused by the second): the same plan.
  add("heuristic obstacle", [](PlanProblem&, PlanOptions& o) { o.heuristic = HeuristicKind::kObstacle; });
  add("heuristic obstacle again (cached)", [](PlanProblem&, PlanOptions& o) { o.heuristic = HeuristicKind::kObstacle; });
  add("forward heuristic obstacle", [](PlanProblem&, PlanOptions& o) {
    o.planner = PlannerKind::kForward, o.heuristic = HeuristicKind::kObstacle;
  });
  add("forward hastar fixed_level 1", [](PlanProblem&, PlanOptions& o) {
    o.planner = PlannerKind::kForward, o.variant = SearchVariant::kHybridAStar, o.fixed_level = 1;
  });
  add("forward hastar fixed_level 4", [](PlanProblem&, PlanOptions& o) {
    o.planner = PlannerKind::kForward, o.variant = SearchVariant::kHybridAStar, o.fixed_level = 4;
  });
  // Tolerances on the direction that stops in them (Bi-IGHA* ends at the exact goal and start).
  add("forward tolerance 1,1,0.1", [](PlanProblem& p, PlanOptions& o) {
    o.planner = PlannerKind::kForward;
    p.tolerance.along_track_m = 1, p.tolerance.cross_track_m = 1, p.tolerance.heading_rad = 0.1;
  });
  add("backward start tolerance 1,1,0.2", [](PlanProblem& p, PlanOptions& o) {
    o.planner = PlannerKind::kBackward;
    p.start_tolerance.along_track_m = 1, p.start_tolerance.cross_track_m = 1, p.start_tolerance.heading_rad = 0.2;
  });
  add("max_expansions 400", [](PlanProblem&, PlanOptions& o) { o.max_expansions_per_direction = 400; });
  add("max_expansions 0 (= daemon limit)", [](PlanProblem&, PlanOptions& o) { o.max_expansions_per_direction = 0; });
  // One direction: 0 gives it the daemon's whole limit (both caps are the limit), not kBudget.
  add("forward max_expansions 0 (= daemon limit)", [](PlanProblem&, PlanOptions& o) {
    o.planner = PlannerKind::kForward, o.max_expansions_per_direction = 0;
  });
  add("max_total_expansions 1000", [](PlanProblem&, PlanOptions& o) { o.max_expansions_total = 1000; });
  add("deadline_ms 30000", [](PlanProblem&, PlanOptions& o) { o.deadline_ms = 30000; });
  return out;
}

std::string cost_text(bool has, double cost) {
  if (!has) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", cost);
  return buf;
}

}  // namespace

TEST(Parity, OfflineAndDaemonAgreeOnEveryOptionCombination) {
  DaemonProcess daemon(parity_config());
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "parity", 30));

  std::vector<Scenario> scenarios;
  {
    const DemoProblem demo = city_demo_problem(7);
    Scenario city{"city", MapSnapshot::build(generate_city_map(7), "city"), {}, {2.0, 2.0, 1.0}};
    city.problem.model = "kinematic_car";
    city.problem.start = demo.start;
    city.problem.goal = demo.goal;
    scenarios.push_back(city);
  }
  {
    const DemoProblem demo = terrain_demo_problem();
    Scenario terrain{"terrain", MapSnapshot::build(generate_terrain_map(7), "terrain"), {}, {2.0, 2.0, 1.0, 3.0}};
    terrain.problem.model = "kinodynamic_car";
    terrain.problem.start = demo.start;
    terrain.problem.goal = demo.goal;
    scenarios.push_back(terrain);
  }

  int rows = 0, equal_rows = 0, solved_rows = 0;
  std::printf("| combination | offline status | offline cost | daemon cost | expansions f/b | solutions | path states | equal? |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Scenario& s : scenarios) {
    for (const Combination& c : combinations(s)) {
      SCOPED_TRACE(c.name);
      const PlanResult off = plan(s.map, c.problem, c.offline);
      PlanRequest request;
      request.map_id = s.map_id;
      request.problem = c.problem;
      request.options = c.options;
      const PlanHandle handle = client.plan(request);
      const PlanOutcome* got = handle.wait_for(std::chrono::seconds(60));
      ASSERT_NE(got, nullptr) << "no answer from the daemon";
      const StatusUpdate& d = got->final_status;
      const std::optional<Solution> best = got->best();
      const bool has_off = off.best.has_value(), has_d = d.solutions > 0 && best.has_value();
      const std::size_t off_states = has_off ? off.best->path.size() : 0;
      const std::size_t d_states = has_d ? best->path_states_planned : 0;
      const bool same_status = expected_status(off) == daemon_status(d);
      const bool same_cost = has_off == has_d && (!has_off || off.best->cost == d.best_cost);
      const bool same_expansions = off.status == PlanStatus::kInvalidInput ||
                                   (off.expansions_forward == d.expansions_forward &&
                                    off.expansions_backward == d.expansions_backward);
      const bool same_solutions = off.solutions == d.solutions;
      const bool same_states = off_states == d_states;
      EXPECT_TRUE(same_status) << expected_status(off) << " offline, " << daemon_status(d) << " daemon: " << d.message;
      EXPECT_TRUE(same_cost) << cost_text(has_off, has_off ? off.best->cost : 0) << " vs " << cost_text(has_d, d.best_cost);
      EXPECT_TRUE(same_expansions) << off.expansions_forward << "/" << off.expansions_backward << " vs "
                                   << d.expansions_forward << "/" << d.expansions_backward;
      EXPECT_TRUE(same_solutions) << off.solutions << " vs " << d.solutions;
      EXPECT_TRUE(same_states) << off_states << " vs " << d_states;
      const bool equal = same_status && same_cost && same_expansions && same_solutions && same_states;
      ++rows;
      equal_rows += equal;
      solved_rows += has_off;
      std::printf("| %s | %s | %s | %s | %llu/%llu | %u | %zu | %s |\n", c.name.c_str(), expected_status(off).c_str(),
                  cost_text(has_off, has_off ? off.best->cost : 0).c_str(), cost_text(has_d, d.best_cost).c_str(),
                  static_cast<unsigned long long>(d.expansions_forward), static_cast<unsigned long long>(d.expansions_backward),
                  d.solutions, d_states, equal ? "yes" : "NO");
    }
  }
  std::printf("parity: %d of %d combinations equal (%d solved offline)\n", equal_rows, rows, solved_rows);
  // The comparison means something only if many combinations found paths: at least half (34 of 68
  // since the sound motion rule of issue 26, which refuses motions the sampled sweep let through;
  // most of the rest are one-directional searches that 1500 expansions do not carry across the city).
  EXPECT_GE(solved_rows, rows / 2);
  EXPECT_EQ(daemon.terminate(), 0);
}

// Issue 27: a profile planned offline from its file (bigha plan --vehicle FILE) and through the
// daemon by name (its compiled-in copy of the same file, bigha plan --daemon --vehicle-name NAME)
// plans the same vehicle: the same status, costs, expansions and path, in lockstep. A footprint sent
// with the name overrides the profile's on both sides; a polygon travels (the tapered car's profile
// by name, and its outline sent as the default car's own footprint).
TEST(Parity, VehicleProfilesPlanTheSameOfflineAndThroughTheDaemon) {
  DaemonProcess daemon(parity_config(100000));
  Client client(test_client_options());
  ASSERT_TRUE(wait_for_daemon(client, "parity", 30));
  const MapSnapshotPtr city = MapSnapshot::build(generate_city_map(7), "city");
  const MapSnapshotPtr terrain = MapSnapshot::build(generate_terrain_map(7), "terrain");
  struct Case {
    std::string vehicle, map_id;
    bool own_footprint;
    uint64_t expansions;  // per direction: enough for a first path (the hovercraft's takes about 47000)
    bool polygon = false;  // own_footprint: the tapered car's polygon instead of a 3 x 1.5 m rectangle
  };
  const VehicleProfile tapered = load_vehicle_profile(std::string(BIGHA_SOURCE_DIR) + "/configs/vehicles/tapered_nose_car.yaml");
  ASSERT_TRUE(tapered.footprint.is_polygon());
  int solved = 0;
  for (const Case& c : {Case{"kinematic_car", "city", false, 3000}, Case{"long_wheelbase_car", "city", false, 5000},
                        Case{"long_wheelbase_car", "city", true, 5000}, Case{"hovercraft", "city", false, 50000},
                        Case{"kinodynamic_car", "terrain", false, 3000}, Case{"tapered_nose_car", "city", false, 5000},
                        Case{"kinematic_car", "city", true, 5000, true}}) {
    SCOPED_TRACE(c.vehicle + (c.own_footprint ? " with its own footprint" : "") + (c.polygon ? " (a polygon)" : ""));
    const Footprint own = c.polygon ? tapered.footprint : Footprint{3.0, 1.5};
    const VehicleProfile profile = load_vehicle_profile(std::string(BIGHA_SOURCE_DIR) + "/configs/vehicles/" + c.vehicle + ".yaml");
    const DemoProblem demo = c.map_id == "city" ? city_demo_problem(7) : terrain_demo_problem();
    PlanProblem offline;
    apply_vehicle_profile(profile, offline);
    const auto dim = static_cast<std::size_t>(model_state_dim(offline.model));
    offline.start = demo.start, offline.goal = demo.goal;
    offline.start.resize(dim, 0.0), offline.goal.resize(dim, 0.0);
    if (c.own_footprint) offline.footprint = own;
    PlanOptions options;
    options.planner = PlannerKind::kBidirectional;
    options.schedule = Schedule::kLockstep;
    options.max_expansions_per_direction = c.expansions;
    options.max_expansions_total = 2 * c.expansions;
    const PlanResult off = plan(c.map_id == "city" ? city : terrain, offline, options);

    PlanRequest request;
    request.map_id = c.map_id;
    request.vehicle = c.vehicle;
    request.problem.model = "";  // the profile's
    request.problem.start = offline.start, request.problem.goal = offline.goal;
    request.override_footprint = c.own_footprint;
    request.problem.footprint = own;  // sent only with override_footprint
    request.options = options;
    const PlanHandle handle = client.plan(request);
    const PlanOutcome* got = handle.wait_for(std::chrono::seconds(60));
    ASSERT_NE(got, nullptr) << "no answer from the daemon";
    const StatusUpdate& d = got->final_status;
    EXPECT_EQ(expected_status(off), daemon_status(d)) << d.message;
    ASSERT_EQ(off.best.has_value(), d.solutions > 0);
    if (off.best) {
      ++solved;
      EXPECT_EQ(off.best->cost, d.best_cost);
      ASSERT_TRUE(got->best().has_value());
      EXPECT_EQ(off.best->path.size(), got->best()->path_states_planned);
    }
    EXPECT_EQ(off.expansions_forward, d.expansions_forward);
    EXPECT_EQ(off.expansions_backward, d.expansions_backward);
    EXPECT_EQ(off.solutions, d.solutions);
    std::printf("vehicle %-20s %-8s offline %s %s, daemon %s %s\n", (c.vehicle + (c.own_footprint ? (c.polygon ? "+polygon" : "*") : "")).c_str(),
                c.map_id.c_str(), expected_status(off).c_str(), cost_text(off.best.has_value(), off.best ? off.best->cost : 0).c_str(),
                daemon_status(d).c_str(), cost_text(d.solutions > 0, d.best_cost).c_str());
  }
  EXPECT_EQ(solved, 7) << "too few of the profiles found a path for the comparison to mean much";
  EXPECT_EQ(daemon.terminate(), 0);
}
