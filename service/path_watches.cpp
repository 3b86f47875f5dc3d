#include "path_watches.hpp"

namespace bigha::service {

PathWatches::PathWatches(RecentPaths& paths, uint32_t max_total, uint32_t max_per_account)
    : paths_(paths), max_total_(max_total), max_per_account_(max_per_account) {}

void PathWatches::set_limits(uint32_t max_total, uint32_t max_per_account) {
  std::lock_guard lock(mutex_);
  max_total_ = max_total;
  max_per_account_ = max_per_account;
}

std::string PathWatches::add(Watch watch, const std::string& replaces) {
  watch.problem.previous.reset();
  const Key key{watch.route.identity, watch.route.request_id};
  const std::string& account = watch.route.account;
  std::lock_guard lock(mutex_);
  auto old = replaces.empty() ? watches_.end() : watches_.find({watch.route.identity, replaces});
  const bool frees_one = old != watches_.end();
  const bool frees_own = frees_one && old->second.route.account == account;
  const auto a = per_account_.find(account);
  const uint32_t own = a == per_account_.end() ? 0 : a->second;
  if (watches_.size() - (frees_one ? 1 : 0) >= max_total_) {
    return "the daemon already watches " + std::to_string(watches_.size()) + " paths (limits.max_watches = " +
           std::to_string(max_total_) + " in all); cancel a watched request, or send this one without `watch`";
  }
  if (own - (frees_own ? 1 : 0) >= max_per_account_) {
    return "'" + account + "' already has " + std::to_string(own) + " watched requests (limits.max_watches_per_client = " +
           std::to_string(max_per_account_) +
           ", counted per process in plain mode, per subject in secure mode); cancel one, or replace it with `replaces`";
  }
  if (frees_one) erase_locked(old);
  if (auto same = watches_.find(key); same != watches_.end()) erase_locked(same);
  paths_.pin(key.first, key.second);
  ++per_account_[account];
  watches_.emplace(key, std::move(watch));
  return {};
}

void PathWatches::erase_locked(std::map<Key, Watch>::iterator it) {
  paths_.unpin(it->first.first, it->first.second);
  if (auto a = per_account_.find(it->second.route.account); a != per_account_.end() && --a->second == 0) per_account_.erase(a);
  watches_.erase(it);
}

bool PathWatches::remove(const std::string& identity, const std::string& request_id) {
  std::lock_guard lock(mutex_);
  auto it = watches_.find({identity, request_id});
  if (it == watches_.end()) return false;
  erase_locked(it);
  return true;
}

std::size_t PathWatches::remove_participant(const wire::GuidPrefix& participant) {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (auto it = watches_.begin(); it != watches_.end();) {
    auto next = std::next(it);
    if (it->second.route.participant == participant) {
      erase_locked(it);
      ++n;
    }
    it = next;
  }
  return n;
}

std::vector<Watch> PathWatches::on_map(const std::string& map_id) const {
  std::lock_guard lock(mutex_);
  std::vector<Watch> out;
  for (const auto& [key, w] : watches_) {
    if (w.map_id == map_id) out.push_back(w);
  }
  return out;
}

bool PathWatches::watched(const std::string& identity, const std::string& request_id) const {
  std::lock_guard lock(mutex_);
  return watches_.count({identity, request_id}) > 0;
}

std::size_t PathWatches::size() const {
  std::lock_guard lock(mutex_);
  return watches_.size();
}

}  // namespace bigha::service
