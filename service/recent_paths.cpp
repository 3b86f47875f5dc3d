#include "recent_paths.hpp"

namespace bigha::service {

void RecentPaths::remember(const std::string& identity, const std::string& account, const std::string& request_id,
                           const std::string& model, const PlanSolutionEvent& solution, uint32_t sequence) {
  // A piece (kind, control, two indices, cost) counts as 4 numbers.
  std::size_t n = solution.times_s.size() + 4 * solution.pieces.size();
  for (const auto& s : solution.path) n += s.size();
  std::lock_guard lock(mutex_);
  if (auto it = by_key_.find({identity, request_id}); it != by_key_.end()) drop_locked(it->second);
  if (n > kMaxNumbersPerAccount || solution.path.empty()) return;
  // Room: this identity's and this account's oldest unpinned beyond their shares, then everyone's
  // oldest unpinned beyond the totals. Pinned paths may hold an identity's share (it keeps more
  // then), never an account's or the totals: without room the path is not kept.
  while (per_identity_.count(identity) && per_identity_[identity] >= kPerIdentity &&
         drop_oldest_locked(&Entry::identity, identity)) {
  }
  auto account_full = [&] {
    auto a = per_account_.find(account);
    return a != per_account_.end() && (a->second.paths >= kPerAccount || a->second.numbers + n > kMaxNumbersPerAccount);
  };
  while (account_full() && drop_oldest_locked(&Entry::account, account)) {
  }
  auto totals_full = [&] { return order_.size() >= kMaxPaths || numbers_ + n > kMaxNumbers; };
  while (totals_full() && drop_oldest_locked(nullptr, {})) {
  }
  if (account_full() || totals_full()) return;
  PlanSolutionEvent kept;
  kept.sequence = sequence;
  kept.cost = solution.cost;
  kept.source = solution.source;
  kept.path = solution.path;
  kept.times_s = solution.times_s;
  kept.pieces = solution.pieces;
  kept.executable = solution.executable;
  order_.push_back(Entry{identity, account, request_id, model, std::move(kept), n});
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
  return PreviousPath{it->second->solution.path, it->second->solution.times_s};
}

std::optional<PlanSolutionEvent> RecentPaths::solution(const std::string& identity, const std::string& request_id) const {
  std::lock_guard lock(mutex_);
  const auto it = by_key_.find({identity, request_id});
  if (it == by_key_.end()) return std::nullopt;
  return it->second->solution;
}

void RecentPaths::pin(const std::string& identity, const std::string& request_id) {
  std::lock_guard lock(mutex_);
  pinned_.insert({identity, request_id});
}

void RecentPaths::unpin(const std::string& identity, const std::string& request_id) {
  std::lock_guard lock(mutex_);
  pinned_.erase({identity, request_id});
}

std::size_t RecentPaths::pins() const {
  std::lock_guard lock(mutex_);
  return pinned_.size();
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
    if ((field == nullptr || (*it).*field == owner) && !pinned_.count({it->identity, it->request_id})) {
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
