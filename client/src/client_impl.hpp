#pragma once
// The client's state, one object shared by its units (like service/ is split): client_endpoints.cpp
// (the participant, its readers and writers, the Impl's life), client_discovery.cpp (daemons heard,
// liveness, the daemon a request goes to), client_requests.cpp (the request table: plan, cancel and
// the answers) and client_maps.cpp (the map publisher and its republishing). Private to the library.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "bigha/client/client.hpp"
#include "bigha/wire/matched_peers.hpp"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/topics.hpp"
#include "bigha/wire/wire_topics.hpp"
#include "daemon_directory.hpp"
#include "plan_state.hpp"

namespace eprosima::fastdds::dds {
class ContentFilteredTopic;
class DataWriter;
class DataWriterListener;
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace bigha {

namespace client_detail {
using Clock = std::chrono::steady_clock;
inline Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace client_detail

struct Client::Impl {
  using Clock = client_detail::Clock;
  using Info = eprosima::fastdds::dds::SampleInfo;
  ClientOptions options;
  int domain_id = 0;
  std::shared_ptr<wire::RefusalLog> refusals = std::make_shared<wire::RefusalLog>();
  std::shared_ptr<client_detail::DaemonDirectory> daemons = std::make_shared<client_detail::DaemonDirectory>();
  std::atomic<uint64_t> ignored{0};
  // Declared before the participant: destroyed after it, so no DDS thread calls a deleted listener.
  std::vector<std::unique_ptr<eprosima::fastdds::dds::DataReaderListener>> reader_listeners;
  wire::MatchingWriterListener request_listener;  // the daemons' request readers this client's writer matched
  std::unique_ptr<wire::MatchingWriterListener> map_listener;
  wire::TakeListener<wire::PlanStatus>* status_listener = nullptr;
  wire::TakeListener<wire::PlanSolution>* solution_listener = nullptr;

  wire::ParticipantPtr participant;
  std::string security_subject;  // secure mode: the subject of this participant's certificate
  std::string requester;         // "guid:<this participant>": what the daemons write into its answers
  std::string identity;          // how the daemons know it (plain: requester; secure: its subject)
  wire::WireTopics topics;
  eprosima::fastdds::dds::Publisher* publisher = nullptr;        // requests, cancels, maps (secure mode: this identity's partition)
  eprosima::fastdds::dds::Subscriber* subscriber = nullptr;      // answers (secure mode: this identity's partition)
  eprosima::fastdds::dds::Subscriber* pool_subscriber = nullptr; // daemon statuses
  // Every client reads daemon statuses. In secure mode the endpoints of planning and of publishing
  // maps are made on first use: the permissions may grant a participant only one of the two (a mapper
  // cannot plan, a planner cannot publish maps), and Fast DDS refuses (and logs) the endpoints they
  // do not grant. Set once under endpoints_mutex and never changed until the Client goes.
  std::mutex endpoints_mutex;
  std::atomic<eprosima::fastdds::dds::DataWriter*> request_writer{nullptr};
  eprosima::fastdds::dds::DataWriter* cancel_writer = nullptr;
  eprosima::fastdds::dds::DataReader* solution_reader = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader = nullptr;
  std::string planning_refused;  // why the planning endpoints could not be made (then not tried again)
  eprosima::fastdds::dds::DataWriter* map_writer = nullptr;
  std::string maps_refused;

  mutable std::mutex mutex;
  std::map<std::string, std::shared_ptr<PlanHandle::State>> requests;
  // Watched requests (PlanRequest::watch), also after their terminal status: until cancel(), a
  // replacement, or a terminal status other than SUCCEEDED.
  std::map<std::string, std::shared_ptr<PlanHandle::State>> watched;
  eprosima::fastdds::dds::DataReader* validity_reader = nullptr;  // null when the permissions refuse it

  // Maps this client published, kept to re-send the full map to late-joining daemons after patches.
  std::mutex maps_mutex;
  struct LocalMap {
    GridMap grid;
    uint32_t epoch = 1;
    uint64_t version = 0;
    bool last_was_patch = false;
    bool new_epoch = false;  // start_new_map_epoch() was called
  };
  std::map<std::string, LocalMap> local_maps;
  std::mutex republish_mutex;
  std::condition_variable republish_cv;
  bool republish_pending = false;
  bool stopping = false;
  std::thread republisher;


  // ---- endpoints (client_endpoints.cpp)
  explicit Impl(ClientOptions opts);
  ~Impl();
  // A reader with the project's QoS; throws ClientError with the refusal.
  eprosima::fastdds::dds::DataReader* create_reader(eprosima::fastdds::dds::Subscriber* sub,
                                                    eprosima::fastdds::dds::TopicDescription* topic, wire::TopicKind kind,
                                                    eprosima::fastdds::dds::DataReaderListener* listener);
  // A reader of `topic` handing its samples to `fn`; the listener lives as long as the Impl.
  template <class Sample>
  wire::TakeListener<Sample>* make_reader(eprosima::fastdds::dds::Subscriber* sub, eprosima::fastdds::dds::TopicDescription* topic,
                                          wire::TopicKind kind, std::function<void(Sample&&, const Info&)> fn,
                                          eprosima::fastdds::dds::DataReader** out = nullptr) {
    auto listener = std::make_unique<wire::TakeListener<Sample>>(std::move(fn), nullptr);
    eprosima::fastdds::dds::DataReader* r = create_reader(sub, topic, kind, listener.get());
    if (out) *out = r;
    auto* raw = listener.get();
    reader_listeners.push_back(std::move(listener));
    return raw;
  }
  // `topic` restricted to the answers addressed to this participant (a DDS content filter).
  eprosima::fastdds::dds::ContentFilteredTopic* own_samples_of(eprosima::fastdds::dds::Topic* topic);
  // A writer with the project's QoS on this client's publisher; throws ClientError with the refusal.
  eprosima::fastdds::dds::DataWriter* make_writer(eprosima::fastdds::dds::Topic* topic, wire::TopicKind kind,
                                                  eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
                                                  std::string_view user_data = {});
  // The request and cancel writers and the solution and status readers (secure mode: on the first
  // plan() or cancel()). Throws ClientError when they cannot be made, and on every later call.
  void ensure_planning_endpoints();
  // The map writer (secure mode: on the first publish_map()). Throws ClientError when it cannot be made.
  eprosima::fastdds::dds::DataWriter* ensure_map_writer();

  // ---- the request table (client_requests.cpp)
  // The request an answer names, when it comes from the participant of the daemon asked.
  std::shared_ptr<PlanHandle::State> request_of(const std::string& id, const Info& info);
  void on_solution(const wire::PlanSolution& s, const Info& info);
  void on_status(const wire::PlanStatus& s, const Info& info);
  void on_validity(const wire::PathValidity& v, const Info& info);

  // ---- discovery and liveness (client_discovery.cpp)
  void on_daemon_status(const wire::DaemonStatus& s, const Info& info);
  bool usable(const client_detail::DaemonDirectory::Seen& d) const;
  std::vector<DaemonInfo> live_infos() const;
  // Waits until a live daemon (the named one, if any) is there and, with `matched`, usable.
  std::vector<client_detail::DaemonDirectory::Seen> wait_daemons(double timeout_s, const std::string& wanted, bool matched) const;
  std::string no_daemon_message(const std::string& wanted) const;
  client_detail::DaemonDirectory::Seen pick_daemon();
  void wait_for_writer_match(const wire::MatchedPeers& peers, const std::vector<wire::GuidPrefix>& participants) const;

  // ---- the map publisher (client_maps.cpp)
  void schedule_republish();
  void republish_loop();
  // What the daemons report of `map_id`: the highest (epoch, version) a daemon holds for its owner.
  struct Reported {
    bool held = false;
    uint32_t epoch = 0;
    uint64_t version = 0;
    std::string owner;
  };
  Reported reported(const std::string& map_id) const;
  void wait_acknowledged(const std::string& what);
};

}  // namespace bigha
