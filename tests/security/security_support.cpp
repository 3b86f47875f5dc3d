#include "security_support.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <thread>

namespace bigha::security_test {

std::string daemon_config(const std::string& name, int slots, int queue_bound, const std::string& limits, const std::string& extra) {
  std::ostringstream c;
  c << "name: \"" << name << "\"\npool: \"default\"\nslots: " << slots << "\nqueue_bound: " << queue_bound << "\n"
    << "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 5000000 "
       "max_deadline_ms: 60000 max_id_length: 64 "
    << limits << " }\n"
    << "builtin_maps { id: \"city\" generated: \"city\" resolution_m: 0.1 seed: 7 }\n"
    << "status_period_s: 0.25\nlog_level: \"info\"\n"
    << extra;
  return c.str();
}

DaemonInfo fresh_status(const Client& observer, const std::string& name, double timeout_s) {
  // A status reports its uptime: wait for one that started after now.
  double first_uptime = -1;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& d : observer.daemons(0.2)) {
      if (d.name != name) continue;
      if (first_uptime < 0) first_uptime = d.uptime_s;
      else if (d.uptime_s > first_uptime + 0.3) return d;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "no fresh status of daemon " << name << " within " << timeout_s << " s";
  return {};
}

bool lists_refusal(const DaemonInfo& d, const std::string& needle, const std::string& peer) {
  for (const auto& r : d.refusals) {
    if (r.reason.find(needle) != std::string::npos && (peer.empty() || r.peer == peer)) return true;
  }
  return false;
}

bool lists_map_rejection(const DaemonInfo& d, const std::string& map_id, const std::string& needle, const std::string& publisher) {
  for (const auto& r : d.map_rejections) {
    if (r.map_id == map_id && r.reason.find(needle) != std::string::npos && (publisher.empty() || r.publisher == publisher)) {
      return true;
    }
  }
  return false;
}

void expect_served_once(const PlanOutcome& o) {
  EXPECT_EQ(o.final_status.status, RequestStatus::kSucceeded) << o.final_status.message;
  int terminal = 0;
  for (RequestStatus s : o.statuses) terminal += is_terminal(s) ? 1 : 0;
  EXPECT_EQ(terminal, 1) << "exactly one terminal status";
  EXPECT_FALSE(o.solutions.empty());
  EXPECT_EQ(o.solutions_after_terminal, 0u);
  for (const auto& s : o.solutions) EXPECT_GT(s.path.size(), 2u) << "a real path, not a forged stub";
}

PlanRequest quick_request() {
  PlanRequest r = itest::city_request();
  r.options.max_expansions_per_direction = 20000;
  return r;
}

void reach_spy(Client& victim, const RequestSpy& spy) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    PlanHandle probe = victim.plan(quick_request());
    bool read = true;
    try {
      spy.await(probe.request_id(), std::chrono::seconds(1));
    } catch (const std::runtime_error&) {
      read = false;
    }
    probe.wait();
    if (read) return;
  }
  throw std::runtime_error("the spy read none of 20 probe requests of the victim");
}

}  // namespace bigha::security_test
