#pragma once
// bigha-soak's options, the daemon configuration it runs, and small measuring helpers.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "bigha/cli_support/process.hpp"
#include "bigha/cli_support/stats.hpp"

#ifndef BIGHA_BIGHAD_PATH
#define BIGHA_BIGHAD_PATH "bighad"
#endif

namespace bigha::soak {

using Clock = std::chrono::steady_clock;

struct Options {
  double duration_s = 30;
  int clients = 8;
  std::string bighad = BIGHA_BIGHAD_PATH;
  int domain_id = -1;
  uint64_t seed = 1;
  double warmup_s = -1;
  int slots = 2;
  int queue_bound = 16;
  bool keep_log = false;
  double max_rss_growth_pct = 5.0;
};

double ms_between(Clock::time_point a, Clock::time_point b);
// The p-quantile (0..1) of `v` by the nearest-rank method; 0 for none.
using cli_support::percentile;  // bigha/cli_support/stats.hpp
// The resident set of process `pid` in KiB (VmRSS); -1 when unknown.
using cli_support::rss_kib;  // bigha/cli_support/process.hpp
// The daemon under test: a child process (tests/support/child_daemon.hpp) on this configuration.
std::string daemon_config(const Options& o);

}  // namespace bigha::soak
