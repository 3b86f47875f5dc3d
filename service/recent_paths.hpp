#pragma once
// The latest solution of each identity's recent requests, kept so that a request which replaces one
// of them with `warm_start` (bigha.idl PlanRequest) starts from the path the vehicle is driving
// (PlanProblem::previous: the planner joins, re-validates and emits it as solution 0). A vehicle
// replanning at 25 Hz replaces a request that has usually ended already, so a path outlives its
// request here, within bounds: the last kPerIdentity requests of each identity, kMaxPaths paths and
// kMaxNumbers numbers (states' values and time stamps) in all; the oldest go first. Thread-safe.
#include <cstdint>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "bigha/core/planner.hpp"

namespace bigha::service {

class RecentPaths {
 public:
  static constexpr std::size_t kPerIdentity = 2;
  static constexpr std::size_t kMaxPaths = 1024;
  static constexpr std::size_t kMaxNumbers = std::size_t{4} << 20;  // 32 MiB of doubles at most
  static constexpr uint64_t kMaxBytes = kMaxNumbers * sizeof(double) + kMaxPaths * 256;  // with the bookkeeping

  // The request's newest solution, in place of its earlier one. A path longer than the whole bound
  // is not kept.
  void remember(const std::string& identity, const std::string& request_id, const std::string& model,
                const PlanSolutionEvent& solution);
  // The newest solution of that request of that identity, if it is still kept and of `model`.
  std::optional<PreviousPath> find(const std::string& identity, const std::string& request_id,
                                   const std::string& model) const;
  std::size_t paths() const;
  std::size_t numbers() const;

 private:
  struct Entry {
    std::string identity, request_id, model;
    PreviousPath path;
    std::size_t numbers = 0;
  };
  using Key = std::pair<std::string, std::string>;  // identity, request id
  void drop_locked(std::list<Entry>::iterator it);

  mutable std::mutex mutex_;
  std::list<Entry> order_;  // oldest first
  std::map<Key, std::list<Entry>::iterator> by_key_;
  std::map<std::string, std::size_t> per_identity_;
  std::size_t numbers_ = 0;
};

}  // namespace bigha::service
