#pragma once
// Problem files: one seeded random problem per line, so everyone runs the same set.
//
//   # comment lines (how the file was made)
//   index,map,start,goal
//   0,Berlin_0_1024,94.5 82.9 -2.828,38.7 20.8 -0.632
//
// start and goal are the model's state (metres, radians, m/s), space separated, printed with 17
// significant digits so they read back bit-identically. Frame: REP 103 on the map as loaded (x east,
// y north from the map's lower-left corner, theta counter-clockwise).
#include <string>
#include <vector>

namespace bigha::experiments {

struct ProblemRow {
  int index = 0;
  std::string map;
  std::vector<double> start, goal;
};

// Space-separated finite numbers (a state); std::runtime_error naming `where` otherwise.
std::vector<double> parse_state(const std::string& text, const std::string& where);

// Throws std::runtime_error naming the file and line on malformed input.
std::vector<ProblemRow> read_problem_file(const std::string& path);
void write_problem_file(const std::string& path, const std::vector<std::string>& comments,
                        const std::vector<ProblemRow>& rows);

}  // namespace bigha::experiments
