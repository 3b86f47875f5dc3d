#include "daemon_directory.hpp"

#include <algorithm>

namespace bigha::client_detail {

bool DaemonDirectory::alive(const Seen& s, Clock::time_point now) const {
  return std::chrono::duration<double>(now - s.last_seen).count() <= std::max(3.0 * s.period_s, 1.5);
}

bool DaemonDirectory::heard(DaemonInfo info, const wire::GuidPrefix& participant, double period_s) {
  {
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    auto it = daemons_.find(info.name);
    if (it != daemons_.end() && it->second.participant != participant && alive(it->second, now)) {
      ++contested_;
      return false;
    }
    if (it == daemons_.end()) {
      for (auto d = daemons_.begin(); d != daemons_.end();) {
        d = std::chrono::duration<double>(now - d->second.last_seen).count() > 6.0 * std::max(d->second.period_s, 0.25)
                ? daemons_.erase(d)
                : std::next(d);
      }
      if (daemons_.size() >= kMaxDaemons) return false;
      it = daemons_.emplace(info.name, Seen{}).first;
    }
    it->second = {std::move(info), participant, now, period_s > 0 ? period_s : 1.0};
  }
  cv_.notify_all();
  return true;
}

std::vector<DaemonDirectory::Seen> DaemonDirectory::live() const {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  std::vector<Seen> out;
  for (const auto& [name, s] : daemons_) {
    if (!alive(s, now)) continue;
    out.push_back(s);
    out.back().info.age_s = std::chrono::duration<double>(now - s.last_seen).count();
  }
  return out;
}

std::optional<DaemonDirectory::Seen> DaemonDirectory::find_live(const std::string& name) const {
  for (auto& s : live()) {
    if (s.info.name == name) return s;
  }
  return std::nullopt;
}

double DaemonDirectory::silent_for(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto it = daemons_.find(name);
  if (it == daemons_.end()) return 0;
  const double age = std::chrono::duration<double>(Clock::now() - it->second.last_seen).count();
  return age > std::max(3.0 * it->second.period_s, 1.5) ? age : 0;
}

uint64_t DaemonDirectory::contested() const {
  std::lock_guard lock(mutex_);
  return contested_;
}

void DaemonDirectory::wait_until(Clock::time_point until) const {
  std::unique_lock lock(mutex_);
  cv_.wait_until(lock, until);
}

}  // namespace bigha::client_detail
