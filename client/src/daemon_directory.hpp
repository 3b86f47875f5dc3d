#pragma once
// The daemons a client knows of, from their bigha/daemon_status samples, each bound to the DDS
// participant that wrote its status: answers to a request are accepted only from the participant
// of the daemon it was sent to. A name belongs to the participant that claimed it first while that
// one stays live (three status periods); a second participant claiming it is ignored and counted.
// Entries silent for six periods are forgotten, and at most kMaxDaemons are kept.
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bigha/client/client.hpp"
#include "bigha/wire/identity.hpp"

namespace bigha::client_detail {

class DaemonDirectory {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kMaxDaemons = 256;

  struct Seen {
    DaemonInfo info;
    wire::GuidPrefix participant;
    Clock::time_point last_seen;
    double period_s = 1.0;
  };

  // A status sample written by `participant`; false when another live participant holds the name.
  bool heard(DaemonInfo info, const wire::GuidPrefix& participant, double period_s);
  // Live daemons (heard within three periods, at least 1.5 s).
  std::vector<Seen> live() const;
  std::optional<Seen> find_live(const std::string& name) const;
  // Seconds since `name` was last heard when that is more than three of its periods; 0 while it is
  // alive or unknown.
  double silent_for(const std::string& name) const;
  uint64_t contested() const;
  // Waits up to `until` for a change (a status arrived).
  void wait_until(Clock::time_point until) const;

 private:
  bool alive(const Seen& s, Clock::time_point now) const;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::map<std::string, Seen> daemons_;
  uint64_t contested_ = 0;
};

}  // namespace bigha::client_detail
