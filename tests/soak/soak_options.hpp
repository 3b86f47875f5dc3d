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

// The DDS participant lease of every participant of the soak (its clients, map publisher and monitor)
// and of its daemon, seconds. Fast DDS 2.9.1 has a race (upstream, still in its master): when a peer
// leaves gracefully, the observer clears the peer's proxy while the proxy's lease timer may already be
// waiting on the discovery mutex; that timer then hits `assert(GUID_t::unknown() != ...m_guid)` in
// PDP::check_remote_participant_liveliness, and Debian's build keeps its asserts, so the observer
// aborts. A lease timer runs about once per lease, so the chance per departure is the removal's length
// over the lease: under TSan, at the soak's teardown, it happened once in about 30 runs with the 2 s
// client lease. The soak checks lifecycles, not crash detection (integration.fault_client_kill does),
// so its participants announce a lease far longer than the run's teardown. WIRE.md has the details.
constexpr double kSoakLeaseS = 60.0;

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
