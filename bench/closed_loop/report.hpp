#pragma once
// Results of bigha-closed-loop: one JSON line per mission, the summary per configuration (printed
// and as a markdown table), and a picture of a mission.
#include <string>
#include <vector>

#include "bigha/core/grid_map.hpp"
#include "drive.hpp"
#include "mission.hpp"

namespace bigha::closed_loop {

struct ConfigSummary {
  PlannerConfig config;
  int missions = 0, successes = 0;
  int collisions = 0, limit_violations = 0, stalls = 0, time_limits = 0;
  double mean_success_time_s = 0;       // of successful missions; NaN when none succeeded
  uint64_t plans = 0, plans_without_solution = 0, plans_invalid = 0;
  double mean_expansions_per_plan = 0;
  double mean_planning_ms_per_plan = 0; // the daemon's search time
  double mean_round_trip_ms_per_tick = 0;
  double bridge_time_share = 0;         // of the simulated driving time
  double success_rate() const { return missions ? static_cast<double>(successes) / missions : 0.0; }
  double no_solution_fraction() const { return plans ? static_cast<double>(plans_without_solution) / plans : 0.0; }
};

ConfigSummary summarise(const PlannerConfig& config, const std::vector<MissionResult>& results);

std::string mission_json(const MissionResult& r, const Mission& m, uint64_t seed, const SimOptions& options);
// The summary as a markdown table (header, separator, one row per configuration).
std::string markdown_table(const std::vector<ConfigSummary>& rows);
// The same, aligned for a terminal.
std::string text_table(const std::vector<ConfigSummary>& rows);

// The full map with the mission's start, waypoint regions and the driven trajectory, and a legend
// (credits the map's source when `map_credit` is given). Throws std::runtime_error when the file
// cannot be written.
void write_mission_png(const std::string& path, const GridMap& map, const Mission& mission, const MissionResult& r,
                       const SimOptions& options, const std::string& map_credit);

}  // namespace bigha::closed_loop
