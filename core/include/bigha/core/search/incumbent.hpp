#pragma once
// The best solution found so far, shared by both search directions.
//
// The cost is readable without a lock on the hot path (branch and bound). An update takes the mutex
// and only ever lowers the cost, so two racing improvements can never leave a worse cost, or a path
// that belongs to another cost.
#include <atomic>
#include <limits>
#include <mutex>
#include <utility>

namespace bigha {

template <class Path>
class Incumbent {
 public:
  double cost() const { return cost_.load(std::memory_order_acquire); }
  // The cost as an atomic, for searches that poll it on their hot path.
  const std::atomic<double>& cost_atomic() const { return cost_; }

  // Installs (cost, path) if cost is strictly lower than the current best; then calls
  // on_accept(cost, path) under the lock, so accepted solutions are reported in decreasing cost.
  // Returns whether it was accepted. `cost` is what the searches prune with: normally the path's own
  // cost; for a warm start's previous path a lower bound (BiIgha::set_previous, the replacement rule).
  template <class OnAccept>
  bool offer(double cost, Path&& path, OnAccept&& on_accept) {
    if (!(cost < this->cost())) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!(cost < cost_.load(std::memory_order_relaxed))) return false;
    path_ = std::move(path);
    cost_.store(cost, std::memory_order_release);
    ++count_;
    on_accept(cost, path_);
    return true;
  }
  bool offer(double cost, Path&& path) {
    return offer(cost, std::move(path), [](double, const Path&) {});
  }

  // A consistent copy of (cost, path).
  std::pair<double, Path> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {cost_.load(std::memory_order_relaxed), path_};
  }
  unsigned count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  std::atomic<double> cost_{std::numeric_limits<double>::infinity()};
  mutable std::mutex mutex_;
  Path path_{};
  unsigned count_ = 0;
};

}  // namespace bigha
