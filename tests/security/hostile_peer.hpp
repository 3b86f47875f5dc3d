#pragma once
// A hostile peer for tests/security: a raw DDS participant that writes whatever bytes it likes on
// the bigha topics (under bigha's type names, so the daemon's readers match it) and reads what it
// can. Nothing here goes through bigha's client library or its guarded types.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "bigha/wire/bigha.h"
#include "bigha/wire/participant.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
class DataReaderListener;
class Publisher;
class Subscriber;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace bigha::security_test {

// A little-endian XCDR1 payload built field by field, so that any field can break any bound.
class CdrBuilder {
 public:
  CdrBuilder();
  CdrBuilder& u8(uint8_t v);
  CdrBuilder& u32(uint32_t v);
  CdrBuilder& u64(uint64_t v);
  CdrBuilder& f64(double v);
  CdrBuilder& string(const std::string& s);
  CdrBuilder& doubles(const std::vector<double>& v);
  CdrBuilder& octets(uint32_t count, uint8_t value);
  CdrBuilder& floats(uint32_t count, float value);
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void align(std::size_t n);
  std::vector<uint8_t> bytes_;
};

// The fields of a request as the wire lays them out, for payloads that break one of them.
struct RawRequest {
  std::string request_id = "r", target_daemon, model = "kinematic_car", map_id = "city", replaces;
  std::vector<double> start, goal;
  uint64_t max_expansions_per_direction = 20000;
  std::vector<uint8_t> encode() const;
};
// A full map update (traversability all free, no elevation unless asked).
struct RawMap {
  std::string map_id;
  uint32_t epoch = 1;
  uint64_t version = 1;
  uint32_t width = 10, height = 10;
  uint32_t cells = 100;            // traversability elements actually sent
  uint32_t elevation_cells = 0;
  std::vector<uint8_t> encode() const;
};
// A daemon status claiming `name`, with an idle load.
std::vector<uint8_t> raw_daemon_status(const std::string& name, const std::string& pool = "default");

class HostilePeer {
 public:
  using Info = eprosima::fastdds::dds::SampleInfo;
  // On `domain`; `partition` empty: the default pool's. In secure mode with `security_dir`.
  explicit HostilePeer(int domain, const std::string& name, const std::string& partition = "",
                       const std::string& security_dir = "");
  ~HostilePeer();

  // Writes raw bytes as one sample of `topic` (one of wire::k*Topic); false when the write failed.
  bool send(const std::string& topic, const std::vector<uint8_t>& payload);
  // Waits until its writer of `topic` matched `count` readers (of the daemons); false after `timeout`.
  bool wait_matched(const std::string& topic, int count, std::chrono::milliseconds timeout);

  // Reads `topic` (generated, unguarded types) and calls `on_sample` with the payload's bytes and info.
  void read(const std::string& topic, std::function<void(const std::vector<uint8_t>&, const Info&)> on_sample);
  // Waits until its reader of `topic` matched `count` writers; false after `timeout`.
  bool wait_reading(const std::string& topic, int count, std::chrono::milliseconds timeout);
  // A reader of `topic` that never takes and holds one sample: the stalled reader.
  void stall(const std::string& topic);

  // "guid:..." of this participant: how a plain-mode daemon names it.
  std::string identity() const;
  // "process:..." of its process: whose limits a plain-mode daemon counts its requests against.
  std::string account() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The PlanRequest fields of a request sample (to learn a victim's request id and participant).
struct SeenRequest {
  std::string request_id;
  eprosima::fastrtps::rtps::GuidPrefix_t participant;
};
SeenRequest decode_request(const std::vector<uint8_t>& payload, const HostilePeer::Info& info);

// Plain mode: every request of the pool, as the attacker reads them off the wire.
class RequestSpy {
 public:
  explicit RequestSpy(HostilePeer& peer);
  // The request `request_id` once the spy has read it, waiting up to `timeout`; throws when it has not.
  SeenRequest await(const std::string& request_id, std::chrono::milliseconds timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable arrived_;
  std::vector<SeenRequest> seen_;
};

// The daemon's pid's resident set, MiB (VmRSS); -1 when it cannot be read.
double rss_mib(int pid);

// Samples a process's RSS every 10 ms while it lives: the peak.
class RssSampler {
 public:
  explicit RssSampler(int pid);
  ~RssSampler();
  double stop();  // the peak, MiB
  double baseline() const { return baseline_; }

 private:
  const int pid_;
  const double baseline_;
  std::atomic<bool> stop_{false};
  std::atomic<double> peak_;
  std::thread thread_;
};

}  // namespace bigha::security_test
