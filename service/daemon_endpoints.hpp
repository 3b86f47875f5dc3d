#pragma once
// bighad's DDS entities: the participant (its discovery feeds the PeerRegistry), the guarded topics,
// the readers of requests, cancels, maps and daemon statuses, the daemon status writer, and the
// answer writers the reply outbox writes through (plain mode: one pair for the pool; secure mode:
// one pair per identity, in that identity's partition, made and deleted on the outbox's thread).
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "bigha/wire/bigha.h"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/wire_guard.hpp"
#include "peer_registry.hpp"
#include "reply_outbox.hpp"

namespace eprosima::fastdds::dds {
class DataReader;
class DataWriter;
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace bigha::service {

struct EndpointsConfig {
  int domain_id = 0;
  std::string name;           // the daemon's
  std::string pool;
  std::string udp_interface;  // empty: 127.0.0.1
  std::string security_dir;   // secure mode when not empty
  double lease_s = 10;
  uint32_t max_map_cells = 0;
  uint32_t max_maps = 0;
};

struct EndpointsCallbacks {
  using Info = eprosima::fastdds::dds::SampleInfo;
  std::function<void(wire::PlanRequest&&, const Info&)> on_request;
  std::function<void(wire::PlanCancel&&, const Info&)> on_cancel;
  std::function<void(wire::MapUpdate&&, const Info&)> on_map;
  std::function<void(wire::DaemonStatus&&, const Info&)> on_daemon_status;
  std::function<void(const wire::GuidPrefix&, const std::string& why, const std::vector<std::string>& lost_identities)>
      on_participant_gone;
  std::function<void()> on_match_change;
  // Secure mode: a reader of answers in an identity's partition appeared (its writers may be made now).
  std::function<void(const std::string& identity)> on_identity_reader;
  // A writer whose QoS cannot match one of the daemon's readers (e.g. a map writer that is not
  // transient local): Fast DDS never matches them, and says nothing unless asked.
  std::function<void(const std::string& topic, const std::string& policy)> on_incompatible_writer;
  std::function<void(const std::string& topic, const std::string& what)> on_error;
};

class DaemonEndpoints : public ReplyWriters {
 public:
  // Joins the domain. Throws std::runtime_error naming what failed (in secure mode: the permissions).
  DaemonEndpoints(EndpointsConfig config, EndpointsCallbacks callbacks, PeerRegistry& peers,
                  std::shared_ptr<wire::RefusalLog> refusals);
  ~DaemonEndpoints() override;

  bool write_daemon_status(wire::DaemonStatus& sample);
  const std::string& security_subject() const { return security_subject_; }
  bool secure() const { return !config_.security_dir.empty(); }

  // ReplyWriters (the outbox's thread).
  std::optional<Clock::time_point> status_matched(const ReplyRoute& route) override;
  std::optional<Clock::time_point> solution_matched(const ReplyRoute& route) override;
  bool write_status(const ReplyRoute& route, wire::PlanStatus& sample) override;
  bool write_solution(const ReplyRoute& route, wire::PlanSolution& sample) override;
  // A watched path's validity (the watch checker's thread; keep-last: never blocks on a reader).
  bool write_validity(const ReplyRoute& route, wire::PathValidity& sample);
  // Secure mode: makes the answer writers of an identity whose readers appeared, so that they have
  // matched before its first request (the outbox's thread), and deletes those of an identity no
  // participant uses any more.
  void prepare_identity(const std::string& identity);
  void release_identity(const std::string& identity);
  std::size_t reply_identities() const;

  // Stops the listeners (no more input); then waits up to `ack_timeout` for the answers to be acknowledged.
  void stop_input();
  void wait_for_acknowledgments(double ack_timeout_s);
  // Leaves the domain.
  void close();

 private:
  struct ReplyPair;
  struct Impl;
  ReplyPair* pair_for(const ReplyRoute& route);

  EndpointsConfig config_;
  std::string security_subject_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bigha::service
