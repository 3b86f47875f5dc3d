// Issue 28: every request gets exactly one terminal status. Before: a new participant that wrote
// 1,000 requests at once got exactly 256 terminal statuses (300 at once: also 256), the rest nothing:
// the outbox kept answers of at most 256 requests per identity and dropped the others silently,
// while the answers waited for the first contact's settle. Now one account may have 4,096 requests
// with answers waiting (16,384 in all), and what does not fit is counted and reported.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>

#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {

constexpr int kBudgetMb = 800;  // a little above the least for 2 slots and the reserves (obstacle-heuristic cache included)
constexpr int kBurst = 1000;

// The request id, requester and status kind of a PlanStatus payload (little- or big-endian XCDR1).
struct SeenStatus {
  std::string request_id, requester;
  uint32_t status = 0;
  bool ok = false;
};

SeenStatus decode_status(const std::vector<uint8_t>& p) {
  SeenStatus s;
  if (p.size() < 4) return s;
  const bool little = (p[1] & 1) != 0;
  std::size_t pos = 4;
  auto u32 = [&](uint32_t& v) {
    pos = 4 + ((pos - 4 + 3) & ~std::size_t{3});
    if (pos + 4 > p.size()) return false;
    v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[pos + static_cast<std::size_t>(i)]) << (8 * (little ? i : 3 - i));
    pos += 4;
    return true;
  };
  auto string = [&](std::string& out) {
    uint32_t n = 0;
    if (!u32(n) || n == 0 || pos + n > p.size()) return false;
    out.assign(reinterpret_cast<const char*>(p.data() + pos), n - 1);
    pos += n;
    return true;
  };
  std::string daemon;
  s.ok = string(s.request_id) && string(s.requester) && string(daemon) && u32(s.status);
  return s;
}

bool terminal(uint32_t kind) { return kind >= 2; }  // SUCCEEDED, CANCELED, ABORTED, REJECTED

}  // namespace

TEST(HostileBurst, AThousandRequestsAtOnceGetAThousandTerminalAnswers) {
  itest::DaemonProcess daemon(daemon_config("burst", 2, 8, "max_memory_mb: " + std::to_string(kBudgetMb)));
  Client observer(itest::test_client_options());
  ASSERT_TRUE(itest::wait_for_daemon(observer, "burst", 30));
  HostilePeer peer(itest::test_domain_id(), "burster");
  std::mutex mutex;
  std::map<std::string, std::map<uint32_t, int>> seen;  // request id -> status kind -> count
  int foreign = 0, undecoded = 0;
  peer.read(wire::kPlanStatusTopic, [&](const std::vector<uint8_t>& payload, const HostilePeer::Info&) {
    const SeenStatus s = decode_status(payload);
    std::lock_guard lock(mutex);
    if (!s.ok) {
      ++undecoded;
    } else if (s.requester != peer.identity()) {
      ++foreign;
    } else {
      ++seen[s.request_id][s.status];
    }
  });
  ASSERT_TRUE(peer.wait_reading(wire::kPlanStatusTopic, 1, std::chrono::seconds(30)));
  ASSERT_TRUE(peer.wait_matched(wire::kPlanRequestTopic, 1, std::chrono::seconds(30)));

  RssSampler rss(daemon.pid());
  const PlanRequest city = itest::city_request();
  for (int i = 0; i < kBurst; ++i) {
    RawRequest r;
    r.request_id = "burst-" + std::to_string(i);
    r.target_daemon = "burst";
    r.start = city.problem.start;
    r.goal = city.problem.goal;
    r.max_expansions_per_direction = 2000;
    ASSERT_TRUE(peer.send(wire::kPlanRequestTopic, r.encode()));
  }
  // Bounded: a lost answer never comes, a slow machine only takes longer.
  auto ended = [&] {
    std::lock_guard lock(mutex);
    int n = 0;
    for (const auto& [id, kinds] : seen) {
      for (const auto& [kind, count] : kinds) n += terminal(kind) ? count : 0;
    }
    return n;
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (ended() < kBurst && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // a second terminal status would show now
  const double peak = rss.stop();

  std::lock_guard lock(mutex);
  int with_one_terminal = 0, succeeded = 0, rejected = 0, duplicates = 0;
  for (int i = 0; i < kBurst; ++i) {
    auto it = seen.find("burst-" + std::to_string(i));
    if (it == seen.end()) continue;
    int terminals = 0;
    for (const auto& [kind, count] : it->second) terminals += terminal(kind) ? count : 0;
    with_one_terminal += terminals == 1 ? 1 : 0;
    duplicates += terminals > 1 ? 1 : 0;
    succeeded += it->second.count(2) ? 1 : 0;
    rejected += it->second.count(5) ? 1 : 0;
  }
  std::printf("FIGURE burst of %d requests from one new participant: %d with exactly one terminal status (%d SUCCEEDED, "
              "%d REJECTED), %d with more than one; daemon RSS %.0f MB before, %.0f MB peak (budget %d MB)\n",
              kBurst, with_one_terminal, succeeded, rejected, duplicates, rss.baseline(), peak, kBudgetMb);
  EXPECT_EQ(with_one_terminal, kBurst);
  EXPECT_EQ(duplicates, 0);
  EXPECT_EQ(undecoded, 0);
  EXPECT_LT(peak, kBudgetMb);
  EXPECT_EQ(daemon.terminate(), 0);
}
