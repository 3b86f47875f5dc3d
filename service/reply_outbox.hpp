#pragma once
// Every answer of the daemon (statuses and solutions) leaves through here: a bounded outbox per
// request, drained by one writer thread. So no DDS write ever happens on a DDS listener thread or
// under a lock of the pool, and a peer that does not keep up slows nobody else:
//  - statuses are never dropped; a request's answers leave in the order they were made;
//  - a request keeps at most `max_pending_solutions` solutions waiting (back-pressure: its writer's
//    pace, or a reader not matched yet); a newer one replaces the oldest waiting intermediate one
//    (counted in the terminal status' solutions_dropped), never solution 0 and never the newest
//    (the best so far): solution 0, the best and the terminal status always leave;
//  - answers wait until the daemon's writers matched a reader of the requesting participant (a
//    volatile writer delivers only to readers it matched before writing), at most `match_timeout`:
//    then statuses are written anyway and the daemon is told (on_unmatched: it ends the request
//    with a clear outcome), and waiting solutions are dropped;
//  - a participant's first answers also wait until `first_contact_settle` has passed since the
//    writer matched its reader and since the request arrived (the later of the two); its later
//    requests do not wait. A writer matched on this side may not be known yet on the reader's, and a
//    reader that learns of a writer after its first samples were sent loses them (Cyclone DDS 0.10
//    starts a new volatile reader at the writer's first heartbeat it processes); the settle lets the
//    reader's first handshake with the writer finish (from the match alone, a Cyclone client that
//    wrote before its readers matched lost replies 2 times in 100). A requester whose request writer
//    declares that it sends only after its readers matched (ReplyRoute::readers_first,
//    wire::kReadersFirstUserData: bigha's client) has no such reader and gets every answer, solution 0
//    first, the moment the writer matched its reader;
//  - an account has at most `max_outboxes_per_account` requests with answers waiting, and the
//    outbox `max_outboxes` in all (bounded memory: a box is about 1 kB); an answer beyond them is
//    not queued, counted in answers_dropped and reported through on_overflow with its count;
//  - solutions are paced per writer (a token bucket, wire::solution_pace): the keep-last answer
//    writers then keep each solution long enough for every healthy reader to acknowledge it.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "bigha/wire/bigha.h"
#include "reply_route.hpp"

namespace bigha::service {

// Where the outbox writes (the daemon's DDS writers, or a test double). Called on the writer thread only.
class ReplyWriters {
 public:
  virtual ~ReplyWriters() = default;
  using Clock = std::chrono::steady_clock;
  // Since when the writer of statuses (solutions) for route.identity has matched a reader of
  // route.participant; nullopt while it has not. Never called with the outbox's lock held: it may
  // make DDS entities.
  virtual std::optional<Clock::time_point> status_matched(const ReplyRoute& route) = 0;
  virtual std::optional<Clock::time_point> solution_matched(const ReplyRoute& route) = 0;
  // False when the sample could not be written (the outbox counts and logs it).
  virtual bool write_status(const ReplyRoute& route, wire::PlanStatus& sample) = 0;
  virtual bool write_solution(const ReplyRoute& route, wire::PlanSolution& sample) = 0;
};

class ReplyOutbox {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    std::chrono::milliseconds match_timeout{2000};
    std::chrono::milliseconds first_contact_settle{100};
    std::size_t max_pending_solutions = 4;
    // Requests with answers waiting, of one account (ReplyRoute::account) and in all. A burst of
    // 4,096 requests (the request reader's depth) from one process fits; beyond, answers are
    // dropped, counted and reported (only a peer that sends far more than it reads gets there).
    std::size_t max_outboxes_per_account = 4096;
    std::size_t max_outboxes = 16384;
    double solutions_per_s = 300;
    int solution_burst = 16;
    bool writer_per_identity = false;  // secure mode: one bucket per identity's writer, else one for all
  };
  using OnUnmatched = std::function<void(const ReplyRoute&)>;
  // Answers to `identity`'s requests that were not queued since the last call (the outbox was full).
  using OnOverflow = std::function<void(const std::string& identity, uint64_t answers)>;

  ReplyOutbox(ReplyWriters& writers, Options options, OnUnmatched on_unmatched, OnOverflow on_overflow = {});
  ~ReplyOutbox();
  ReplyOutbox(const ReplyOutbox&) = delete;
  ReplyOutbox& operator=(const ReplyOutbox&) = delete;

  // Queue an answer (any thread; never blocks on DDS).
  void status(const ReplyRoute& route, wire::PlanStatus sample);
  void solution(const ReplyRoute& route, wire::PlanSolution sample);
  // Something the gates depend on changed (a reader matched): look again at once.
  void wake();
  // Runs `task` on the writer thread (where DDS writers may be made and deleted).
  void post(std::function<void()> task);
  // Waits until every queued answer was written, or `timeout`; true when empty.
  bool drain(std::chrono::milliseconds timeout);
  // Stops the writer thread; what is still queued is dropped. Idempotent.
  void stop();
  // `participant` is gone: its next first answers settle again (and the table stays small).
  void forget(const wire::GuidPrefix& participant);

  uint64_t solutions_dropped() const;
  uint64_t answers_dropped() const;  // statuses and solutions that could not be written or queued
  std::size_t outboxes() const;

 private:
  using Message = std::variant<wire::PlanStatus, wire::PlanSolution>;
  struct Box {
    ReplyRoute route;
    std::deque<Message> messages;
    std::size_t pending_solutions = 0;
    uint32_t dropped = 0;
    Clock::time_point created;
    // Since when the writers matched the requester's readers (time_point::max(): not yet).
    Clock::time_point status_since = Clock::time_point::max(), solution_since = Clock::time_point::max();
    bool unmatched_reported = false;
  };
  using Key = std::pair<std::string, std::string>;  // (identity, request id)

  Box* box_locked(const ReplyRoute& route);
  // Takes a token of the route's writer; false when its solutions must wait.
  bool take_solution_token_locked(const ReplyRoute& route, Clock::time_point now);
  bool gate_open_locked(Box& box, bool is_status, Clock::time_point now, std::vector<ReplyRoute>& unmatched);
  void loop();

  ReplyWriters& writers_;
  const Options options_;
  const OnUnmatched on_unmatched_;
  const OnOverflow on_overflow_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable drained_cv_;
  std::map<Key, Box> boxes_;
  std::map<std::string, std::size_t> per_account_;
  std::set<wire::GuidPrefix> answered_;  // participants already written an answer: no settle for them
  std::map<std::string, uint64_t> overflow_;  // answers not queued, by identity (64 at most, then "<others>")
  struct Bucket {
    double tokens = 0;
    Clock::time_point updated;
  };
  std::map<std::string, Bucket> buckets_;  // by writer ("" for the shared one)
  std::size_t queued_ = 0;  // messages in all boxes
  std::deque<std::function<void()>> tasks_;
  bool work_ = false;
  bool stopping_ = false;
  uint64_t solutions_dropped_ = 0;
  uint64_t answers_dropped_ = 0;
  std::thread thread_;
};

}  // namespace bigha::service
