#include "client_rate_limiter.hpp"

#include <algorithm>

namespace bigha::service {

ClientRateLimiter::ClientRateLimiter(double rate_per_s, uint32_t burst, std::size_t max_clients)
    : rate_per_s_(rate_per_s), burst_(std::max<uint32_t>(burst, 1)), max_clients_(std::max<std::size_t>(max_clients, 1)) {}

void ClientRateLimiter::refill(Bucket& b, Clock::time_point now) const {
  const double dt_s = std::chrono::duration<double>(now - b.updated).count();
  if (dt_s > 0) {
    b.tokens = std::min<double>(burst_, b.tokens + dt_s * rate_per_s_);
    b.updated = now;
  }
}

void ClientRateLimiter::drop_full_buckets(Clock::time_point now) {
  for (auto it = buckets_.begin(); it != buckets_.end();) {
    refill(it->second, now);
    it = it->second.tokens >= burst_ ? buckets_.erase(it) : std::next(it);
  }
}

bool ClientRateLimiter::admit(const std::string& client_id, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto it = buckets_.find(client_id);
  if (it == buckets_.end()) {
    if (buckets_.size() >= max_clients_) drop_full_buckets(now);
    // Still full of busy clients: refuse newcomers rather than forget a busy client's debt.
    if (buckets_.size() >= max_clients_) return false;
    it = buckets_.emplace(client_id, Bucket{static_cast<double>(burst_), now}).first;
  }
  Bucket& b = it->second;
  refill(b, now);
  if (b.tokens < 1.0) return false;
  b.tokens -= 1.0;
  return true;
}

std::size_t ClientRateLimiter::tracked_clients() const {
  std::lock_guard lock(mutex_);
  return buckets_.size();
}

}  // namespace bigha::service
