#include "bigha/wire/matched_peers.hpp"

namespace bigha::wire {

void MatchedPeers::update(const eprosima::fastrtps::rtps::InstanceHandle_t& remote, int change) {
  const eprosima::fastrtps::rtps::GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(remote);
  std::function<void()> callback;
  {
    std::lock_guard lock(mutex_);
    if (change > 0 && endpoints_.insert(guid).second) {
      auto [it, fresh] = per_participant_.try_emplace(guid.guidPrefix);
      if (fresh) it->second.since = Clock::now();
      ++it->second.endpoints;
    } else if (change < 0 && endpoints_.erase(guid) > 0) {
      auto it = per_participant_.find(guid.guidPrefix);
      if (it != per_participant_.end() && --it->second.endpoints <= 0) per_participant_.erase(it);
    }
    callback = on_change_;
  }
  cv_.notify_all();
  if (callback) callback();
}

bool MatchedPeers::has(const GuidPrefix& participant) const {
  std::lock_guard lock(mutex_);
  return per_participant_.count(participant) > 0;
}

std::optional<MatchedPeers::Clock::time_point> MatchedPeers::matched_since(const GuidPrefix& participant) const {
  std::lock_guard lock(mutex_);
  auto it = per_participant_.find(participant);
  if (it == per_participant_.end()) return std::nullopt;
  return it->second.since;
}

bool MatchedPeers::wait_for(const GuidPrefix& participant, Clock::time_point until) const {
  std::unique_lock lock(mutex_);
  return cv_.wait_until(lock, until, [&] { return per_participant_.count(participant) > 0; });
}

std::size_t MatchedPeers::participants() const {
  std::lock_guard lock(mutex_);
  return per_participant_.size();
}

void MatchedPeers::set_on_change(std::function<void()> callback) {
  std::lock_guard lock(mutex_);
  on_change_ = std::move(callback);
}

}  // namespace bigha::wire
