#include "pool_membership.hpp"

#include <algorithm>

namespace bigha::service {

PoolMembership::PoolMembership(std::string self, double status_period_s)
    : self_(std::move(self)),
      alive_for_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(3.0 * status_period_s, 1.0)))) {}

void PoolMembership::prune_locked(Clock::time_point now) {
  for (auto it = last_heard_.begin(); it != last_heard_.end();) {
    it = now - it->second.at > 2 * alive_for_ ? last_heard_.erase(it) : std::next(it);
  }
  while (last_heard_.size() >= kMaxNames) {
    auto oldest = std::min_element(last_heard_.begin(), last_heard_.end(),
                                   [](const auto& a, const auto& b) { return a.second.at < b.second.at; });
    last_heard_.erase(oldest);
  }
}

bool PoolMembership::heard_from(const std::string& daemon, const std::string& participant) {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  auto it = last_heard_.find(daemon);
  if (it != last_heard_.end() && it->second.participant != participant && now - it->second.at <= alive_for_) return false;
  if (it == last_heard_.end()) {
    prune_locked(now);
    it = last_heard_.emplace(daemon, Heard{}).first;
  }
  it->second = {now, participant};
  return true;
}

void PoolMembership::lost(const std::string& daemon) {
  std::lock_guard lock(mutex_);
  last_heard_.erase(daemon);
}

std::vector<std::string> PoolMembership::live_peers() {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  std::vector<std::string> out;
  for (const auto& [name, heard] : last_heard_) {
    if (name == self_ || now - heard.at <= alive_for_) out.push_back(name);
  }
  if (std::find(out.begin(), out.end(), self_) == out.end()) out.push_back(self_);
  std::sort(out.begin(), out.end());
  return out;
}

bool PoolMembership::should_take(const std::string& target_daemon) {
  if (!target_daemon.empty()) return target_daemon == self_;
  return live_peers().front() == self_;
}

}  // namespace bigha::service
