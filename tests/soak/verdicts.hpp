#pragma once
// The soak's verdicts on what the monitor saw: per request, one terminal status, no solution after
// it, the expected rejection code; and the daemon's memory growth and sanitizer reports.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tracker.hpp"

namespace bigha::soak {

struct Verdicts {
  uint64_t requests = 0, terminal = 0, lost = 0, duplicated = 0, late = 0, after_terminal = 0, wrong_code = 0, timed_out = 0;
  uint64_t expansions = 0;  // in requests that ran to their end
  std::map<std::string, uint64_t> by_status;
  std::vector<double> accepted_ms, first_ms;
  std::vector<std::string> problems;  // the first 12
};
Verdicts tally(const std::map<std::string, Track>& tracks);

// Growth after warm-up, percent: the median of the last quarter of the samples against the median of
// the first quarter (single samples swing by a few percent as map snapshots come and go); 0 for
// fewer than 4 samples.
double rss_growth_pct(const std::vector<long>& rss_after_warmup);

// The reports of ThreadSanitizer, AddressSanitizer, UBSan and LeakSanitizer in a log.
uint64_t sanitizer_reports(const std::string& log);

}  // namespace bigha::soak
