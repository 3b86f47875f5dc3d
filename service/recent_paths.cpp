#include "recent_paths.hpp"

namespace bigha::service {

void RecentPaths::remember(const std::string& identity, const std::string& account, const std::string& request_id,
                           const std::string& model, const PlanSolutionEvent& solution) {
  std::size_t n = solution.times_s.size();
  for (const auto& s : solution.path) n += s.size();
  std::lock_guard lock(mutex_);
  if (auto it = by_key_.find({identity, request_id}); it != by_key_.end()) drop_locked(it->second);
  if (n > kMaxNumbersPerAccount || solution.path.empty()) return;
  // Room: this identity's and this account's oldest beyond their shares, then everyone's oldest
  // beyond the totals.
  while (per_identity_.count(identity) && per_identity_[identity] >= kPerIdentity) drop_oldest_locked(&Entry::identity, identity);
  while (per_account_.count(account) &&
         (per_account_[account].paths >= kPerAccount || per_account_[account].numbers + n > kMaxNumbersPerAccount)) {
    drop_oldest_locked(&Entry::account, account);
  }
  while (!order_.empty() && (order_.size() >= kMaxPaths || numbers_ + n > kMaxNumbers)) drop_locked(order_.begin());
  order_.push_back(Entry{identity, account, request_id, model, PreviousPath{solution.path, solution.times_s}, n});
  by_key_[{identity, request_id}] = std::prev(order_.end());
  ++per_identity_[identity];
  Share& share = per_account_[account];
  ++share.paths;
  share.numbers += n;
  numbers_ += n;
}

std::optional<PreviousPath> RecentPaths::find(const std::string& identity, const std::string& request_id,
                                              const std::string& model) const {
  std::lock_guard lock(mutex_);
  const auto it = by_key_.find({identity, request_id});
  if (it == by_key_.end() || it->second->model != model) return std::nullopt;
  return it->second->path;
}

std::size_t RecentPaths::paths() const {
  std::lock_guard lock(mutex_);
  return order_.size();
}

std::size_t RecentPaths::numbers() const {
  std::lock_guard lock(mutex_);
  return numbers_;
}

bool RecentPaths::drop_oldest_locked(std::string Entry::*field, const std::string& owner) {
  for (auto it = order_.begin(); it != order_.end(); ++it) {
    if ((*it).*field == owner) {
      drop_locked(it);
      return true;
    }
  }
  return false;
}

void RecentPaths::drop_locked(std::list<Entry>::iterator it) {
  numbers_ -= it->numbers;
  if (auto p = per_identity_.find(it->identity); p != per_identity_.end() && --p->second == 0) per_identity_.erase(p);
  if (auto a = per_account_.find(it->account); a != per_account_.end()) {
    a->second.numbers -= it->numbers;
    if (--a->second.paths == 0) per_account_.erase(a);
  }
  by_key_.erase({it->identity, it->request_id});
  order_.erase(it);
}

}  // namespace bigha::service
