// `bigha-experiments run`: every (system, problem, planner) of the study on a pool of threads,
// appended to a JSON Lines file as each finishes; runs already in the file are skipped (resume).
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "machine_info.hpp"
#include "progress.hpp"
#include "results_file.hpp"
#include "run_one.hpp"

#ifndef BIGHA_SOURCE_DIR
#define BIGHA_SOURCE_DIR "."
#endif

namespace bigha::experiments {
namespace {

struct Job {
  const SystemData* system;
  const ProblemRow* problem;
  const Planner* planner;
};

}  // namespace

int run_command(const CommonArgs& args, const std::string& out_path, int jobs, bool fresh) {
  const LoadedStudy study = load_study(args.study_path);
  std::vector<SystemData> systems = load_maps(study, args.data_dir);
  load_problems(study, systems, args.max_problems);

  ResultsScan done;
  if (!fresh) done = scan_results(out_path);
  // Keep only complete lines (an interrupted run may leave a partial last line).
  {
    std::ofstream rewrite(out_path + ".tmp");
    for (const std::string& l : done.valid_lines) rewrite << l << '\n';
    if (!rewrite) {
      std::fprintf(stderr, "%s: cannot write\n", out_path.c_str());
      return 1;
    }
  }
  std::rename((out_path + ".tmp").c_str(), out_path.c_str());
  if (!done.errors.empty()) std::fprintf(stderr, "resume: dropped %zu malformed line(s)\n", done.errors.size());

  std::vector<Job> pending;
  std::size_t total = 0;
  std::size_t most_problems = 0;
  for (const SystemData& s : systems) most_problems = std::max(most_problems, s.problems.size());
  // Problem-major order, the systems interleaved: every planner of a problem runs close together, SST
  // runs (which take their whole time limit) are spread evenly, so the time estimate stays honest, and
  // a study stopped part-way holds the first k problems of every system, all planners complete.
  for (std::size_t k = 0; k < most_problems; ++k)
    for (const SystemData& s : systems) {
      if (k >= s.problems.size()) continue;
      const ProblemRow& p = s.problems[k];
      for (const Planner& pl : study.study.planners()) {
        ++total;
        if (!done.keys.count(run_key(s.spec->name(), p.index, pl.name()))) pending.push_back({&s, &p, &pl});
      }
    }
  std::printf("study %s: %zu runs, %zu already in %s, %zu to do on %d thread(s)\n", study.study.name().c_str(), total,
              total - pending.size(), out_path.c_str(), pending.size(), jobs);
  std::fflush(stdout);
  if (pending.empty()) return 0;

  const RunInfo info{git_commit(BIGHA_SOURCE_DIR), machine_description()};
  std::ofstream out(out_path, std::ios::app);
  std::mutex out_mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<int> failures{0};
  Progress progress(pending.size(), "runs");
  auto worker = [&] {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size()) return;
      const Job& j = pending[i];
      std::string line;
      try {
        line = run_one(study, *j.system, *j.problem, *j.planner, info);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "\n%s problem %d %s: %s\n", j.system->spec->name().c_str(), j.problem->index,
                     j.planner->name().c_str(), e.what());
        failures.fetch_add(1);
        progress.advance();
        continue;
      }
      {
        std::lock_guard<std::mutex> lock(out_mutex);
        out << line << '\n';
        out.flush();
      }
      progress.advance();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < jobs; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  progress.finish();
  if (failures) std::fprintf(stderr, "%d run(s) failed (not written; a resume retries them)\n", failures.load());
  return failures ? 1 : 0;
}

int check_command(const CommonArgs& args, const std::string& results) {
  const LoadedStudy study = load_study(args.study_path);
  std::vector<SystemData> systems;
  for (const System& s : study.study.systems()) {
    SystemData d;
    d.spec = &s;
    d.problems = read_problem_file(study.problem_path(s));
    const int limit = args.max_problems > 0 ? args.max_problems : s.max_problems();
    if (limit > 0 && static_cast<int>(d.problems.size()) > limit) d.problems.resize(static_cast<std::size_t>(limit));
    systems.push_back(std::move(d));
  }
  const ResultsScan scan = scan_results(results);
  int bad = 0;
  for (const std::string& e : scan.errors) {
    std::fprintf(stderr, "%s: %s\n", results.c_str(), e.c_str());
    ++bad;
  }
  for (const std::string& k : scan.duplicates) {
    std::fprintf(stderr, "%s: run %s appears more than once\n", results.c_str(), k.c_str());
    ++bad;
  }
  std::size_t expected = 0, missing = 0;
  for (const SystemData& s : systems)
    for (const ProblemRow& p : s.problems)
      for (const Planner& pl : study.study.planners()) {
        ++expected;
        if (!scan.keys.count(run_key(s.spec->name(), p.index, pl.name()))) {
          if (missing < 10) std::fprintf(stderr, "%s: missing run %s\n", results.c_str(), run_key(s.spec->name(), p.index, pl.name()).c_str());
          ++missing;
        }
      }
  if (scan.keys.size() > expected) {
    std::fprintf(stderr, "%s: %zu runs that are not in the study\n", results.c_str(), scan.keys.size() - (expected - missing));
    ++bad;
  }
  std::printf("%s: %zu well-formed runs of %zu expected, %zu missing, %d problem(s)\n", results.c_str(),
              scan.valid_lines.size(), expected, missing, bad);
  return bad == 0 && missing == 0 ? 0 : 1;
}

}  // namespace bigha::experiments
