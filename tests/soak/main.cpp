// bigha-soak: one bighad, N replanning clients, a map publisher with moving obstacles, random
// cancels and invalid requests of every kind the validator knows; checks the request lifecycle end
// to end and the daemon's memory, and prints the figures. See --help.
//
// Ground truth comes from a monitor participant of its own (monitor.hpp) that reads every
// bigha/plan_status and bigha/plan_solution sample of the pool, independently of the client
// library's bookkeeping. The units: soak_options (options, daemon configuration), moving_map (the
// map and its versions), tracker (what each request got), path_checker (every path validated),
// monitor, load (clients and map publisher), verdicts, run (the phases and the figures).
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "bigha/cli_support/app.hpp"
#include "run.hpp"
#include "soak_options.hpp"

namespace {

const char* kFooter =
    "Prints the figures and a last line\n"
    "  soak: requests=N terminal=N lost=0 duplicated=0 late_solutions=0 crashes=0 rss_growth_pct=X "
    "p99_first_solution_ms=Y\n"
    "Exit status: 0 every check passed, 1 a check failed, 2 usage.";
const char* kZeroLine =
    "soak: requests=0 terminal=0 lost=0 duplicated=0 late_solutions=0 crashes=0 rss_growth_pct=0 p99_first_solution_ms=0\n";

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  bigha::soak::Options o;
  if (const char* env = std::getenv("BIGHA_SOAK_BIGHAD"); env != nullptr && *env != '\0') o.bighad = env;
  namespace cs = bigha::cli_support;
  CLI::App app{"bigha-soak: one bighad under replanning clients, map updates, cancels and invalid requests", "bigha-soak"};
  cs::set_common_options(app);
  app.footer(kFooter);
  app.add_option("--duration", o.duration_s, "length of the load phase, seconds (hours by hand)")
      ->check(cs::positive("seconds"))->capture_default_str();
  app.add_option("--clients", o.clients, "replanning clients, each at 10-25 Hz")->check(cs::count("clients", 1))
      ->capture_default_str();
  app.add_option("--bighad", o.bighad, "the daemon binary (default: the one built with this soak; $BIGHA_SOAK_BIGHAD)");
  app.add_option("--domain-id", o.domain_id, "DDS domain (default $BIGHA_DOMAIN_ID, else 190)")->check(cs::domain_id());
  app.add_option("--seed", o.seed, "seed of the clients' problems")->check(cs::count("(seed)"))->capture_default_str();
  app.add_option("--warmup", o.warmup_s, "memory is compared from this time on, seconds (default: 1/3 of the duration, at most 120)")
      ->check(cs::non_negative("seconds"));
  app.add_option("--slots", o.slots, "the daemon's planning slots")->check(cs::count("slots", 1))->capture_default_str();
  app.add_option("--queue-bound", o.queue_bound, "the daemon's queue bound")->check(cs::count("requests"))->capture_default_str();
  app.add_option("--max-rss-growth", o.max_rss_growth_pct,
                 "allowed growth of the daemon's RSS after warm-up, percent (sanitizer builds grow by design)")
      ->check(cs::non_negative("percent"))->capture_default_str();
  app.add_flag("--keep-log", o.keep_log, "keep the daemon's log even when every check passes");
  if (auto status = cs::parse(app, argc, argv, 2, [](const std::string& m) {
        std::fprintf(stderr, "bigha-soak: %s\n", m.c_str());
        std::printf("%s", kZeroLine);
      })) {
    return *status;
  }
  try {
    return bigha::soak::run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bigha-soak: %s\n", e.what());
    std::printf("%s", kZeroLine);
    return 2;
  }
}
