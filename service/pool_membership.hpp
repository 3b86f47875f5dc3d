#pragma once
// Which daemon of a pool takes a request.
//
// The scheme: the client picks. A client learns the live daemons of its pool from their periodic
// (transient local) bigha/daemon_status samples and writes the chosen daemon's name into the
// request's target_daemon; every daemon of the pool reads the request (same DDS partition) and only
// the named one takes it. Exactly one daemon answers by construction, with no race between daemons
// and no extra round trip. Only a request that names no daemon falls back to a rule the daemons
// apply on their own: the live daemon with the lowest name takes it. That fallback depends on
// every daemon having the same view of who is alive, so it can answer twice or not at all while a
// daemon joins or leaves; the bigha client never sends such requests.
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace bigha::service {

class PoolMembership {
 public:
  PoolMembership(std::string self, double status_period_s);
  // A daemon_status sample from `daemon` (ourselves included), written by the participant
  // `participant`, arrived now. A name belongs to the participant that claimed it first while that
  // one stays live: returns false (and ignores the sample) when another participant claims it.
  // Names not heard of for six status periods are forgotten, and at most kMaxNames are kept.
  bool heard_from(const std::string& daemon, const std::string& participant);
  static constexpr std::size_t kMaxNames = 256;
  // A daemon's status writer is gone.
  void lost(const std::string& daemon);
  // Whether this daemon takes a request addressed to target_daemon.
  bool should_take(const std::string& target_daemon);
  std::vector<std::string> live_peers();

 private:
  using Clock = std::chrono::steady_clock;
  const std::string self_;
  const Clock::duration alive_for_;
  std::mutex mutex_;
  struct Heard {
    Clock::time_point at;
    std::string participant;
  };
  void prune_locked(Clock::time_point now);
  std::map<std::string, Heard> last_heard_;
};

}  // namespace bigha::service
