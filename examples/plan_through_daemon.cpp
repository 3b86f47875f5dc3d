// Plans through a running bighad with bigha::client: the daemon's built-in "city" map, the same
// problem as plan_in_process, every anytime solution printed as it arrives. The DDS domain is
// $BIGHA_DOMAIN_ID (else 0); start a daemon first: bighad &
#include <cstdio>

#include "bigha/client/client.hpp"
#include "bigha/core/map_generator.hpp"

int main() {
  const bigha::DemoProblem demo = bigha::city_demo_problem(7);  // the daemon generates city with seed 7
  bigha::PlanRequest request;
  request.map_id = "city";
  request.problem.start = demo.start;
  request.problem.goal = demo.goal;
  request.options.max_expansions_per_direction = 20000;
  try {
    bigha::ClientOptions options;
    options.discovery_timeout_s = 15;
    bigha::Client client(options);
    bigha::PlanHandle handle = client.plan(request, [](const bigha::Solution& s) {
      std::printf("solution %u from %s: cost %.3f m, %zu states\n", s.sequence + 1, s.daemon.c_str(), s.cost, s.path.size());
    });
    const bigha::PlanOutcome& outcome = handle.wait();
    const bigha::StatusUpdate& final_status = outcome.final_status;
    std::printf("%s: %u solution(s), %.1f ms planning\n", std::string(bigha::to_string(final_status.status)).c_str(),
                final_status.solutions, final_status.planning_ms);
    return final_status.status == bigha::RequestStatus::kSucceeded ? 0 : 3;
  } catch (const bigha::ClientError& e) {
    std::fprintf(stderr, "plan_through_daemon: %s\n", e.what());
    return 4;
  }
}
