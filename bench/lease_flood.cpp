// bigha-lease-flood: how often the daemon takes a live client for dead while large maps flood the
// host (issue 12: with a 1 s liveliness lease, a live client's request was cancelled as "liveliness
// lapsed" while large maps were published). A bighad child, --clients clients with the participant
// lease --lease-s that keep long requests running, and a publisher writing full 2048 x 2048 maps with
// elevation as fast as it can. Counts the requests the daemon ended because their client was gone.
//
//   bigha-lease-flood [--duration S] [--clients N] [--lease-s S] [--domain-id N]
// Prints "lease-flood: lease_s=.. requests=.. false_dead=.. maps=.. map_mb_per_s=.." and exits 1 when a
// live client was taken for dead.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bigha/client/client.hpp"
#include "bigha/core/map_generator.hpp"
#include "child_daemon.hpp"

#ifndef BIGHA_BIGHAD_PATH
#define BIGHA_BIGHAD_PATH "bighad"
#endif

using namespace bigha;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  double duration_s = 30, lease_s = ClientOptions{}.lease_s;
  int clients = 4, domain = 193;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--duration") duration_s = std::atof(argv[i + 1]);
    else if (flag == "--clients") clients = std::atoi(argv[i + 1]);
    else if (flag == "--lease-s") lease_s = std::atof(argv[i + 1]);
    else if (flag == "--domain-id") domain = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bigha-lease-flood [--duration S] [--clients N] [--lease-s S] [--domain-id N]\n");
      return 2;
    }
  }
  std::ostringstream config;
  config << "name: \"flood\" pool: \"default\" slots: 2 queue_bound: 16\n"
         << "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 5000000 max_deadline_ms: 60000 max_id_length: 64 }\n"
         << "defaults { max_expansions_per_direction: 50000 deadline_ms: 10000 }\n"
         << "builtin_maps { id: \"city\" generated: \"city\" resolution_m: 0.1 seed: 7 }\n"
         << "status_period_s: 0.5 log_level: \"warn\"\n";
  support::ChildDaemon daemon(BIGHA_BIGHAD_PATH, config.str(), domain, "bigha_lease_flood");

  ClientOptions options;
  options.domain_id = domain;
  options.lease_s = lease_s;
  options.discovery_timeout_s = 20;
  options.answer_timeout_s = 20;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  std::atomic<int> requests{0}, false_dead{0}, other_cancels{0};
  std::atomic<uint64_t> maps{0};

  // Long requests: a goal no search reaches exactly, so each runs to its 2 s deadline.
  const DemoProblem demo = city_demo_problem(7);
  std::vector<std::thread> planners;
  for (int c = 0; c < clients; ++c) {
    planners.emplace_back([&] {
      Client client(options);
      while (Clock::now() < end) {
        PlanRequest r;
        r.map_id = "city";
        r.problem.model = "kinematic_car";
        r.problem.start = demo.start;
        r.problem.goal = demo.goal;
        r.problem.tolerance = {1e-6, 1e-6, 1e-6, 1e9};
        r.options.planner = PlannerKind::kForward;
        r.options.max_expansions_per_direction = 5000000;
        r.options.deadline_ms = 2000;
        const PlanOutcome o = client.plan(r).wait();
        ++requests;
        if (o.final_status.status == RequestStatus::kCanceled) {
          (o.final_status.message.find("client that sent it is gone") != std::string::npos ? false_dead : other_cancels)++;
          std::fprintf(stderr, "canceled: %s\n", o.final_status.message.c_str());
        }
      }
    });
  }
  // The flood: full maps at the cell limit, with elevation, as fast as they are taken.
  std::thread flood([&] {
    Client mapper(options);
    GridMap big;
    big.width = big.height = 2048;
    big.resolution_m = 0.1;
    big.traversability.assign(2048u * 2048u, 255);
    big.elevation_m.assign(big.traversability.size(), 0.0f);
    for (uint64_t v = 1; Clock::now() < end; ++v) {
      try {
        mapper.publish_map("flood-" + std::to_string(v % 2), big, 0, /*wait_for_ack=*/true);
        ++maps;
      } catch (const ClientError& e) {
        std::fprintf(stderr, "flood: %s\n", e.what());
      }
    }
  });
  for (auto& t : planners) t.join();
  flood.join();
  const double map_mb = static_cast<double>(maps) * (2048.0 * 2048.0 * 5.0) / (1024.0 * 1024.0);
  std::printf("lease-flood: lease_s=%.1f clients=%d duration_s=%.0f requests=%d false_dead=%d other_cancels=%d maps=%llu "
              "map_mb_per_s=%.0f\n",
              lease_s, clients, duration_s, requests.load(), false_dead.load(), other_cancels.load(),
              static_cast<unsigned long long>(maps.load()), map_mb / duration_s);
  daemon.terminate(std::chrono::seconds(10));
  daemon.remove_files();
  return false_dead > 0 ? 1 : 0;
}
