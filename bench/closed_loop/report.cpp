#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "../experiments/json_line.hpp"
#include "bigha/core/render.hpp"

namespace bigha::closed_loop {
namespace {

using experiments::JsonObject;

constexpr Rgb kDriven{20, 90, 220};
constexpr Rgb kStartColour{0, 160, 60};
constexpr Rgb kWaypointColour{200, 0, 200};
constexpr Rgb kEndOk{0, 110, 40};
constexpr Rgb kEndFailed{200, 20, 20};

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One row of cells per configuration, shared by both table layouts.
const std::vector<std::string> kHeader = {"planner", "expansions/plan", "missions", "success rate", "mean mission time (s)",
                                          "plans without solution", "mean expansions/plan", "mean planning ms/plan",
                                          "failures (collision/limits/stall/time)", "bridge time share",
                                          "plans failing the validator"};

std::vector<std::string> cells(const ConfigSummary& s) {
  return {s.config.name(),
          std::to_string(s.config.expansions_per_plan),
          std::to_string(s.missions),
          fixed(100.0 * s.success_rate(), 0) + "% (" + std::to_string(s.successes) + "/" + std::to_string(s.missions) + ")",
          fixed(s.mean_success_time_s, 2),
          fixed(100.0 * s.no_solution_fraction(), 1) + "%",
          fixed(s.mean_expansions_per_plan, 0),
          fixed(s.mean_planning_ms_per_plan, 1),
          std::to_string(s.collisions) + "/" + std::to_string(s.limit_violations) + "/" + std::to_string(s.stalls) + "/" +
              std::to_string(s.time_limits),
          fixed(100.0 * s.bridge_time_share, 1) + "%",
          std::to_string(s.plans_invalid)};
}

}  // namespace

ConfigSummary summarise(const PlannerConfig& config, const std::vector<MissionResult>& results) {
  ConfigSummary s;
  s.config = config;
  double success_time = 0, expansions = 0, planning_ms = 0, round_trip_ms = 0, bridge_s = 0, driven_s = 0;
  uint64_t ticks = 0;
  for (const MissionResult& r : results) {
    ++s.missions;
    switch (r.end) {
      case MissionEnd::kSuccess:
        ++s.successes;
        success_time += r.time_s;
        break;
      case MissionEnd::kCollision: ++s.collisions; break;
      case MissionEnd::kLimits: ++s.limit_violations; break;
      case MissionEnd::kStall: ++s.stalls; break;
      case MissionEnd::kTimeLimit: ++s.time_limits; break;
    }
    s.plans += static_cast<uint64_t>(r.plans);
    s.plans_without_solution += static_cast<uint64_t>(r.plans_without_solution);
    s.plans_invalid += static_cast<uint64_t>(r.plans_invalid);
    expansions += static_cast<double>(r.expansions);
    planning_ms += r.planning_ms;
    round_trip_ms += r.round_trip_ms;
    ticks += static_cast<uint64_t>(r.ticks);
    bridge_s += r.bridge_time_s;
    driven_s += r.time_s;
  }
  s.mean_success_time_s = s.successes ? success_time / s.successes : std::numeric_limits<double>::quiet_NaN();
  const double plans = static_cast<double>(s.plans);
  s.mean_expansions_per_plan = s.plans ? expansions / plans : 0.0;
  s.mean_planning_ms_per_plan = s.plans ? planning_ms / plans : 0.0;
  s.mean_round_trip_ms_per_tick = ticks ? round_trip_ms / static_cast<double>(ticks) : 0.0;
  s.bridge_time_share = driven_s > 0 ? bridge_s / driven_s : 0.0;
  return s;
}

std::string mission_json(const MissionResult& r, const Mission& m, uint64_t seed, const SimOptions& o) {
  std::vector<std::vector<double>> waypoints;
  for (const CarState& w : m.waypoints) waypoints.push_back({w[0], w[1]});
  JsonObject j;
  j.add("planner", r.config.name())
      .add("expansions_per_plan", r.config.expansions_per_plan)
      .add("mission", r.mission)
      .add("seed", seed)
      .add("bridges_policy", o.bridges == BridgePolicy::kDrivable ? "drivable" : "interpolate")
      .add("window_m", o.window_m)
      .add("start", std::vector<double>(m.start.begin(), m.start.end()))
      .add("waypoints", waypoints)
      .add("mission_length_m", m.length_m())
      .add("result", std::string(to_string(r.end)))
      .add("success", r.end == MissionEnd::kSuccess)
      .add("time_s", r.time_s)
      .add("waypoints_reached", r.waypoints_reached)
      .add("ticks", r.ticks)
      .add("plans", r.plans)
      .add("plans_without_solution", r.plans_without_solution)
      .add("plans_rejected", r.plans_rejected)
      .add("plans_invalid", r.plans_invalid)
      .add("first_invalid", r.first_invalid)
      .add("near_meet", std::string(to_string(o.near_meet)))
      .add("lcr", o.lcr)
      .add("hysteresis", o.hysteresis)
      .add("warm_start", o.warm_start)
      .add("heuristic", std::string(to_string(o.heuristic)))
      .add("partial_path", o.partial_path)
      .add("warm_solutions", r.warm_solutions)
      .add("partials_driven", r.partials_driven)
      .add("plan_retries", r.plan_retries)
      .add("capacity_retries", r.capacity_retries)
      .add("ticks_without_goal", r.ticks_without_goal)
      .add("projected_goals", r.projected_goals)
      .add("expansions", r.expansions)
      .add("planning_ms", r.planning_ms)
      .add("round_trip_ms", r.round_trip_ms)
      .add("distance_m", r.distance_m)
      .add("bridge_time_s", r.bridge_time_s)
      .add("braking_time_s", r.braking_time_s)
      .add("max_speed_mps", r.max_speed_mps)
      .add("limit_breaks_between_states", r.limit_breaks_between_states)
      .add("bridges", r.bridges)
      .add("undrivable_bridges", r.undrivable_bridges)
      .add("start_bridges", r.start_bridges)
      .add("max_bridge_heading_change_rad", r.max_bridge_heading_change_rad)
      .add("max_bridge_speed_change_mps", r.max_bridge_speed_change_mps)
      .add("solutions_skipped", r.solutions_skipped)
      .add("end_state", std::vector<double>(r.end_state.begin(), r.end_state.end()))
      .add("message", r.message)
      .add("first_rejection", r.first_rejection);
  return j.str();
}

std::string markdown_table(const std::vector<ConfigSummary>& rows) {
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& c) {
    o << "|";
    for (const auto& x : c) o << " " << x << " |";
    o << "\n";
  };
  line(kHeader);
  o << "|";
  for (std::size_t i = 0; i < kHeader.size(); ++i) o << (i < 2 ? "---|" : "---:|");
  o << "\n";
  for (const auto& r : rows) line(cells(r));
  return o.str();
}

std::string text_table(const std::vector<ConfigSummary>& rows) {
  std::vector<std::vector<std::string>> all = {kHeader};
  for (const auto& r : rows) all.push_back(cells(r));
  std::vector<std::size_t> width(kHeader.size(), 0);
  for (const auto& row : all)
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  std::ostringstream o;
  for (const auto& row : all) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      o << row[i] << std::string(width[i] - row[i].size() + 2, ' ');
    }
    o << "\n";
  }
  return o.str();
}

void write_mission_png(const std::string& path, const GridMap& map, const Mission& mission, const MissionResult& r,
                       const SimOptions& options, const std::string& map_credit) {
  RgbImage img = render_map(map, 1024);
  const MapToPixel& m = img.map_to_pixel();
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i) {
    const CarState& w = mission.waypoints[i];
    draw_goal_region(img, w[0], w[1], w[2], options.tolerance, kWaypointColour);
    img.draw_text(m.x_px(w[0] + options.tolerance.along_track_m) + 4, m.y_px(w[1]) - 9, std::to_string(i + 1),
                  kWaypointColour, 18.0);
  }
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const CarState& a = r.trajectory[i - 1];
    const CarState& b = r.trajectory[i];
    img.draw_line(m.x_px(a[0]), m.y_px(a[1]), m.x_px(b[0]), m.y_px(b[1]), kDriven, 3.0);
  }
  draw_footprint(img, mission.start[0], mission.start[1], mission.start[2], options.footprint, kStartColour);
  const bool ok = r.end == MissionEnd::kSuccess;
  draw_footprint(img, r.end_state[0], r.end_state[1], r.end_state[2], options.footprint, ok ? kEndOk : kEndFailed);

  std::ostringstream title, stats;
  title << r.config.name() << ", " << r.config.expansions_per_plan << " expansions/plan - mission " << r.mission << ": "
        << to_string(r.end) << " after " << fixed(r.time_s, 2) << " s";
  stats << r.waypoints_reached << "/" << mission.waypoints.size() << " waypoints, " << fixed(r.distance_m, 1) << " m, top "
        << fixed(r.max_speed_mps, 1) << " m/s, " << r.plans << " plans, "
        << fixed(r.plans ? 100.0 * r.plans_without_solution / r.plans : 0.0, 1) << "% without solution";
  std::vector<std::string> lines = {stats.str()};
  if (!map_credit.empty()) lines.push_back(map_credit);
  add_legend_panel(img, title.str(), lines,
                   {{kDriven, "driven (every 40 ms tick)"},
                    {kWaypointColour, "waypoint goal regions"},
                    {kStartColour, "start"},
                    {ok ? kEndOk : kEndFailed, ok ? "end" : "end (failure)"}})
      .write_png(path);
}

}  // namespace bigha::closed_loop
