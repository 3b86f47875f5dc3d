#pragma once
// Which remote participants a local DDS endpoint has matched, fed by its listener's
// on_publication_matched / on_subscription_matched (Fast DDS 2.9 does not implement
// get_matched_subscriptions). A reliable volatile writer delivers a sample only to readers it has
// matched when it writes it: the daemon holds a request's answers until its writers matched a
// reader of the requesting participant, and a client its request until its writer matched the
// daemon's reader.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "bigha/wire/identity.hpp"

namespace bigha::wire {

class MatchedPeers {
 public:
  using Clock = std::chrono::steady_clock;

  // A remote endpoint matched (change > 0) or left (change < 0).
  void update(const eprosima::fastrtps::rtps::InstanceHandle_t& remote, int change);
  bool has(const GuidPrefix& participant) const;
  // Since when an endpoint of `participant` has been matched without a break; nullopt: none is.
  std::optional<Clock::time_point> matched_since(const GuidPrefix& participant) const;
  // Waits until an endpoint of `participant` is matched; false at `until`.
  bool wait_for(const GuidPrefix& participant, Clock::time_point until) const;
  std::size_t participants() const;
  // Called (outside the lock) after every change, from the DDS thread that reported it.
  void set_on_change(std::function<void()> callback);

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::set<eprosima::fastrtps::rtps::GUID_t> endpoints_;
  struct Matched {
    int endpoints = 0;
    Clock::time_point since;
  };
  std::map<GuidPrefix, Matched> per_participant_;
  std::function<void()> on_change_;
};

// A writer listener that keeps the participants of the readers its writer matched, and calls
// `on_change` (from the DDS thread) after each change.
class MatchingWriterListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit MatchingWriterListener(std::function<void()> on_change = {}) { peers.set_on_change(std::move(on_change)); }
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    try {
      peers.update(status.last_subscription_handle, status.current_count_change);
    } catch (...) {
    }
  }
  MatchedPeers peers;
};

}  // namespace bigha::wire
