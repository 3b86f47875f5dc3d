#include "daemon_endpoints.hpp"

#include <stdexcept>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <spdlog/spdlog.h>

#include "bigha/wire/endpoints.hpp"
#include "bigha/wire/matched_peers.hpp"
#include "bigha/wire/topics.hpp"
#include "bigha/wire/wire_topics.hpp"

namespace bigha::service {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// A reader listener that also reports writers whose QoS can never match.
template <class Sample>
class DaemonReaderListener : public wire::TakeListener<Sample> {
 public:
  DaemonReaderListener(typename wire::TakeListener<Sample>::OnSample on_sample,
                       typename wire::TakeListener<Sample>::OnError on_error,
                       std::function<void(const std::string&, const std::string&)> on_incompatible)
      : wire::TakeListener<Sample>(std::move(on_sample), std::move(on_error)), on_incompatible_(std::move(on_incompatible)) {}
  void on_requested_incompatible_qos(dds::DataReader* reader, const dds::RequestedIncompatibleQosStatus& status) override {
    try {
      if (!on_incompatible_) return;
      std::string policy = "QoS policy " + std::to_string(status.last_policy_id);
      if (status.last_policy_id == dds::DURABILITY_QOS_POLICY_ID) policy = "durability";
      if (status.last_policy_id == dds::RELIABILITY_QOS_POLICY_ID) policy = "reliability";
      on_incompatible_(reader->get_topicdescription()->get_name(), policy);
    } catch (...) {
    }
  }

 private:
  std::function<void(const std::string&, const std::string&)> on_incompatible_;
};

}  // namespace

struct DaemonEndpoints::ReplyPair {
  dds::Publisher* publisher = nullptr;
  dds::DataWriter* status = nullptr;
  dds::DataWriter* solution = nullptr;
  dds::DataWriter* validity = nullptr;  // bigha/path_validity: watched paths re-validated (watch_checker.hpp)
  std::unique_ptr<wire::MatchingWriterListener> status_listener, solution_listener;

  // The answer writers (the publisher made): statuses and solutions, each with a listener of its
  // matches. False when Fast DDS refuses one.
  bool make_writers(const wire::WireTopics& topics, const std::function<void()>& on_match_change, bool per_identity) {
    status_listener = std::make_unique<wire::MatchingWriterListener>(on_match_change);
    solution_listener = std::make_unique<wire::MatchingWriterListener>(on_match_change);
    try {
      status = wire::create_writer({}, publisher, topics.status, wire::TopicKind::kPlanStatus, status_listener.get(), per_identity);
      solution = wire::create_writer({}, publisher, topics.solution, wire::TopicKind::kPlanSolution, solution_listener.get(),
                                     per_identity);
    } catch (const wire::EndpointRefused&) {
      return false;
    }
    // Optional: permissions written before issue 24 do not grant bigha/path_validity; planning
    // works without it, watches then reach nobody.
    try {
      validity = wire::create_writer({}, publisher, topics.validity, wire::TopicKind::kPathValidity, nullptr, per_identity);
    } catch (const wire::EndpointRefused&) {
      spdlog::warn("no writer of {} (the permissions do not grant it): watched requests get no path validity", wire::kPathValidityTopic);
    }
    return true;
  }
};

// Discovery events of the daemon's participant: identities of writers, participants that left.
class DiscoveryListener : public dds::DomainParticipantListener {
 public:
  DiscoveryListener(PeerRegistry& peers, EndpointsCallbacks& callbacks, std::string pool)
      : peers_(peers), callbacks_(callbacks), pool_(std::move(pool)) {}
  void on_participant_discovery(dds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    try {
      using S = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
      if (info.status != S::REMOVED_PARTICIPANT && info.status != S::DROPPED_PARTICIPANT) return;
      const wire::GuidPrefix prefix = info.info.m_guid.guidPrefix;
      const std::vector<std::string> lost = peers_.participant_gone(prefix);
      if (callbacks_.on_participant_gone) {
        callbacks_.on_participant_gone(prefix,
                                       info.status == S::DROPPED_PARTICIPANT ? "its participant's lease expired"
                                                                             : "it left the DDS domain",
                                       lost);
      }
    } catch (const std::exception& e) {
      spdlog::error("participant discovery: {}", e.what());
    } catch (...) {
    }
  }
  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    try {
      if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER || !callbacks_.on_identity_reader) return;
      const std::string topic = info.info.topicName().to_string();
      if (topic != wire::kPlanStatusTopic && topic != wire::kPlanSolutionTopic) return;
      for (const auto& p : info.info.m_qos.m_partition.getNames()) {
        if (auto subject = wire::subject_of_partition(pool_, p)) callbacks_.on_identity_reader(wire::subject_identity(*subject));
      }
    } catch (...) {
    }
  }
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    try {
      using S = rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
      if (info.status == S::REMOVED_WRITER) {
        peers_.writer_gone(info.info.guid());
      } else {
        const auto& user_data = info.info.m_qos.m_userData.data_vec();
        peers_.writer_seen(info.info.guid(), info.info.m_qos.m_partition.getNames(),
                           std::vector<uint8_t>(user_data.begin(), user_data.end()));
      }
    } catch (...) {
    }
  }

 private:
  PeerRegistry& peers_;
  EndpointsCallbacks& callbacks_;
  const std::string pool_;
};

struct DaemonEndpoints::Impl {
  EndpointsCallbacks callbacks;
  DiscoveryListener discovery;
  std::vector<std::unique_ptr<dds::DataReaderListener>> reader_listeners;
  ReplyPair shared;  // plain mode
  mutable std::mutex pairs_mutex;
  std::map<std::string, std::unique_ptr<ReplyPair>> pairs;  // secure mode, by identity
  // Declared last: destroyed first, while the listeners it calls still exist.
  wire::ParticipantPtr participant;
  wire::WireTopics topics;
  dds::Publisher* pool_publisher = nullptr;
  dds::Subscriber* pool_subscriber = nullptr;
  dds::Subscriber* identity_subscriber = nullptr;  // secure mode: requests, cancels, maps of every identity
  dds::DataWriter* daemon_status_writer = nullptr;
  std::vector<dds::DataReader*> readers;

  Impl(EndpointsCallbacks cb, PeerRegistry& peers, std::string pool)
      : callbacks(std::move(cb)), discovery(peers, callbacks, std::move(pool)) {}
};

DaemonEndpoints::DaemonEndpoints(EndpointsConfig config, EndpointsCallbacks callbacks, PeerRegistry& peers,
                                 std::shared_ptr<wire::RefusalLog> refusals)
    : config_(std::move(config)), impl_(std::make_unique<Impl>(std::move(callbacks), peers, config_.pool)) {
  wire::ParticipantConfig pc;
  pc.domain_id = config_.domain_id;
  pc.name = "bighad/" + config_.name;
  if (!config_.udp_interface.empty()) pc.udp_interface = config_.udp_interface;
  pc.security_dir = config_.security_dir;
  pc.lease_s = config_.lease_s;
  pc.listener = &impl_->discovery;
  impl_->participant = wire::create_participant(pc);
  if (secure()) {
    security_subject_ = wire::security_subject(config_.security_dir);
    spdlog::info("secure mode (DDS Security: authenticated, access-controlled, encrypted) as '{}', files in {}",
                 security_subject_, config_.security_dir);
  }
  dds::DomainParticipant* p = impl_->participant.get();
  impl_->topics = wire::make_wire_topics(p, std::move(refusals), {config_.max_map_cells});

  const std::string pool = wire::pool_partition(config_.pool);
  impl_->pool_publisher = wire::create_publisher(impl_->participant, wire::with_partition(dds::PUBLISHER_QOS_DEFAULT, pool));
  impl_->pool_subscriber = p->create_subscriber(wire::with_partition(dds::SUBSCRIBER_QOS_DEFAULT, pool));
  impl_->identity_subscriber =
      secure() ? p->create_subscriber(wire::with_partition(dds::SUBSCRIBER_QOS_DEFAULT, wire::identity_partitions_pattern(config_.pool)))
               : impl_->pool_subscriber;
  if (!impl_->pool_publisher || !impl_->pool_subscriber || !impl_->identity_subscriber) {
    throw std::runtime_error("cannot create a DDS publisher or subscriber");
  }

  EndpointsCallbacks& cb = impl_->callbacks;
  const wire::EndpointOwner owner{security_subject_, config_.security_dir};
  auto add_reader = [&](dds::Subscriber* sub, dds::Topic* topic, wire::TopicKind kind, auto listener, int32_t instances) {
    wire::ReaderLimits limits;
    limits.max_instances = instances;
    impl_->readers.push_back(wire::create_reader(owner, sub, topic, kind, listener.get(), limits));
    impl_->reader_listeners.push_back(std::move(listener));
  };
  add_reader(impl_->identity_subscriber, impl_->topics.request, wire::TopicKind::kPlanRequest,
             std::make_unique<DaemonReaderListener<wire::PlanRequest>>(cb.on_request, cb.on_error, cb.on_incompatible_writer), 1);
  add_reader(impl_->identity_subscriber, impl_->topics.cancel, wire::TopicKind::kPlanCancel,
             std::make_unique<DaemonReaderListener<wire::PlanCancel>>(cb.on_cancel, cb.on_error, cb.on_incompatible_writer), 1);
  // One instance per map id the daemon may hold, and room for two more in flight.
  add_reader(impl_->identity_subscriber, impl_->topics.map, wire::TopicKind::kMapUpdate,
             std::make_unique<DaemonReaderListener<wire::MapUpdate>>(cb.on_map, cb.on_error, cb.on_incompatible_writer),
             static_cast<int32_t>(config_.max_maps + 2));
  add_reader(impl_->pool_subscriber, impl_->topics.daemon_status, wire::TopicKind::kDaemonStatus,
             std::make_unique<DaemonReaderListener<wire::DaemonStatus>>(cb.on_daemon_status, cb.on_error, nullptr),
             BIGHA_MAX_MAPS_LISTED);

  // The answer writers before the daemon_status writer: DDS announces a participant's writers in
  // the order they are made, on one reliable stream, so a peer that has seen this daemon's status
  // already knows its answer writers. A reader that learns of a writer only after the writer sent
  // it samples loses them (Cyclone DDS takes its first heartbeat as the start), so a client that
  // writes its request the moment it sees the status must already know them.
  if (!secure()) {
    ReplyPair& s = impl_->shared;
    s.publisher = impl_->pool_publisher;
    if (!s.make_writers(impl_->topics, cb.on_match_change, false)) {
      throw std::runtime_error("cannot create the writers of plan statuses and solutions");
    }
  }
  impl_->daemon_status_writer =
      wire::create_writer(owner, impl_->pool_publisher, impl_->topics.daemon_status, wire::TopicKind::kDaemonStatus);
}

DaemonEndpoints::~DaemonEndpoints() { close(); }

DaemonEndpoints::ReplyPair* DaemonEndpoints::pair_for(const ReplyRoute& route) {
  if (!secure()) return &impl_->shared;
  constexpr std::string_view kSubject = "subject:";
  if (route.identity.compare(0, kSubject.size(), kSubject) != 0) return nullptr;
  const std::string subject = route.identity.substr(kSubject.size());
  std::lock_guard lock(impl_->pairs_mutex);
  auto it = impl_->pairs.find(route.identity);
  if (it != impl_->pairs.end()) return it->second.get();
  if (!impl_->participant || impl_->pairs.size() >= wire::kMaxReplyIdentities || !wire::subject_fits_partition(subject)) {
    return nullptr;
  }
  // This identity's own partition: only its grant lets a reader match these writers.
  auto pair = std::make_unique<ReplyPair>();
  pair->publisher = wire::create_publisher(
      impl_->participant, wire::with_partition(dds::PUBLISHER_QOS_DEFAULT, wire::identity_partition(config_.pool, subject)));
  if (pair->publisher == nullptr) return nullptr;
  if (!pair->make_writers(impl_->topics, impl_->callbacks.on_match_change, true)) {
    wire::delete_publisher(impl_->participant, pair->publisher);
    return nullptr;
  }
  spdlog::info("answer writers for {} made ({} identities)", route.identity, impl_->pairs.size() + 1);
  return impl_->pairs.emplace(route.identity, std::move(pair)).first->second.get();
}

void DaemonEndpoints::prepare_identity(const std::string& identity) {
  ReplyRoute route;
  route.identity = identity;
  pair_for(route);
}

void DaemonEndpoints::release_identity(const std::string& identity) {
  std::unique_ptr<ReplyPair> pair;
  {
    std::lock_guard lock(impl_->pairs_mutex);
    auto it = impl_->pairs.find(identity);
    if (it == impl_->pairs.end()) return;
    pair = std::move(it->second);
    impl_->pairs.erase(it);
  }
  wire::delete_publisher(impl_->participant, pair->publisher);
  spdlog::info("answer writers for {} deleted: no participant of it is left", identity);
}

std::size_t DaemonEndpoints::reply_identities() const {
  std::lock_guard lock(impl_->pairs_mutex);
  return secure() ? impl_->pairs.size() : 1;
}

std::optional<ReplyWriters::Clock::time_point> DaemonEndpoints::status_matched(const ReplyRoute& route) {
  ReplyPair* p = pair_for(route);
  if (p == nullptr) return std::nullopt;
  return p->status_listener->peers.matched_since(route.participant);
}

std::optional<ReplyWriters::Clock::time_point> DaemonEndpoints::solution_matched(const ReplyRoute& route) {
  ReplyPair* p = pair_for(route);
  if (p == nullptr) return std::nullopt;
  return p->solution_listener->peers.matched_since(route.participant);
}

bool DaemonEndpoints::write_status(const ReplyRoute& route, wire::PlanStatus& sample) {
  ReplyPair* p = pair_for(route);
  return p && wire::write_sample(p->status, &sample);
}

bool DaemonEndpoints::write_solution(const ReplyRoute& route, wire::PlanSolution& sample) {
  ReplyPair* p = pair_for(route);
  return p && wire::write_sample(p->solution, &sample);
}

bool DaemonEndpoints::write_validity(const ReplyRoute& route, wire::PathValidity& sample) {
  // Secure mode: only an identity whose answer writers exist (its request was answered through them).
  ReplyPair* p = nullptr;
  if (!secure()) {
    p = &impl_->shared;
  } else {
    std::lock_guard lock(impl_->pairs_mutex);
    auto it = impl_->pairs.find(route.identity);
    if (it != impl_->pairs.end()) p = it->second.get();
  }
  return p && wire::write_sample(p->validity, &sample);
}

bool DaemonEndpoints::write_daemon_status(wire::DaemonStatus& sample) {
  return wire::write_sample(impl_->daemon_status_writer, &sample);
}

void DaemonEndpoints::stop_input() {
  for (auto* r : impl_->readers) r->set_listener(nullptr);
}

void DaemonEndpoints::wait_for_acknowledgments(double ack_timeout_s) {
  const eprosima::fastrtps::Duration_t timeout(ack_timeout_s);
  std::vector<dds::DataWriter*> writers;
  if (!secure()) {
    writers = {impl_->shared.status, impl_->shared.solution, impl_->shared.validity};
  } else {
    std::lock_guard lock(impl_->pairs_mutex);
    for (const auto& [id, p] : impl_->pairs) writers.insert(writers.end(), {p->status, p->solution, p->validity});
  }
  for (auto* w : writers) {
    if (w) w->wait_for_acknowledgments(timeout);
  }
}

void DaemonEndpoints::close() {
  if (!impl_ || !impl_->participant) return;
  stop_input();
  {
    std::lock_guard lock(impl_->pairs_mutex);
    impl_->participant.reset();
    impl_->pairs.clear();
  }
}

}  // namespace bigha::service
