#include "daemon_process.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "bigha/core/map_generator.hpp"

#ifndef BIGHA_BIGHAD_PATH
#error "BIGHA_BIGHAD_PATH must name the bighad binary"
#endif

namespace bigha::itest {

int test_domain_id() {
  const char* env = std::getenv("BIGHA_DOMAIN_ID");
  if (env == nullptr || *env == '\0') {
    std::fprintf(stderr, "integration tests need BIGHA_DOMAIN_ID (CTest sets one per test)\n");
    std::abort();
  }
  return std::atoi(env);
}

void clean_shared_memory() {
  if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
    // Not fatal: the tool may be missing; stale segments only waste memory.
  }
}

std::string test_config(const std::string& name, int slots, int queue_bound, bool berlin, const std::string& pool,
                        const std::string& limits) {
  std::ostringstream c;
  c << "name: \"" << name << "\"\npool: \"" << pool << "\"\nslots: " << slots << "\nqueue_bound: " << queue_bound << "\n"
    << "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 20000 max_expansions: 5000000 "
       "max_deadline_ms: 60000 max_id_length: 48 "
    << limits << " }\n"
    << "builtin_maps { id: \"city\" generated: \"city\" resolution_m: 0.1 seed: 7 }\n";
  if (berlin) {
    c << "builtin_maps { id: \"berlin\" path: \"" << BIGHA_DATA_DIR << "/maps/street/Berlin_0_1024.map\" resolution_m: 0.1 }\n";
  }
  c << "status_period_s: 0.5\nlog_level: \"debug\"\n";
  return c.str();
}

std::string one_process_many_clients_limits(int slots, int queue_bound) {
  // Queued counts the jobs no worker has picked up yet, as the capacity check does (slots first).
  return "max_requests_per_s_per_client: 100000 max_request_burst_per_client: 100000 max_queued_per_client: " +
         std::to_string(slots + queue_bound) + " max_running_per_client: " + std::to_string(slots);
}

namespace {

std::string bighad_binary() {
  const char* override_path = std::getenv("BIGHA_TEST_BIGHAD");
  return override_path && *override_path ? override_path : BIGHA_BIGHAD_PATH;
}

}  // namespace

DaemonProcess::DaemonProcess(const std::string& config_text, std::vector<std::string> extra_args)
    : child_(bighad_binary(), config_text, test_domain_id(), "bigha_itest", extra_args) {}

int DaemonProcess::terminate(std::chrono::milliseconds timeout) {
  if (!running()) return -1;
  return child_.terminate(timeout);
}

int DaemonProcess::wait_exit(std::chrono::milliseconds timeout) { return child_.wait_exit(timeout); }

DaemonProcess::~DaemonProcess() {
  terminate();
  if (::testing::Test::HasFailure()) std::fprintf(stderr, "---- bighad log ----\n%s---- end of log ----\n", log().c_str());
  child_.remove_files();
}

FloodProcess::FloodProcess(const std::vector<std::string>& args)
    : child_(BIGHA_FLOOD_PROCESS_PATH, "", test_domain_id(), "bigha_flood", args) {}

FloodProcess::~FloodProcess() {
  child_.terminate(std::chrono::seconds(10));
  if (::testing::Test::HasFailure()) std::fprintf(stderr, "---- flood process log ----\n%s---- end of log ----\n", log().c_str());
  child_.remove_files();
}

std::string FloodProcess::wait_line(const std::string& prefix, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (true) {
    std::istringstream lines(child_.log());
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(prefix, 0) == 0) return line;
    }
    if (std::chrono::steady_clock::now() > until || !child_.alive()) return "";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

ClientOptions test_client_options(const std::string& daemon, const std::string& pool) {
  ClientOptions o;
  o.domain_id = test_domain_id();
  o.daemon = daemon;
  o.pool = pool;
  o.discovery_timeout_s = 20;
  o.answer_timeout_s = 10;
  return o;
}

bool wait_for_daemon(const Client& client, const std::string& name, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& d : client.daemons(0.2)) {
      if (name.empty() || d.name == name) return true;
    }
  }
  return false;
}

PlanRequest city_request(const std::string& map_id) {
  const DemoProblem demo = city_demo_problem(7);
  PlanRequest r;
  r.map_id = map_id;
  r.problem.model = "kinematic_car";
  r.problem.start = demo.start;
  r.problem.goal = demo.goal;
  r.options.max_expansions_per_direction = 200000;
  r.options.deadline_ms = 20000;
  return r;
}

}  // namespace bigha::itest
