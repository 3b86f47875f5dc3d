// A flooding peer in a process of its own. Limits count processes (wire::process_account), so a
// test whose flood must not share the victim's limits runs the flood here, started by
// support::ChildDaemon (stdout goes to its log; the domain is $BIGHA_DOMAIN_ID):
//
//   bigha_flood_process --domain-id N participants DAEMON P M
//       P participants of this one process, each writing M heavy city requests at once (ids
//       "flood-<participant>-<i>"); prints "ACCOUNT <its process account>", then "FLOODED <P*M>", and
//       stays (its requests keep their slots) until SIGTERM.
//   bigha_flood_process --domain-id N ids K DAEMON
//       flood peer K of tests/security/test_id_flood.cpp: 2000 distinct-id requests (half with a
//       600-character model, refused by its bound), 2000 cancels of unknown ids, 200 daemon names;
//       prints "FLOODING" when its writers matched, "FLOODED 2000" when it is done, and exits 2 s
//       later (delivered before the peer leaves).
//   bigha_flood_process --domain-id N client DAEMON
//       a bigha client planning heavy requests about 1,000 times a second (prints "FLOODING" as it
//       starts) until SIGTERM; then waits for every answer (30 s each at most) and prints
//       "FLOOD sent=S refused=R rate_named=N timed_out=T hung=H".
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bigha/wire/topics.hpp"
#include "daemon_process.hpp"
#include "hostile_peer.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_term(int) { g_stop = 1; }

int participants(const std::string& daemon, int n, int m) {
  std::vector<std::unique_ptr<HostilePeer>> peers;
  const PlanRequest city = itest::city_request();
  for (int p = 0; p < n; ++p) {
    peers.push_back(std::make_unique<HostilePeer>(itest::test_domain_id(), "flood-" + std::to_string(p)));
  }
  if (!peers.empty()) std::printf("ACCOUNT %s\n", peers[0]->account().c_str());
  for (auto& peer : peers) {
    if (!peer->wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(30))) {
      std::printf("ERROR no request reader matched\n");
      return 1;
    }
  }
  int sent = 0;
  for (int p = 0; p < n; ++p) {
    for (int i = 0; i < m; ++i) {
      RawRequest r;
      r.request_id = "flood-" + std::to_string(p) + "-" + std::to_string(i);
      r.target_daemon = daemon;
      r.start = city.problem.start;
      r.goal = city.problem.goal;
      r.max_expansions_per_direction = 200000;  // holds a slot for seconds
      sent += peers[p]->send(wire::kPlanRequestTopic, r.encode()) ? 1 : 0;
    }
  }
  std::printf("FLOODED %d\n", sent);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

int ids(int k, const std::string& daemon) {
  HostilePeer attacker(itest::test_domain_id(), "flood-" + std::to_string(k));
  attacker.wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(30));
  attacker.wait_matched(wire::kDaemonStatusTopic, 1, std::chrono::seconds(30));
  std::printf("FLOODING\n");
  for (int i = 0; i < 2000; ++i) {
    RawRequest r;
    r.request_id = std::to_string(k) + "-" + std::to_string(i) + std::string(50, 'i');  // 64 characters at most
    r.request_id.resize(std::min<std::size_t>(r.request_id.size(), 64));
    r.target_daemon = daemon;
    r.start = r.goal = {1, 1, 0};
    if (i % 2) r.model = std::string(600, 'x');  // refused by its bound
    attacker.send(wire::kPlanRequestTopic, r.encode());
    CdrBuilder cancel;
    // Unknown ids of 62-65 characters: 'c', the index, 60 'c's; from i = 1000 on they exceed
    // BIGHA_MAX_ID_LENGTH (64) and the guard refuses them, counted in samples_refused. (Built in
    // place: GCC 12 at -O3 reports a false -Wstringop-overflow on `"c" + std::string`, bug 105651.)
    std::string cancel_id = std::to_string(i);
    cancel_id.insert(cancel_id.begin(), 'c');
    cancel_id.append(60, 'c');
    cancel.string(cancel_id);
    attacker.send(wire::kPlanCancelTopic, cancel.bytes());
    if (i % 10 == 0) attacker.send(wire::kDaemonStatusTopic, raw_daemon_status("name-" + std::to_string(k) + "-" + std::to_string(i)));
  }
  std::printf("FLOODED 2000\n");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  return 0;
}

int client(const std::string& daemon) {
  ClientOptions o = itest::test_client_options(daemon);
  o.client_id = "flood";
  Client flooder(o);
  if (!itest::wait_for_daemon(flooder, daemon, 30)) {
    std::printf("ERROR no daemon\n");
    return 1;
  }
  PlanRequest heavy = itest::city_request();
  heavy.options.max_expansions_per_direction = 30000;
  std::vector<PlanHandle> handles;
  std::printf("FLOODING\n");
  while (!g_stop) {  // about 1,000 requests per second, far above the 50/s limit
    handles.push_back(flooder.plan(heavy));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int refused = 0, rate_named = 0, timed_out = 0, hung = 0;
  for (auto& h : handles) {
    const PlanOutcome* out = h.wait_for(std::chrono::seconds(30));
    if (out == nullptr) {
      ++hung;
      continue;
    }
    const StatusUpdate& f = out->final_status;
    if (f.status == RequestStatus::kRejected && f.code == ErrorCode::kOverCapacity) {
      ++refused;
      if (f.message.find("limits.max_requests_per_s_per_client") != std::string::npos) ++rate_named;
    } else if (f.status == RequestStatus::kTimedOut) {
      ++timed_out;
    }
  }
  std::printf("FLOOD sent=%zu refused=%d rate_named=%d timed_out=%d hung=%d\n", handles.size(), refused, rate_named,
              timed_out, hung);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::signal(SIGTERM, on_term);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() >= 2 && args[0] == "--domain-id") args.erase(args.begin(), args.begin() + 2);  // $BIGHA_DOMAIN_ID rules
  try {
    if (args.size() == 4 && args[0] == "participants") return participants(args[1], std::stoi(args[2]), std::stoi(args[3]));
    if (args.size() == 3 && args[0] == "ids") return ids(std::stoi(args[1]), args[2]);
    if (args.size() == 2 && args[0] == "client") return client(args[1]);
  } catch (const std::exception& e) {
    std::printf("ERROR %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: bigha_flood_process --domain-id N participants DAEMON P M | ids K DAEMON | client DAEMON\n");
  return 2;
}
