// bigha-experiments: reproduces the Bi-IGHA* paper's experiments (docs/RESULTS.md).
//
//   bigha-experiments sample --study FILE [--data-dir DIR]
//   bigha-experiments run    --study FILE --out results.jsonl [--jobs N] [--max-problems N] [--fresh] [--data-dir DIR]
//   bigha-experiments check  --study FILE --results results.jsonl [--max-problems N]
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "bigha/cli_support/app.hpp"
#include "commands.hpp"

#ifndef BIGHA_DEFAULT_DATA_DIR
#define BIGHA_DEFAULT_DATA_DIR "../shared/data"
#endif

int main(int argc, char** argv) {
  using namespace bigha::experiments;
  namespace cs = bigha::cli_support;
  CommonArgs common;
  common.data_dir = BIGHA_DEFAULT_DATA_DIR;
  std::string out, results;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool fresh = false;
  CLI::App app{"bigha-experiments: reproduces the Bi-IGHA* paper's experiments (docs/RESULTS.md)", "bigha-experiments"};
  cs::set_common_options(app);
  app.require_subcommand(1);
  const std::string footer = std::string("The data folder defaults to ") + BIGHA_DEFAULT_DATA_DIR +
                             " (CMake cache variable BIGHA_DATA_DIR).\nExit status: 0 done, 1 a run or check failed, 2 usage.";
  app.footer(footer);
  const auto common_options = [&](CLI::App* c) {
    c->footer(footer);
    c->add_option("--study", common.study_path, "the study (protobuf text, bench/experiments/studies)")->required();
    c->add_option("--data-dir", common.data_dir, "folder of the real maps")->capture_default_str();
  };
  CLI::App* sample = app.add_subcommand("sample", "draw each system's problems from its seed and write the problem files");
  common_options(sample);
  CLI::App* run = app.add_subcommand("run", "run every (system, problem, planner) not yet in --out");
  common_options(run);
  run->add_option("--out", out, "results, JSON Lines")->required();
  run->add_option("--jobs", jobs, "threads")->check(cs::count("threads", 1))->capture_default_str();
  run->add_option("--max-problems", common.max_problems, "overrides every system's max_problems")->check(cs::count("problems", 1));
  run->add_flag("--fresh", fresh, "start --out anew instead of resuming it");
  CLI::App* check = app.add_subcommand("check", "check that --results holds every run of the study exactly once");
  common_options(check);
  check->add_option("--results", results, "results, JSON Lines")->required();
  check->add_option("--max-problems", common.max_problems, "overrides every system's max_problems")->check(cs::count("problems", 1));
  if (auto status = cs::parse(app, argc, argv)) return *status;
  try {
    if (sample->parsed()) return sample_command(common);
    if (run->parsed()) return run_command(common, out, jobs, fresh);
    return check_command(common, results);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bigha-experiments: %s\n", e.what());
    return 1;
  }
}
