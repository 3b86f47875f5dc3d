#include "run.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "bigha/wire/participant.hpp"
#include "child_daemon.hpp"
#include "load.hpp"
#include "monitor.hpp"
#include "moving_map.hpp"
#include "path_checker.hpp"
#include "tracker.hpp"
#include "verdicts.hpp"

namespace bigha::soak {

int run(const Options& o) {
  const int domain = o.domain_id >= 0 ? o.domain_id : wire::domain_id_from_env(190);
  if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
  }
  const MovingMap map(o.seed);
  const std::vector<Pose> poses = sample_poses(map);
  if (poses.size() < 4) throw std::runtime_error("too few free poses on the soak map");
  const std::vector<InvalidKind> invalid = invalid_kinds(map);

  Tracker tracker;
  VersionStore versions(map);
  PathChecker checker(versions);
  support::ChildDaemon daemon(o.bighad, daemon_config(o), domain, "bigha_soak");
  std::printf("soak: bighad pid %d on DDS domain %d, %d clients, %.0f s, %zu start/goal poses, %zu invalid kinds\n",
              daemon.pid(), domain, o.clients, o.duration_s, poses.size(), invalid.size());
  Monitor monitor(domain, tracker, checker);

  Shared sh{o, map, poses, invalid, tracker, domain, {}, {}, {}, {}, {}, {}};
  std::atomic<bool> stop_publisher{false};
  std::atomic<uint64_t> published{0}, publish_errors{0};
  // The publisher first: the clients' requests name its map.
  std::thread publisher([&] { publisher_loop(sh, versions, stop_publisher, published, publish_errors); });
  {
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (published == 0 && publish_errors == 0 && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  bool setup_ok = published > 0 && monitor.wait_matched(20);
  if (!setup_ok) std::fprintf(stderr, "soak: the daemon did not take the map or the monitor found no daemon\n");

  monitor.start_counting();
  const auto t0 = Clock::now();
  sh.end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  const double warmup_s = o.warmup_s >= 0 ? o.warmup_s : std::min(120.0, o.duration_s / 3);
  std::vector<std::thread> clients;
  if (setup_ok) {
    for (int i = 0; i < o.clients; ++i) clients.emplace_back([&sh, i] { client_loop(sh, i); });
  }

  // Sample the daemon's memory once a second while the load runs.
  long rss_warm = -1, rss_last = -1, rss_max = -1;
  std::vector<long> rss_after_warmup;
  bool crashed = false;
  std::vector<std::pair<double, long>> rss_series;
  while (setup_ok && Clock::now() < sh.end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    if (!daemon.alive()) {
      crashed = true;
      break;
    }
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    const long rss = rss_kib(daemon.pid());
    if (rss_series.empty() || t - rss_series.back().first >= 1.0) rss_series.emplace_back(t, rss);
    if (t >= warmup_s) {
      rss_after_warmup.push_back(rss);
      if (rss_warm < 0) rss_warm = rss;
      rss_last = rss;
      rss_max = std::max(rss_max, rss);
    }
  }
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto& t : clients) t.join();
  // Once more than a status period after the load, so the last period is counted.
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const double daemon_expansions = monitor.stop_counting();
  stop_publisher = true;
  publisher.join();
  // Let the last statuses and solutions reach the monitor: as long as it takes, within a bound that a
  // sanitized daemon on a loaded host meets (a request without an answer after a minute is lost).
  {
    const auto until = Clock::now() + std::chrono::seconds(60);
    while (tracker.pending() > 0 && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  if (!crashed && !daemon.alive()) crashed = true;
  // SIGTERM, then SIGKILL after 30 s (a sanitized daemon flushing its reports on a loaded host needs more
  // than an idle one's fraction of a second; a daemon that hangs on shutdown still fails).
  const int exit_code = crashed ? -1 : daemon.terminate(std::chrono::seconds(30));
  monitor.stop();
  checker.stop();
  if (exit_code != 0) crashed = true;

  const Verdicts v = tally(tracker.snapshot());
  const double growth_pct = rss_growth_pct(rss_after_warmup);
  const std::string log = daemon.log();
  const uint64_t sanitizer_reports = soak::sanitizer_reports(log);

  std::printf("soak: %.1f s of load, %llu requests sent (%.1f/s), %llu invalid, %llu cancels, %llu map updates published\n",
              load_s, static_cast<unsigned long long>(sh.sent.load()), static_cast<double>(sh.sent.load()) / load_s,
              static_cast<unsigned long long>(sh.invalid_sent.load()), static_cast<unsigned long long>(sh.cancels.load()),
              static_cast<unsigned long long>(published.load()));
  std::printf("soak: terminal statuses:");
  for (const auto& [name, n] : v.by_status) std::printf(" %s=%llu", name.c_str(), static_cast<unsigned long long>(n));
  std::printf("\n");
  std::printf("soak: latency to ACCEPTED (or REJECTED)  p50 %.2f ms  p99 %.2f ms  (%zu requests)\n",
              percentile(v.accepted_ms, 0.5), percentile(v.accepted_ms, 0.99), v.accepted_ms.size());
  std::printf("soak: latency to first solution          p50 %.2f ms  p99 %.2f ms  (%zu requests)\n",
              percentile(v.first_ms, 0.5), percentile(v.first_ms, 0.99), v.first_ms.size());
  std::printf("soak: %.0f expansions/s (daemon), %.0f expansions/s in requests that ran to their end; %llu paths checked, "
              "%llu invalid, %llu on unknown versions\n",
              daemon_expansions / load_s, static_cast<double>(v.expansions) / load_s, static_cast<unsigned long long>(checker.checked()),
              static_cast<unsigned long long>(checker.invalid()), static_cast<unsigned long long>(checker.unknown_version()));
  std::printf("soak: daemon RSS %ld KiB after %.0f s warm-up, %ld KiB at the end, %ld KiB at most; growth %.2f%% "
              "(median of the last quarter against the first quarter after warm-up)\n",
              rss_warm, warmup_s, rss_last, rss_max, growth_pct);
  std::printf("soak: RSS series (s:KiB):");
  const std::size_t step = std::max<std::size_t>(1, rss_series.size() / 15);
  for (std::size_t i = 0; i < rss_series.size(); i += step) std::printf(" %.0f:%ld", rss_series[i].first, rss_series[i].second);
  std::printf("\n");
  std::printf("soak: client errors %llu, client time-outs %llu, statuses after a terminal one %llu, wrong rejection codes %llu, "
              "samples of unknown requests %llu, daemon exit code %d, sanitizer reports %llu\n",
              static_cast<unsigned long long>(sh.client_errors.load()), static_cast<unsigned long long>(v.timed_out),
              static_cast<unsigned long long>(v.after_terminal), static_cast<unsigned long long>(v.wrong_code),
              static_cast<unsigned long long>(tracker.unknown()), exit_code, static_cast<unsigned long long>(sanitizer_reports));
  for (const auto& p : v.problems) std::printf("soak: problem: %s\n", p.c_str());
  for (const auto& p : checker.examples()) std::printf("soak: problem: %s\n", p.c_str());

  const uint64_t crashes = (crashed ? 1 : 0) + sanitizer_reports;
  const bool ok = setup_ok && sh.sent > 0 && v.lost == 0 && v.duplicated == 0 && v.late == 0 && crashes == 0 &&
                  v.after_terminal == 0 && v.wrong_code == 0 && checker.invalid() == 0 && checker.unknown_version() == 0 &&
                  sh.client_errors == 0 && publish_errors == 0 && growth_pct < o.max_rss_growth_pct && v.first_ms.size() > 0;
  if (!ok || o.keep_log) {
    std::printf("soak: daemon log kept in %s/bighad.log\n", daemon.dir().c_str());
    if (!ok) {
      // The end of the log says most about a failure.
      const std::size_t from = log.size() > 4000 ? log.size() - 4000 : 0;
      std::printf("---- end of the bighad log ----\n%s\n---- end ----\n", log.substr(from).c_str());
    }
  } else {
    daemon.remove_files();
  }
  std::printf("soak: requests=%llu terminal=%llu lost=%llu duplicated=%llu late_solutions=%llu crashes=%llu "
              "rss_growth_pct=%.2f p99_first_solution_ms=%.1f\n",
              static_cast<unsigned long long>(v.requests), static_cast<unsigned long long>(v.terminal),
              static_cast<unsigned long long>(v.lost), static_cast<unsigned long long>(v.duplicated),
              static_cast<unsigned long long>(v.late), static_cast<unsigned long long>(crashes), growth_pct,
              percentile(v.first_ms, 0.99));
  if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
  }
  return ok ? 0 : 1;
}

}  // namespace bigha::soak
