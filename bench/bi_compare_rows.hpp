#pragma once
// bigha-bi-compare's results: one CSV row per problem, planner and schedule, appended as each run
// ends (so an interrupted comparison resumes where it stopped), and the summary computed from the
// whole file.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace bigha::bench {

struct CompareRow {
  int problem = 0;
  std::string mode;       // exact | paper
  std::string planner;    // forward | backward | bi
  std::string schedule;   // lockstep | threads
  bool solved = false;
  double exp_first = 0;   // expansions (both directions) to the first solution; inf if none
  double ms_first = 0;    // wall time to the first solution; inf if none
  double cost_first = 0;
  double exp_best_ref = 0;  // expansions until the cost is <= forward's best (the reference); inf if never
  double ms_best_ref = 0;
  double best_cost = 0;
  double expansions = 0;  // at the end
  double wall_ms = 0;     // to the end (termination)
  int paths = 0;          // solutions emitted
  int valid_paths = 0;    // of those, passing the validator (paper mode: all but the bridges)
  int executable_paths = 0;  // of those, drivable as they are (no bridge)
  double join_attempts = 0, join_successes = 0;
};

inline const char* kCompareHeader =
    "problem,mode,planner,schedule,solved,exp_first,ms_first,cost_first,exp_best_ref,ms_best_ref,best_cost,expansions,"
    "wall_ms,paths,valid_paths,executable_paths,join_attempts,join_successes";

std::string to_csv(const CompareRow& r);
// Rows of an existing file (empty if there is none); throws std::runtime_error on a malformed line.
std::vector<CompareRow> read_rows(const std::string& csv_path);
// Problems of `mode` with all `runs_per_problem` rows present.
std::set<int> complete_problems(const std::vector<CompareRow>& rows, const std::string& mode, int runs_per_problem);

// Prints the comparison of `mode` (medians, 90th percentiles, speedups, validity, joins).
void print_summary(const std::vector<CompareRow>& rows, const std::string& mode, uint64_t budget);

}  // namespace bigha::bench
