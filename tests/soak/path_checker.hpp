#pragma once
// Checks the paths of every solution the monitor reads against the map version it names.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bigha/core/planner.hpp"
#include "moving_map.hpp"
#include "soak_options.hpp"

namespace bigha::soak {

// Checks every solution's path against the map version it reports, off the DDS threads: the whole
// validator (validate_solution: exact start, goal region, every step reproduced, exact collision
// checks, limits, cost) on what the wire carried.
class PathChecker {
 public:
  explicit PathChecker(VersionStore& versions) : versions_(versions), thread_([this] { loop(); }) {}
  ~PathChecker() { stop(); }
  void submit(uint64_t version, PlanSolutionEvent path, PlanProblem problem, std::string request_id) {
    {
      std::lock_guard lock(mutex_);
      if (queue_.size() > 20000) {
        ++skipped_;
        return;
      }
      queue_.push_back({version, std::move(path), std::move(problem), std::move(request_id), Clock::now()});
    }
    cv_.notify_one();
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  uint64_t checked() const { return checked_; }
  uint64_t invalid() const { return invalid_; }
  uint64_t unknown_version() const { return unknown_version_; }
  uint64_t skipped() const { return skipped_; }
  std::vector<std::string> examples() const {
    std::lock_guard lock(mutex_);
    return examples_;
  }

 private:
  struct Job {
    uint64_t version;
    PlanSolutionEvent path;
    PlanProblem problem;
    std::string request_id;
    Clock::time_point queued;
  };
  void loop() {
    std::unique_lock lock(mutex_);
    while (true) {
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      Job job = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      check(job);
      lock.lock();
    }
  }
  void check(Job& job) {
    MapSnapshotPtr map = versions_.snapshot(job.version);
    for (int retry = 0; !map && retry < 50; ++retry) {  // the publisher records a version just after sending it
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      map = versions_.snapshot(job.version);
    }
    if (!map) {
      ++unknown_version_;
      note("request " + job.request_id + ": solution on map version " + std::to_string(job.version) + " never published");
      return;
    }
    if (const std::string err = validate_solution(map, job.problem, job.path); !err.empty()) {
      ++invalid_;
      note("request " + job.request_id + " on map version " + std::to_string(job.version) + ": " + err);
      return;
    }
    ++checked_;
  }
  void note(std::string text) {
    std::lock_guard lock(mutex_);
    if (examples_.size() < 5) examples_.push_back(std::move(text));
  }

  VersionStore& versions_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::atomic<uint64_t> checked_{0}, invalid_{0}, unknown_version_{0}, skipped_{0};
  std::vector<std::string> examples_;
  std::thread thread_;
};

}  // namespace bigha::soak
