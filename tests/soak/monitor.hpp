#pragma once
// The monitor: a participant of its own reading every status and solution of the pool, the soak's
// ground truth independent of the client library's bookkeeping.
#include <memory>
#include <mutex>

#include "bigha/wire/participant.hpp"
#include "bigha/wire/wire_topics.hpp"
#include "path_checker.hpp"
#include "tracker.hpp"

namespace bigha::soak {

class Monitor {
 public:
  Monitor(int domain, Tracker& tracker, PathChecker& checker);
  ~Monitor() { stop(); }
  void stop();
  // Counts the daemon's expansions between start_counting() and stop_counting().
  void start_counting();
  double stop_counting();
  // Waits until the monitor's readers matched the daemon's writers.
  bool wait_matched(double timeout_s) const;

 private:
  Tracker& tracker_;
  PathChecker& checker_;
  std::unique_ptr<wire::TakeListener<wire::PlanStatus>> status_listener_;
  std::unique_ptr<wire::TakeListener<wire::PlanSolution>> solution_listener_;
  std::unique_ptr<wire::TakeListener<wire::DaemonStatus>> daemon_listener_;
  std::mutex daemon_mutex_;
  bool counting_ = false;
  double expansions_ = 0;
  // Declared after the listeners: destroyed before them, so no DDS thread calls a deleted listener.
  wire::ParticipantPtr participant_;
  eprosima::fastdds::dds::DataReader* daemon_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* solution_reader_ = nullptr;
};

}  // namespace bigha::soak
