// ClientRateLimiter: a token bucket per client id, bounded in the number of clients it tracks.
#include "client_rate_limiter.hpp"

#include <gtest/gtest.h>

using bigha::service::ClientRateLimiter;
using Clock = ClientRateLimiter::Clock;
using std::chrono::milliseconds;

namespace {
// "<prefix><n>" (spelled out: GCC 12 warns falsely on "literal" + std::string at -O3).
std::string numbered(const char* prefix, int n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}
}  // namespace

TEST(ClientRateLimiter, BurstThenSustainedRate) {
  ClientRateLimiter limiter(50.0, 5);
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(limiter.admit("a", t0)) << i;
  EXPECT_FALSE(limiter.admit("a", t0)) << "the burst is spent";
  EXPECT_FALSE(limiter.admit("a", t0 + milliseconds(10))) << "half a token after 10 ms at 50/s";
  EXPECT_TRUE(limiter.admit("a", t0 + milliseconds(21)));
  // One second of requests every 1 ms: about 50 admitted (plus what the bucket held).
  int admitted = 0;
  for (int ms = 22; ms < 1022; ++ms) admitted += limiter.admit("a", t0 + milliseconds(ms)) ? 1 : 0;
  EXPECT_GE(admitted, 49);
  EXPECT_LE(admitted, 51);
}

TEST(ClientRateLimiter, ClientsHaveTheirOwnBuckets) {
  ClientRateLimiter limiter(1.0, 2);
  const Clock::time_point t0 = Clock::now();
  EXPECT_TRUE(limiter.admit("flood", t0));
  EXPECT_TRUE(limiter.admit("flood", t0));
  EXPECT_FALSE(limiter.admit("flood", t0));
  EXPECT_TRUE(limiter.admit("calm", t0)) << "another client's flood must not spend this client's tokens";
}

TEST(ClientRateLimiter, RefillsNoHigherThanTheBurst) {
  ClientRateLimiter limiter(100.0, 3);
  const Clock::time_point t0 = Clock::now();
  EXPECT_TRUE(limiter.admit("a", t0));
  const Clock::time_point later = t0 + std::chrono::seconds(60);
  int admitted = 0;
  for (int i = 0; i < 10; ++i) admitted += limiter.admit("a", later) ? 1 : 0;
  EXPECT_EQ(admitted, 3);
}

TEST(ClientRateLimiter, TableOfClientsStaysBounded) {
  ClientRateLimiter limiter(10.0, 2, /*max_clients=*/4);
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(limiter.admit(numbered("busy", i), t0));
  EXPECT_EQ(limiter.tracked_clients(), 4u);
  // All four owe tokens: a fifth id is refused rather than let an invented id erase a debt.
  EXPECT_FALSE(limiter.admit("new", t0));
  EXPECT_EQ(limiter.tracked_clients(), 4u);
  // Once they are full again (0.2 s at 10/s for one token), their buckets are forgotten.
  EXPECT_TRUE(limiter.admit("new", t0 + milliseconds(300)));
  EXPECT_LE(limiter.tracked_clients(), 4u);
  for (int i = 0; i < 1000; ++i) limiter.admit(numbered("id", i), t0 + std::chrono::seconds(1 + i));
  EXPECT_LE(limiter.tracked_clients(), 4u);
}
