#include "soak_options.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace bigha::soak {

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string daemon_config(const Options& o) {
  std::ostringstream c;
  c << "name: \"soak\" pool: \"default\" slots: " << o.slots << " queue_bound: " << o.queue_bound << "\n"
    << "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 1000000 "
       "max_deadline_ms: 10000 max_id_length: 128 "
       // The soak checks lifecycles and validation codes, not the rate limiter (tests/service and
       // integration.fairness do): limits far above the soak's 25 Hz per client, so that samples a
       // stalled daemon thread receives in a bunch are not refused for a rate the client never sent.
       // Limits count processes and the soak's clients share this one: they stand for separate
       // processes, so the process may hold every slot and the whole queue.
       "max_requests_per_s_per_client: 1000 max_request_burst_per_client: 1000 max_queued_per_client: "
    << o.slots + o.queue_bound << " max_running_per_client: " << o.slots << " }\n"
    << "vehicles { builtin: \"long_wheelbase_car\" } vehicles { builtin: \"hovercraft\" }\n"
    << "status_period_s: 0.5 log_level: \"info\" participant_lease_s: " << kSoakLeaseS << "\n";
  return c.str();
}

}  // namespace bigha::soak
