#include "verdicts.hpp"

#include <algorithm>

#include "bigha/wire/status_names.hpp"

namespace bigha::soak {


Verdicts tally(const std::map<std::string, Track>& tracks) {
  Verdicts v;
  v.requests = tracks.size();
  auto problem = [&](const std::string& text) {
    if (v.problems.size() < 12) v.problems.push_back(text);
  };
  for (const auto& [id, t] : tracks) {
    if (t.client_timed_out) ++v.timed_out;
    if (t.terminal_count == 0) {
      ++v.lost;
      problem("request " + id + ": no terminal status" + (t.client_timed_out ? " (the client timed out)" : ""));
      continue;
    }
    ++v.terminal;
    if (t.terminal_count > 1) {
      ++v.duplicated;
      problem("request " + id + ": " + std::to_string(t.terminal_count) + " terminal statuses");
    }
    if (t.status_after_terminal) ++v.after_terminal;
    for (uint32_t seq : t.solution_sequences) {
      if (seq >= t.final_solutions) {
        ++v.late;
        problem("request " + id + ": solution " + std::to_string(seq) + " after a terminal status that counted " +
                std::to_string(t.final_solutions));
      }
    }
    ++v.by_status[wire::status_kind_name(t.terminal)];
    v.expansions += t.expansions;
    if (t.invalid && !(t.terminal == wire::REJECTED && t.code == t.expected_code)) {
      ++v.wrong_code;
      problem("request " + id + " (" + t.kind + "): expected REJECTED with code " + std::to_string(t.expected_code) +
              ", got " + wire::status_kind_name(t.terminal) + " code " + std::to_string(t.code) + ": " + t.message);
    }
    if (t.accepted_ms >= 0) v.accepted_ms.push_back(t.accepted_ms);
    if (t.first_solution_ms >= 0) v.first_ms.push_back(t.first_solution_ms);
  }
  return v;
}

double rss_growth_pct(const std::vector<long>& rss_after_warmup) {
  if (rss_after_warmup.size() < 4) return 0;
  const std::size_t q = rss_after_warmup.size() / 4;
  auto median = [](std::vector<long> v) {
    std::sort(v.begin(), v.end());
    return static_cast<double>(v[v.size() / 2]);
  };
  const double first = median({rss_after_warmup.begin(), rss_after_warmup.begin() + static_cast<std::ptrdiff_t>(q)});
  const double last = median({rss_after_warmup.end() - static_cast<std::ptrdiff_t>(q), rss_after_warmup.end()});
  return 100.0 * (last - first) / first;
}

uint64_t sanitizer_reports(const std::string& log) {
  uint64_t reports = 0;
  for (const char* marker : {"WARNING: ThreadSanitizer", "ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer"}) {
    for (std::size_t p = log.find(marker); p != std::string::npos; p = log.find(marker, p + 1)) ++reports;
  }
  return reports;
}

}  // namespace bigha::soak
