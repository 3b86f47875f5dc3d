#include "recent_paths.hpp"

namespace bigha::service {

void RecentPaths::remember(const std::string& identity, const std::string& request_id, const std::string& model,
                           const PlanSolutionEvent& solution) {
  std::size_t n = solution.times_s.size();
  for (const auto& s : solution.path) n += s.size();
  std::lock_guard lock(mutex_);
  if (auto it = by_key_.find({identity, request_id}); it != by_key_.end()) drop_locked(it->second);
  if (n > kMaxNumbers || solution.path.empty()) return;
  // Room: this identity's oldest beyond its share, then everyone's oldest beyond the totals.
  while (per_identity_[identity] >= kPerIdentity) {
    for (auto it = order_.begin(); it != order_.end(); ++it) {
      if (it->identity == identity) {
        drop_locked(it);
        break;
      }
    }
  }
  while (!order_.empty() && (order_.size() >= kMaxPaths || numbers_ + n > kMaxNumbers)) drop_locked(order_.begin());
  Entry e{identity, request_id, model, PreviousPath{solution.path, solution.times_s}, n};
  order_.push_back(std::move(e));
  by_key_[{identity, request_id}] = std::prev(order_.end());
  ++per_identity_[identity];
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

void RecentPaths::drop_locked(std::list<Entry>::iterator it) {
  numbers_ -= it->numbers;
  if (auto p = per_identity_.find(it->identity); p != per_identity_.end() && --p->second == 0) per_identity_.erase(p);
  by_key_.erase({it->identity, it->request_id});
  order_.erase(it);
}

}  // namespace bigha::service
