// bigha-fresh-clients: how soon a fresh client gets solution 0 of its first plan (issue 28). A bighad
// child with Berlin_0_1024; N times in turn: a new Client (a new participant), one plan on Berlin,
// the client destroyed. Per plan it records when solution 0 arrived against when the daemon found
// it, on this host's monotonic clock:
//   delay = received - sent - (EXECUTING's statistics.total_ms + solution 0's elapsed_ms)
// where total_ms is the time from the request's arrival to the search's start and elapsed_ms the
// search time to the solution. The request's own one-way trip (sent -> arrival) is in the delay too,
// so the figure is an upper bound of the answer's delivery time.
//
//   bigha-fresh-clients [--clients N] [--domain-id N] [--data DIR] [--verbose] [--log-level debug]
// Prints each plan's delay with --verbose, then "fresh-clients: n=.. missing_solution0=.. dropped=..
// delay_ms p50=.. p90=.. p99=.. max=.. within_5ms=..".
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bigha/cli_support/stats.hpp"
#include "bigha/client/client.hpp"
#include "child_daemon.hpp"

#ifndef BIGHA_BIGHAD_PATH
#define BIGHA_BIGHAD_PATH "bighad"
#endif
#ifndef BIGHA_DATA_DIR
#define BIGHA_DATA_DIR "../shared/data"
#endif

using namespace bigha;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

int main(int argc, char** argv) {
  int clients = 100, domain = 194, pause_ms = 0;
  bool verbose = false;
  std::string data = BIGHA_DATA_DIR, log_level = "warn";
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--verbose") {
      verbose = true;
    } else if (i + 1 < argc && flag == "--clients") {
      clients = std::atoi(argv[++i]);
    } else if (i + 1 < argc && flag == "--domain-id") {
      domain = std::atoi(argv[++i]);
    } else if (i + 1 < argc && flag == "--data") {
      data = argv[++i];
    } else if (i + 1 < argc && flag == "--pause-ms") {
      pause_ms = std::atoi(argv[++i]);
    } else if (i + 1 < argc && flag == "--log-level") {
      log_level = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bigha-fresh-clients [--clients N] [--domain-id N] [--data DIR] [--verbose] [--log-level L]\n");
      return 2;
    }
  }
  std::ostringstream config;
  config << "name: \"fresh\" pool: \"default\" slots: 2 queue_bound: 16\n"
         << "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 5000000 "
            "max_deadline_ms: 60000 max_id_length: 64 }\n"
         << "builtin_maps { id: \"berlin\" path: \"" << data << "/maps/street/Berlin_0_1024.map\" resolution_m: 0.1 }\n"
         << "status_period_s: 0.5 log_level: \"" << log_level << "\"\n";
  support::ChildDaemon daemon(BIGHA_BIGHAD_PATH, config.str(), domain, "bigha_fresh_clients");

  PlanRequest request;
  request.map_id = "berlin";
  request.problem.model = "kinematic_car";
  request.problem.start = {94.5, 82.9, 0.0};  // the demo's Berlin problem
  request.problem.goal = {38.7, 20.8, -0.632};
  request.options.max_expansions_per_direction = 20000;

  std::vector<double> delays;
  int missing = 0, failed = 0;
  uint64_t dropped = 0;
  for (int c = 0; c < clients; ++c) {
    if (c > 0 && pause_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
    ClientOptions o;
    o.domain_id = domain;
    o.daemon = "fresh";
    o.discovery_timeout_s = 30;
    o.answer_timeout_s = 30;
    Client client(o);
    std::mutex mutex;
    double exec_total_ms = -1, elapsed_ms = -1, accepted_ms = -1;
    Clock::time_point received{};
    bool have_solution0 = false;
    const Clock::time_point sent = Clock::now();
    PlanHandle h = client.plan(
        request,
        [&](const Solution& s) {
          if (s.sequence != 0) return;
          std::lock_guard lock(mutex);
          received = Clock::now();
          elapsed_ms = s.elapsed_ms;
          have_solution0 = true;
        },
        [&](const StatusUpdate& u) {
          std::lock_guard lock(mutex);
          if (u.status == RequestStatus::kAccepted) accepted_ms = ms(Clock::now() - sent);
          if (u.status == RequestStatus::kExecuting) exec_total_ms = u.total_ms;
        });
    const PlanOutcome& out = h.wait();
    std::lock_guard lock(mutex);
    dropped += out.final_status.solutions_dropped;
    if (out.final_status.status != RequestStatus::kSucceeded) {
      ++failed;
      std::fprintf(stderr, "client %d: %s: %s\n", c, to_string(out.final_status.status).data(), out.final_status.message.c_str());
      continue;
    }
    if (!have_solution0 || exec_total_ms < 0) {
      ++missing;
      continue;
    }
    const double delay = ms(received - sent) - (exec_total_ms + elapsed_ms);
    delays.push_back(delay);
    if (verbose) {
      std::printf("client %d: request %s: ACCEPTED received %.1f ms after sending; solution 0 found %.1f ms after the "
                  "request, received %.1f ms after it was found\n",
                  c, h.request_id().c_str(), accepted_ms, exec_total_ms + elapsed_ms, delay);
    }
  }
  const auto within = std::count_if(delays.begin(), delays.end(), [](double d) { return d <= 5.0; });
  std::printf("fresh-clients: n=%d failed=%d missing_solution0=%d dropped=%llu delay_ms p50=%.2f p90=%.2f p99=%.2f max=%.2f "
              "within_5ms=%ld\n",
              clients, failed, missing, static_cast<unsigned long long>(dropped), cli_support::percentile(delays, 0.5),
              cli_support::percentile(delays, 0.9), cli_support::percentile(delays, 0.99), cli_support::percentile(delays, 1.0), static_cast<long>(within));
  daemon.terminate(std::chrono::seconds(10));
  if (log_level == "warn") {
    daemon.remove_files();
  } else {
    std::printf("fresh-clients: the daemon's log is %s/bighad.log\n", daemon.dir().c_str());
  }
  return failed + missing > 0 ? 1 : 0;
}
