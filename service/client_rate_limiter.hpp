#pragma once
// Per-client request rate limit: a token bucket per client id.
//
// Each client may send `burst` requests at once and `rate_per_s` requests per second sustained. The
// daemon asks admit() before it validates a request, so a flooding client costs one map lookup per
// request and cannot crowd out the others' validation. Buckets of clients that have been quiet long
// enough to refill completely carry no information and are dropped when the table grows past
// `max_clients`, so client ids invented by a hostile sender cannot grow memory without bound.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>

namespace bigha::service {

class ClientRateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  ClientRateLimiter(double rate_per_s, uint32_t burst, std::size_t max_clients = 4096);

  // Takes one token of `client_id`'s bucket; false when it is empty (the request must be refused).
  bool admit(const std::string& client_id, Clock::time_point now = Clock::now());

  double rate_per_s() const { return rate_per_s_; }
  uint32_t burst() const { return burst_; }
  std::size_t tracked_clients() const;

 private:
  struct Bucket {
    double tokens = 0;
    Clock::time_point updated;
  };
  void refill(Bucket& bucket, Clock::time_point now) const;
  void drop_full_buckets(Clock::time_point now);

  const double rate_per_s_;
  const uint32_t burst_;
  const std::size_t max_clients_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
};

}  // namespace bigha::service
