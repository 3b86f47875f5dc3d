// Stored missions (bench/closed_loop/missions/*.csv): the study drives the same missions whatever
// the sampler does after a change of frame or of the map.
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "../experiments/problem_file.hpp"
#include "mission.hpp"

namespace bigha::closed_loop {
namespace {

CarState car_state(const std::string& text, const std::string& where) {
  const std::vector<double> s = experiments::parse_state(text, where);
  if (s.size() != 4) throw std::runtime_error(where + ": expected 4 numbers x y theta v, got " + std::to_string(s.size()));
  return {s[0], s[1], s[2], s[3]};
}

}  // namespace

std::vector<Mission> read_missions_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the missions file");
  std::vector<Mission> missions;
  bool header = false;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ": line " + std::to_string(number);
    if (!header) {
      if (line != "index,start,waypoints") throw std::runtime_error(where + ": expected the header 'index,start,waypoints'");
      header = true;
      continue;
    }
    std::istringstream fields(line);
    std::string index, start, waypoints;
    if (!std::getline(fields, index, ',') || !std::getline(fields, start, ',') || !std::getline(fields, waypoints)) {
      throw std::runtime_error(where + ": expected index,start,waypoints");
    }
    Mission m;
    try {
      m.index = std::stoi(index);
    } catch (const std::exception&) {
      throw std::runtime_error(where + ": index '" + index + "' is not an integer");
    }
    m.start = car_state(start, where + " (start)");
    std::istringstream each(waypoints);
    for (std::string w; std::getline(each, w, ';');) m.waypoints.push_back(car_state(w, where + " (waypoint)"));
    if (m.waypoints.empty()) throw std::runtime_error(where + ": a mission needs at least one waypoint");
    missions.push_back(std::move(m));
  }
  if (missions.empty()) throw std::runtime_error(path + ": holds no mission");
  return missions;
}

}  // namespace bigha::closed_loop
