#pragma once
// A real bighad process for integration tests, on the test's own DDS domain ($BIGHA_DOMAIN_ID, set
// per test by CTest), with its log in a temporary file that is printed when the test fails.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "bigha/client/client.hpp"
#include "child_daemon.hpp"

namespace bigha::itest {

// The domain id CTest gave this test (BIGHA_DOMAIN_ID); fails the process if unset.
int test_domain_id();

// Removes shared-memory segments left by killed participants (`fastdds shm clean`).
void clean_shared_memory();

// A daemon configuration (protobuf text) with the given name, slots and queue bound and the maps
// "city" (generated, seed 7) and, if berlin is set, "berlin" (the shipped Berlin_0_1024 street map);
// `limits` is added inside limits { }.
std::string test_config(const std::string& name, int slots, int queue_bound, bool berlin = false,
                        const std::string& pool = "default", const std::string& limits = "");

// Limits for tests whose clients, all in the test's one process, stand for separate processes: the
// per-process limits (rate, queue and slot shares) as wide as the daemon's capacity, so that the
// capacity, not one process's share of it, decides.
std::string one_process_many_clients_limits(int slots, int queue_bound);

class DaemonProcess {
 public:
  // Writes the configuration to a temporary file and starts bighad ($BIGHA_TEST_BIGHAD, else the
  // built one) on the test's domain.
  explicit DaemonProcess(const std::string& config_text, std::vector<std::string> extra_args = {});
  ~DaemonProcess();  // terminates it; prints its log if the test failed
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  // Sends SIGTERM and waits; returns the exit status, or -1 if it had to be killed or had already
  // ended.
  int terminate(std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // Waits until the daemon exits by itself (a start-up failure); returns its exit status, or -1 if it
  // still runs after `timeout`.
  int wait_exit(std::chrono::milliseconds timeout);
  // SIGKILL (a crash): no goodbye on DDS, shared memory segments left behind.
  void kill_hard() { child_.kill_hard(); }
  bool running() const { return child_.pid() > 0; }
  pid_t pid() const { return child_.pid(); }
  std::string log() const { return child_.log(); }

 private:
  support::ChildDaemon child_;
};

// A flooding peer in a process of its own (tests/security/flood_process.cpp, whose header lists the
// modes): limits count processes, so a flood that must not share the test's own limits runs there.
// Its output is its log; it gets SIGTERM when the test ends, however it ends.
class FloodProcess {
 public:
  explicit FloodProcess(const std::vector<std::string>& args);
  ~FloodProcess();  // prints its log if the test failed
  FloodProcess(const FloodProcess&) = delete;
  FloodProcess& operator=(const FloodProcess&) = delete;

  // The first line of its log that starts with `prefix`; "" when none came within `timeout`
  // (or the process ended without one).
  std::string wait_line(const std::string& prefix, std::chrono::milliseconds timeout);
  // SIGTERM, then waits up to `timeout`; the exit code (-1 when it had to be killed).
  int stop(std::chrono::milliseconds timeout = std::chrono::seconds(60)) { return child_.terminate(timeout); }
  // Waits for it to end by itself; the exit code, or -1 when it still runs after `timeout`.
  int wait_exit(std::chrono::milliseconds timeout) { return child_.wait_exit(timeout); }
  std::string log() const { return child_.log(); }

 private:
  support::ChildDaemon child_;
};

// Client options for tests: this test's domain, short time-outs.
ClientOptions test_client_options(const std::string& daemon = "", const std::string& pool = "default");

// Waits until `client` sees a daemon with that name (or any daemon, for an empty name).
bool wait_for_daemon(const Client& client, const std::string& name, double timeout_s);

// The city demo problem (kinematic car) with a generous budget.
PlanRequest city_request(const std::string& map_id = "city");

}  // namespace bigha::itest
