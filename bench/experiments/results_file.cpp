#include "results_file.hpp"

#include <fstream>

#include "json_line.hpp"

namespace bigha::experiments {

std::string run_key(const std::string& system, int problem, const std::string& planner) {
  return system + "," + std::to_string(problem) + "," + planner;
}

ResultsScan scan_results(const std::string& path) {
  ResultsScan scan;
  std::ifstream in(path);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::string error;
    const auto fields = parse_json_line(line, &error);
    if (!fields) {
      scan.errors.push_back("line " + std::to_string(number) + ": " + error);
      continue;
    }
    const auto sys = fields->find("system"), prob = fields->find("problem"), plan = fields->find("planner");
    if (sys == fields->end() || prob == fields->end() || plan == fields->end() || !fields->count("status")) {
      scan.errors.push_back("line " + std::to_string(number) + ": missing system, problem, planner or status");
      continue;
    }
    int problem = 0;
    try {
      problem = std::stoi(prob->second);
    } catch (const std::exception&) {
      scan.errors.push_back("line " + std::to_string(number) + ": problem is not an integer");
      continue;
    }
    if (const auto invalid = fields->find("invalid_solutions"); invalid != fields->end() && invalid->second != "0") {
      scan.errors.push_back("line " + std::to_string(number) + ": " + invalid->second +
                            " emitted path(s) fail the path validator");
    }
    const std::string key = run_key(sys->second, problem, plan->second);
    if (!scan.keys.insert(key).second) scan.duplicates.push_back(key);
    scan.valid_lines.push_back(line);
  }
  return scan;
}

}  // namespace bigha::experiments
