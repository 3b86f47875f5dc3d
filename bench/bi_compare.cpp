// bigha-bi-compare: forward IGHA*, backward IGHA* and Bi-IGHA* on the same seeded random problems,
// for the Bi-IGHA* issues' figures. Lockstep schedule for reproducible expansion counts, then the
// threads schedule for Bi-IGHA*'s wall time. Every emitted path goes through the validator. One CSV
// row per problem and run is appended as it ends (--resume continues an interrupted comparison);
// the summary (medians, 90th percentiles, speedups, validity, joins) is computed from the file.
//
//   bigha-bi-compare --map FILE --model kinematic_car --count 50 --seed 1 [--max-expansions 50000]
//                    [--near-meet exact|paper] [--lcr 1,1,1.5708] [--tolerance A,C,H[,S]]
//                    [--min-distance M] [--replay-first | --connect-first] [--csv out.csv [--resume]]
//                    [--summary-only]
//
// --replay-first / --connect-first: exact joins first try the Backward branch's controls from u
// itself (no connection), or connect first, whatever the model's default; to measure which way of
// joining pays off per model.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "bi_compare_rows.hpp"
#include "bigha/cli_support/app.hpp"
#include "bigha/core/map_io.hpp"
#include "problem_sampler.hpp"

namespace {

using namespace bigha;
using bench::CompareRow;

struct Trace {
  std::vector<PlanSolutionEvent> events;  // without their paths: only counts and times are needed
};

// Runs one planner; fills the row (reference cost: forward's best, or +inf while unknown).
CompareRow run(const MapSnapshotPtr& map, const PlanProblem& p, PlanOptions o, double reference) {
  Trace t;
  o.validate_solutions = true;
  const PlanResult res = plan(map, p, o, [&](const PlanSolutionEvent& e) {
    PlanSolutionEvent lean = e;
    lean.path.clear();
    lean.times_s.clear();
    lean.pieces.clear();
    t.events.push_back(std::move(lean));
  });
  if (res.status == PlanStatus::kInvalidInput) std::fprintf(stderr, "invalid problem: %s\n", res.message.c_str());
  CompareRow r;
  r.mode = std::string(to_string(o.near_meet));
  r.planner = o.planner == PlannerKind::kForward ? "forward" : (o.planner == PlannerKind::kBackward ? "backward" : "bi");
  r.schedule = std::string(to_string(o.schedule));
  r.solved = res.best.has_value();
  r.exp_first = r.ms_first = r.cost_first = r.exp_best_ref = r.ms_best_ref = INFINITY;
  r.best_cost = res.best ? res.best->cost : INFINITY;
  const double ref = std::isfinite(reference) ? reference : r.best_cost;
  for (const PlanSolutionEvent& e : t.events) {
    const double n = static_cast<double>(e.expansions_forward + e.expansions_backward);
    if (!std::isfinite(r.exp_first)) {
      r.exp_first = n;
      r.ms_first = e.elapsed_ms;
      r.cost_first = e.cost;
    }
    if (!std::isfinite(r.exp_best_ref) && e.cost <= ref + 1e-9) {
      r.exp_best_ref = n;
      r.ms_best_ref = e.elapsed_ms;
    }
  }
  r.expansions = static_cast<double>(res.expansions_forward + res.expansions_backward);
  r.wall_ms = res.elapsed_ms;
  r.paths = static_cast<int>(t.events.size());
  for (std::size_t i = 0; i < res.validations.size() && i < t.events.size(); ++i) {
    r.valid_paths += res.validations[i].ok;
    r.executable_paths += res.validations[i].ok && t.events[i].executable;
    if (!res.validations[i].ok) std::fprintf(stderr, "\nsolution %zu of %s fails the validator: %s\n", i, r.planner.c_str(),
                                             res.validations[i].message.c_str());
  }
  r.join_attempts = static_cast<double>(res.joins.attempts);
  r.join_successes = static_cast<double>(res.joins.successes);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cs = bigha::cli_support;
  std::string map_path, model = "kinematic_car", csv_path, lcr_text, tolerance_text, mode_text = "exact";
  int count = 50;
  uint64_t seed = 1, budget = 50000;
  double resolution = 0.1, min_distance = 20.0;
  bool resume = false, summary_only = false, replay = false, connect = false;
  CLI::App app{"bigha-bi-compare: forward, backward and Bi-IGHA* on the same seeded random problems", "bigha-bi-compare"};
  cs::set_common_options(app);
  app.footer("One CSV row per problem and run is appended as it ends; the summary is computed from the file.\n"
             "Exit status: 0 done, 1 a map or CSV file could not be read or written, 2 usage.");
  app.add_option("--map", map_path, "map file")->required();
  app.add_option("--csv", csv_path, "rows go here (the summary reads them back)")->required();
  app.add_flag("--resume", resume, "continue an interrupted comparison in --csv");
  app.add_flag("--summary-only", summary_only, "only print the summary of --csv");
  app.add_option("--model", model, "vehicle model")->check(cs::one_of(model_names()))->capture_default_str();
  app.add_option("--count", count, "problems")->check(cs::count("problems"))->capture_default_str();
  app.add_option("--seed", seed, "problem sampler seed")->check(cs::count("(seed)"))->capture_default_str();
  app.add_option("--max-expansions", budget, "expansions per direction")->check(cs::count("expansions"))
      ->capture_default_str();
  app.add_option("--resolution", resolution, "metres per cell, for formats that carry none")
      ->check(cs::positive("metres per cell"))->capture_default_str();
  app.add_option("--min-distance", min_distance, "metres between start and goal")->check(cs::non_negative("metres"))
      ->capture_default_str();
  app.add_option("--lcr", lcr_text, "local controllability radius per state dimension")
      ->check(cs::number_list(1, 6, "one radius per state dimension", true));
  app.add_option("--tolerance", tolerance_text, "goal region")->check(cs::number_list(3, 4, "ALONG_M,CROSS_M,HEADING_RAD[,SPEED_MPS]"));
  app.add_option("--near-meet", mode_text, "how the searches join")->check(cs::one_of({"exact", "paper"}))->capture_default_str();
  auto* replay_flag = app.add_flag("--replay-first", replay, "exact joins replay the backward branch's controls first");
  app.add_flag("--connect-first", connect, "exact joins connect first")->excludes(replay_flag);
  if (auto status = cs::parse(app, argc, argv)) return *status;
  const std::vector<double> lcr = lcr_text.empty() ? std::vector<double>{} : cs::numbers(lcr_text);
  const std::vector<double> tolerance = tolerance_text.empty() ? std::vector<double>{} : cs::numbers(tolerance_text);
  const NearMeetMode mode = *parse_near_meet_mode(mode_text);
  std::optional<bool> replay_first;
  if (replay) replay_first = true;
  if (connect) replay_first = false;
  const std::string mode_name(to_string(mode));
  if (!summary_only) {
    const MapSnapshotPtr map = MapSnapshot::build(load_map(map_path, resolution), map_path);
    std::vector<CompareRow> old = resume ? bench::read_rows(csv_path) : std::vector<CompareRow>{};
    const std::set<int> done = bench::complete_problems(old, mode_name, 4);
    std::ofstream csv(csv_path, resume ? std::ios::app : std::ios::trunc);
    if (!resume || old.empty()) csv << bench::kCompareHeader << '\n';
    // Problems the planner accepts (free, within the model's limits, e.g. the terrain's slopes).
    PlanProblem proto;
    proto.model = model;
    if (!tolerance.empty()) {
      proto.tolerance = GoalTolerance{tolerance[0], tolerance[1], tolerance[2], tolerance.size() == 4 ? tolerance[3] : 1e9};
    }
    const auto accepted = [&](const std::vector<double>& s) {
      PlanProblem p = proto;
      p.start = p.goal = s;
      return validate_problem(*map, p, PlanOptions{}).ok();
    };
    const auto problems = bench::sample_problems(map, model, count, seed, min_distance, Footprint{}, accepted);
    for (const auto& sp : problems) {
      std::fprintf(stderr, "\r[%-40s] %d/%zu problems", std::string(40 * (sp.index + 1) / problems.size(), '#').c_str(),
                   sp.index + 1, problems.size());
      if (done.count(sp.index)) continue;
      PlanProblem p = proto;
      p.start = sp.start;
      p.goal = sp.goal;
      PlanOptions o;
      o.max_expansions_per_direction = budget;
      o.lcr = lcr;
      o.near_meet = mode;
      o.replay_before_connect = replay_first;
      o.schedule = Schedule::kLockstep;
      o.planner = PlannerKind::kForward;
      // Forward first: its best cost is the reference of "best-or-equal" for every planner.
      CompareRow f = run(map, p, o, INFINITY);
      const double ref = f.best_cost;
      std::vector<CompareRow> rows = {f};
      o.planner = PlannerKind::kBackward;
      rows.push_back(run(map, p, o, ref));
      o.planner = PlannerKind::kBidirectional;
      rows.push_back(run(map, p, o, ref));
      o.schedule = Schedule::kThreads;
      rows.push_back(run(map, p, o, ref));
      // Without a forward solution the reference is the best of the others.
      if (!std::isfinite(ref)) {
        double best = INFINITY;
        for (const CompareRow& r : rows) best = std::min(best, r.best_cost);
        if (std::isfinite(best)) {
          o.schedule = Schedule::kLockstep;
          for (int k = 1; k < 3; ++k) {
            o.planner = k == 1 ? PlannerKind::kBackward : PlannerKind::kBidirectional;
            rows[k] = run(map, p, o, best);
          }
          o.schedule = Schedule::kThreads;
          rows[3] = run(map, p, o, best);
        }
      }
      for (CompareRow& r : rows) {
        r.problem = sp.index;
        csv << bench::to_csv(r) << '\n';
      }
      csv.flush();
    }
    std::fprintf(stderr, "\n");
    std::printf("map %s, model %s, %d problems (seed %llu)\n", map_path.c_str(), model.c_str(), count,
                static_cast<unsigned long long>(seed));
  }
  bench::print_summary(bench::read_rows(csv_path), mode_name, budget);
  return 0;
}
