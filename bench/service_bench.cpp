// Figures of the planning service (a benchmark, not a test): starts its own bighad and measures
//   1. latency request -> ACCEPTED and -> first solution, against the same plan in-process;
//   2. sustained requests/s with 4 clients;
//   3. time to publish and apply a 1000 x 1000 two-layer map;
//   4. the daemon's resident memory after 10,000 requests.
// usage: bigha_service_bench [--bighad PATH] [--requests N] [--domain-id N] [--rss-only]   (default domain 170)
//        bigha_service_bench --security DIR_ROOT [--requests N] [--bighad PATH] [--domain-id N]
//   --rss-only: only part 4, printing RSS and requests/s every 1,000 requests (the memory check)
//   --security: only the cost of secure mode (DDS Security): a plain daemon on domain N and a secure
//     one on N+1 (DIR_ROOT/daemon; the client uses DIR_ROOT/planner, as scripts/make_security_ca.sh
//     makes them), N requests (default 200) to each, interleaved, request -> ACCEPTED and -> first
//     solution, and the ratio secure / plain.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bigha/cli_support/app.hpp"
#include "bigha/cli_support/process.hpp"
#include "bigha/client/client.hpp"
#include "bigha/core/map_generator.hpp"
#include "bigha/core/planner.hpp"

#ifndef BIGHA_BIGHAD_PATH
#define BIGHA_BIGHAD_PATH "bighad"
#endif

using namespace bigha;
using Clock = std::chrono::steady_clock;

namespace {

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

struct Stats {
  double median = 0, p90 = 0, max = 0;
};
Stats stats_of(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, v.size() * 9 / 10)];
  s.max = v.back();
  return s;
}

using cli_support::rss_kib;

pid_t start_daemon(const std::string& path, int domain, const std::string& config_path, const std::string& security_dir = "") {
  const std::string domain_text = std::to_string(domain);
  std::vector<const char*> args = {path.c_str(), "--config", config_path.c_str(), "--domain-id", domain_text.c_str(),
                                   "--log-level", "warn"};
  if (!security_dir.empty()) {
    args.push_back("--security");
    args.push_back(security_dir.c_str());
  }
  args.push_back(nullptr);
  const std::string log = "/tmp/bigha_service_bench_bighad" + std::string(security_dir.empty() ? "" : "_secure") + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    execv(path.c_str(), const_cast<char* const*>(args.data()));
    _exit(127);
  }
  return pid;
}

void stop_daemon(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
}

PlanRequest demo_request(uint64_t expansions) {
  const DemoProblem demo = city_demo_problem(7);
  PlanRequest r;
  r.daemon_schedule = true;  // the daemon's choice (threads), as the figures were measured
  r.map_id = "city";
  r.problem.model = "kinematic_car";
  r.problem.start = demo.start;
  r.problem.goal = demo.goal;
  r.options.max_expansions_per_direction = expansions;
  r.options.deadline_ms = 20000;
  return r;
}

// One request through the daemon: milliseconds to ACCEPTED, to the first solution (-1: none) and to
// the terminal status.
struct RequestTimes {
  double accepted = 0, first_solution = -1, done = 0;
};
RequestTimes time_request(Client& client, const PlanRequest& r) {
  std::atomic<int64_t> t_accepted{0}, t_first{0};
  const auto t0 = Clock::now();
  PlanHandle h = client.plan(
      r, [&](const Solution&) {
        int64_t zero = 0;
        t_first.compare_exchange_strong(zero, (Clock::now() - t0).count());
      },
      [&](const StatusUpdate& u) {
        if (u.status == RequestStatus::kAccepted) t_accepted = (Clock::now() - t0).count();
      });
  h.wait();
  RequestTimes t;
  t.done = ms_between(t0, Clock::now());
  t.accepted = std::chrono::duration<double, std::milli>(Clock::duration(t_accepted.load())).count();
  if (t_first.load() != 0) t.first_solution = std::chrono::duration<double, std::milli>(Clock::duration(t_first.load())).count();
  return t;
}

struct LatencySeries {
  std::vector<double> accepted, first_solution;
  void add(const RequestTimes& t) {
    accepted.push_back(t.accepted);
    if (t.first_solution >= 0) first_solution.push_back(t.first_solution);
  }
};

// max_memory_mb: paths of up to 100,000 states make a secure daemon reserve ~1.9 GB for its
// per-identity answer histories (service/memory_budget.cpp), more than the default 2048 MB leaves.
const char* kBenchConfig =
    "name: \"bench\" pool: \"default\" slots: 2 queue_bound: 64\n"
    "limits { max_map_cells: 4194304 max_maps: 8 max_path_states: 100000 max_expansions: 5000000 "
    "max_deadline_ms: 60000 max_id_length: 64 max_memory_mb: 4096 }\n"
    "defaults { max_expansions_per_direction: 50000 deadline_ms: 20000 }\n"
    "builtin_maps { id: \"city\" generated: \"city\" resolution_m: 0.1 seed: 7 }\n"
    "status_period_s: 1.0 log_level: \"warn\"\n";

// The cost of secure mode: the same requests to a plain and a secure daemon, interleaved so that a
// change of the machine's load hits both alike.
int security_overhead(const std::string& bighad, const std::string& config_path, int domain, const std::string& root,
                      int requests) {
  const pid_t plain_daemon = start_daemon(bighad, domain, config_path);
  const pid_t secure_daemon = start_daemon(bighad, domain + 1, config_path, root + "/daemon");
  int rc = 0;
  try {
    ClientOptions plain_options;
    plain_options.domain_id = domain;
    plain_options.discovery_timeout_s = 30;
    ClientOptions secure_options = plain_options;
    secure_options.domain_id = domain + 1;
    secure_options.security_dir = root + "/planner";
    Client plain(plain_options);
    Client secure(secure_options);
    if (plain.daemons(30).empty()) throw ClientError("the plain bighad did not come up");
    if (secure.daemons(30).empty()) {
      throw ClientError("the secure bighad did not come up (see /tmp/bigha_service_bench_bighad_secure.log)");
    }
    const PlanRequest r = demo_request(2000);
    for (int i = 0; i < 10; ++i) {  // warm-up: endpoints matched, keys exchanged, caches filled
      time_request(plain, r);
      time_request(secure, r);
    }
    LatencySeries p, q;
    for (int i = 0; i < requests; ++i) {
      p.add(time_request(plain, r));
      q.add(time_request(secure, r));
    }
    std::printf("DDS Security overhead: %d requests to each daemon, interleaved (city demo, 2000 expansions per direction)\n",
                requests);
    std::printf("  secure: '%s' (PKI-DH, Access-Permissions, AES-GCM-GMAC; discovery, liveliness, RTPS and data encrypted)\n",
                secure.security_subject().c_str());
    std::printf("                             plain median / p90   secure median / p90   ratio median / p90\n");
    auto row = [](const char* what, const std::vector<double>& a, const std::vector<double>& b) {
      const Stats x = stats_of(a), y = stats_of(b);
      std::printf("  %-25s %8.3f %8.3f ms     %8.3f %8.3f ms      %6.2f %6.2f\n", what, x.median, x.p90, y.median, y.p90,
                  y.median / x.median, y.p90 / x.p90);
    };
    row("request -> ACCEPTED", p.accepted, q.accepted);
    row("request -> first solution", p.first_solution, q.first_solution);
    std::printf("  requests without a solution: plain %zu, secure %zu\n", p.accepted.size() - p.first_solution.size(),
                q.accepted.size() - q.first_solution.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "service_bench: %s\n", e.what());
    rc = 1;
  }
  stop_daemon(plain_daemon);
  stop_daemon(secure_daemon);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::string bighad = BIGHA_BIGHAD_PATH;
  int requests_for_rss = 10000;
  int domain = 170;
  bool rss_only = false;
  std::string security_root;
  int requests_for_security = 200;
  namespace cs = bigha::cli_support;
  CLI::App app{"bigha_service_bench: latency, memory and secure-mode overhead of a real bighad", "bigha_service_bench"};
  cs::set_common_options(app);
  app.footer("Exit status: 0 done, 1 a measurement failed (daemon, client or expectation), 2 usage.");
  app.add_option("--bighad", bighad, "the daemon to measure")->capture_default_str();
  CLI::Option* requests = app.add_option("--requests", requests_for_rss, "requests for the memory run (and the secure-mode run)")
      ->check(cs::count("requests"))->capture_default_str();
  app.add_option("--domain-id", domain, "DDS domain of the measured daemon")->check(cs::domain_id())->capture_default_str();
  app.add_flag("--rss-only", rss_only, "only the memory run");
  app.add_option("--security", security_root, "measure secure mode with the test PKI in this folder");
  if (auto status = cs::parse(app, argc, argv)) return *status;
  if (requests->count() > 0) requests_for_security = requests_for_rss;
  if (!security_root.empty()) security_root = std::filesystem::absolute(security_root).string();
  const std::string config_path = "/tmp/bigha_service_bench.pbtxt";
  std::ofstream(config_path) << kBenchConfig;
  std::system("fastdds shm clean >/dev/null 2>&1");
  if (!security_root.empty()) {
    const int rc = security_overhead(bighad, config_path, domain, security_root, requests_for_security);
    std::system("fastdds shm clean >/dev/null 2>&1");
    return rc;
  }
  const pid_t daemon = start_daemon(bighad, domain, config_path);
  int rc = 0;
  try {
    ClientOptions options;
    options.domain_id = domain;
    options.discovery_timeout_s = 30;
    Client client(options);
    if (client.daemons(30).empty()) throw ClientError("bighad did not come up");
    std::printf("bighad pid %d on domain %d, RSS at start %ld KiB\n", daemon, domain, rss_kib(daemon));

    // 1. Latency, against the same plan in-process (threads schedule, as the daemon plans).
    if (!rss_only) {
      const PlanRequest r = demo_request(50000);
      const MapSnapshotPtr map = MapSnapshot::build(generate_city_map(7), "city", 1);
      PlanOptions o = r.options;
      o.schedule = Schedule::kThreads;
      std::vector<double> inproc_first, done;
      for (int i = 0; i < 20; ++i) {
        const auto t0 = Clock::now();
        double first = -1;
        plan(map, r.problem, o, [&](const PlanSolutionEvent&) {
          if (first < 0) first = ms_between(t0, Clock::now());
        });
        inproc_first.push_back(first);
      }
      LatencySeries series;
      for (int i = 0; i < 20; ++i) {
        const RequestTimes t = time_request(client, r);
        series.add(t);
        done.push_back(t.done);
      }
      const Stats a = stats_of(series.accepted), f = stats_of(series.first_solution), p = stats_of(inproc_first),
                  d = stats_of(done);
      std::printf("latency (20 requests, city demo, median / p90 / max ms):\n");
      std::printf("  request -> ACCEPTED        %8.2f %8.2f %8.2f\n", a.median, a.p90, a.max);
      std::printf("  request -> first solution  %8.2f %8.2f %8.2f\n", f.median, f.p90, f.max);
      std::printf("  in-process first solution  %8.2f %8.2f %8.2f\n", p.median, p.p90, p.max);
      std::printf("  request -> terminal status %8.2f %8.2f %8.2f\n", d.median, d.p90, d.max);
    }

    // 2. Sustained requests/s with 4 clients (small budget: the service's overhead, not the search).
    if (!rss_only) {
      std::atomic<int> completed{0}, failed{0};
      const auto until = Clock::now() + std::chrono::seconds(10);
      std::vector<std::thread> threads;
      const auto t0 = Clock::now();
      for (int c = 0; c < 4; ++c) {
        threads.emplace_back([&] {
          ClientOptions o;
          o.domain_id = domain;
          Client mine(o);
          mine.daemons(10);
          while (Clock::now() < until) {
            const PlanOutcome& out = mine.plan(demo_request(2000)).wait();
            (is_terminal(out.final_status.status) && out.final_status.status != RequestStatus::kTimedOut ? completed : failed)++;
          }
        });
      }
      for (auto& t : threads) t.join();
      const double s = ms_between(t0, Clock::now()) / 1000;
      std::printf("sustained: %d requests in %.1f s with 4 clients = %.1f requests/s (%d timed out)\n", completed.load(), s,
                  completed / s, failed.load());
    }

    // 3. A 1000 x 1000 map with traversability and elevation: publish -> the daemon reports it.
    if (!rss_only) {
      GridMap map;
      map.width = map.height = 1000;
      map.resolution_m = 0.1;
      map.traversability.assign(1000 * 1000, 255);
      map.elevation_m.assign(1000 * 1000, 0.0f);
      for (int i = 0; i < 1000; ++i) map.traversability[map.index(i, 500)] = (i % 100 < 90) ? 0 : 255;
      std::vector<double> publish_ms, apply_ms;
      for (int i = 0; i < 10; ++i) {
        map.elevation_m[static_cast<std::size_t>(i)] = static_cast<float>(i);
        const auto t0 = Clock::now();
        const uint64_t v = client.publish_map("big", map, 0, /*wait_for_ack=*/true);
        const auto t1 = Clock::now();
        if (!client.wait_for_map_version("big", v, 10)) throw ClientError("the daemon never applied the big map");
        publish_ms.push_back(ms_between(t0, t1));
        apply_ms.push_back(ms_between(t0, Clock::now()));
      }
      const Stats p = stats_of(publish_ms), a = stats_of(apply_ms);
      std::printf("1000 x 1000 two-layer map (5 MB, 10 times, median / max ms): published and acknowledged %.1f / %.1f, "
                  "applied (snapshot with distance field built, reported) %.1f / %.1f\n",
                  p.median, p.max, a.median, a.max);
    }

    // 4. RSS after many requests.
    {
      const long before = rss_kib(daemon);
      std::atomic<int> sent{0};
      std::vector<std::thread> threads;
      const auto t0 = Clock::now();
      std::mutex window_mutex;
      Clock::time_point window_start = t0;
      for (int c = 0; c < 4; ++c) {
        threads.emplace_back([&] {
          ClientOptions o;
          o.domain_id = domain;
          Client mine(o);
          mine.daemons(10);
          while (true) {
            const int n = sent++;
            if (n >= requests_for_rss) break;
            const int every = rss_only ? 1000 : 2500;
            if (n > 0 && n % every == 0) {
              std::lock_guard lock(window_mutex);
              const auto now = Clock::now();
              std::printf("  after %5d requests: RSS %ld KiB, %.0f requests/s over the last %d\n", n, rss_kib(daemon),
                          every / (ms_between(window_start, now) / 1000), every);
              window_start = now;
            }
            mine.plan(demo_request(200)).wait();
          }
        });
      }
      for (auto& t : threads) t.join();
      std::this_thread::sleep_for(std::chrono::seconds(2));  // let the last statuses be acknowledged
      std::printf("RSS: %ld KiB before, %ld KiB after %d more requests (%.1f s)\n", before, rss_kib(daemon),
                  requests_for_rss, ms_between(t0, Clock::now()) / 1000);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "service_bench: %s\n", e.what());
    rc = 1;
  }
  stop_daemon(daemon);
  std::system("fastdds shm clean >/dev/null 2>&1");
  return rc;
}
