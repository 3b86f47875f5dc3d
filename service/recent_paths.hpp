#pragma once
// The latest solution of each identity's recent requests, kept so that a request which replaces one
// of them with `warm_start` (bigha.idl PlanRequest) starts from the path the vehicle is driving
// (PlanProblem::previous: the planner joins, re-validates and emits it as solution 0). A vehicle
// replanning at 25 Hz replaces a request that has usually ended already, so a path outlives its
// request here, within bounds: the last kPerIdentity requests of each identity; per account (a
// process in plain mode, a subject in secure mode: opening more participants buys no more)
// kPerAccount paths and kMaxNumbersPerAccount numbers; kMaxPaths paths and kMaxNumbers numbers
// (states' values and time stamps) in all. The oldest go first: an account's own beyond its share,
// anyone's beyond the totals (which only more than 16 accounts can reach). Thread-safe.
//
// The same store keeps the path of every watched request (PlanRequest.watch, path_watches.hpp): a
// pinned request's entry is never pushed out to make room (its identity may then keep more than
// kPerIdentity paths), it goes when the watch ends (unpin) or its request's next solution replaces
// it. Pins do not raise the bounds: a path that finds no room among the pinned ones is not kept
// (the watch reports it). The pins themselves are bounded by the caller (limits.max_watches).
#include <cstdint>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "bigha/core/planner.hpp"

namespace bigha::service {

class RecentPaths {
 public:
  static constexpr std::size_t kPerIdentity = 2;
  static constexpr std::size_t kPerAccount = 64;
  static constexpr std::size_t kMaxPaths = 1024;
  static constexpr std::size_t kMaxNumbers = std::size_t{4} << 20;  // 32 MiB of doubles at most
  static constexpr std::size_t kMaxNumbersPerAccount = kMaxNumbers / 16;
  static constexpr uint64_t kMaxBytes = kMaxNumbers * sizeof(double) + kMaxPaths * 256;  // with the bookkeeping

  // The request's newest solution, in place of its earlier one. A path longer than the whole bound
  // is not kept.
  // `sequence`: the solution's number as the requester got it (PlanSolution.sequence_number).
  void remember(const std::string& identity, const std::string& account, const std::string& request_id,
                const std::string& model, const PlanSolutionEvent& solution, uint32_t sequence = 0);
  // The newest solution of that request of that identity, if it is still kept and of `model`.
  std::optional<PreviousPath> find(const std::string& identity, const std::string& request_id,
                                   const std::string& model) const;
  // The whole newest solution (path, times, pieces, cost, executable; `sequence` as remembered), for
  // re-validating a watched path.
  std::optional<PlanSolutionEvent> solution(const std::string& identity, const std::string& request_id) const;
  // Keeps the request's entry (and its later ones) from being pushed out until unpinned.
  void pin(const std::string& identity, const std::string& request_id);
  void unpin(const std::string& identity, const std::string& request_id);
  std::size_t pins() const;
  std::size_t paths() const;
  std::size_t numbers() const;

 private:
  struct Entry {
    std::string identity, account, request_id, model;
    PlanSolutionEvent solution;  // path, times_s, pieces, cost, executable, sequence only
    std::size_t numbers = 0;
  };
  using Key = std::pair<std::string, std::string>;  // identity, request id
  void drop_locked(std::list<Entry>::iterator it);
  std::set<Key> pinned_;

  mutable std::mutex mutex_;
  std::list<Entry> order_;  // oldest first
  std::map<Key, std::list<Entry>::iterator> by_key_;
  // Drops the oldest unpinned entry of `owner` (matched by `field`; null: anyone's), if any; false
  // when there is none.
  bool drop_oldest_locked(std::string Entry::*field, const std::string& owner);
  struct Share {
    std::size_t paths = 0, numbers = 0;
  };
  std::map<std::string, std::size_t> per_identity_;
  std::map<std::string, Share> per_account_;
  std::size_t numbers_ = 0;
};

}  // namespace bigha::service
