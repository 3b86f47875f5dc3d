#include "bigha/wire/topics.hpp"

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;

std::string pool_partition(std::string_view pool) { return "bigha.pool." + std::string(pool); }

namespace {

// Two kinds of topics:
//  - state, keyed by a small set of ids (maps, daemons): KEEP_LAST per key, transient local, so a
//    late joiner gets the last sample of every key;
//  - events of requests (requests, cancels, solutions, statuses): unkeyed, KEEP_ALL with a bounded
//    history. A volatile reliable writer drops a sample once every matched reader acknowledged it,
//    so in steady state the histories hold only the samples in flight; the bound caps the memory if
//    a reader stalls (the writer then blocks up to max_blocking_time, and the write fails). Nothing is
//    kept per request, so memory does not grow with the number of requests served.
struct TopicQos {
  bool transient_local = false;
  bool keep_all = false;
  int depth = 1;          // KEEP_LAST
  int max_samples = 0;    // KEEP_ALL: samples held at most (0 = unlimited)
};

TopicQos topic_qos(TopicKind kind) {
  switch (kind) {
    // A burst of 1,000 requests in one second must fit: the excess is rejected by the daemon, not lost.
    case TopicKind::kPlanRequest: return {false, true, 0, 4096};
    case TopicKind::kPlanCancel: return {false, true, 0, 1024};
    case TopicKind::kMapUpdate: return {true, false, 1, 0};
    // Solutions can be large (paths); each request publishes a few, and clients take them at once.
    case TopicKind::kPlanSolution: return {false, true, 0, 1024};
    // ACCEPTED, EXECUTING and the terminal status of every request; a burst of rejections must fit.
    case TopicKind::kPlanStatus: return {false, true, 0, 8192};
    case TopicKind::kDaemonStatus: return {true, false, 1, 0};
  }
  return {};
}

template <class Qos>
void apply(Qos& qos, TopicKind kind) {
  const TopicQos t = topic_qos(kind);
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  if (t.keep_all) {
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = t.max_samples;
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples_per_instance = t.max_samples;
    qos.resource_limits().allocated_samples = 64;
  } else {
    // Keyed state topics: a few keys (map ids, daemon names), one sample each. 0 = unlimited.
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = t.depth;
    qos.resource_limits().max_samples = 0;
    qos.resource_limits().max_instances = 0;
    qos.resource_limits().max_samples_per_instance = 0;
  }
}

}  // namespace

// Requests: the daemon must notice a client that died in the middle of a request (SIGKILL leaves no
// goodbye, and the participant lease is 10 s). The client asserts its request writer's liveliness
// every 250 ms (bigha::Client does); a daemon's request reader sees it lapse after 1 s and ends that
// writer's requests. MANUAL_BY_TOPIC, not AUTOMATIC: in Fast DDS 2.9 any live AUTOMATIC writer of a
// reader keeps every other AUTOMATIC writer of it alive (eProsima/Fast-DDS#4373, fixed in 2.10+ by
// #4501), so a killed client would go unnoticed while another client runs.
// (Duration_t(seconds, nanoseconds) needs nanoseconds < 1e9: Fast DDS 2.9 loops for ever on 1e9.)
constexpr double kRequestLivelinessLeaseS = 1.0;

// A reliable reader drops the samples of a writer it has not matched yet (or, in secure mode, whose
// keys it has not received yet); the writer resends them after its next heartbeat. Fast DDS's default
// period of 3 s made a request or map sent right after a new endpoint matched take 3 s (measured:
// `bigha map publish` against a secure daemon 3.0 s instead of 0.2 s). Heartbeats are only sent while
// samples are unacknowledged, so a short period costs nothing in steady state.
const eprosima::fastrtps::Duration_t kHeartbeatPeriod(0, 100000000);

dds::DataWriterQos writer_qos(TopicKind kind) {
  dds::DataWriterQos qos = dds::DataWriterQos();
  apply(qos, kind);
  if (kind == TopicKind::kPlanRequest) {
    qos.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(kRequestLivelinessLeaseS);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(kRequestLivelinessAssertS);
  }
  qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  // The clients' content filter (client_filter.hpp) is evaluated where samples arrive, not by the
  // writer: Fast DDS 2.9's writer-side filtering made the daemon's memory grow without bound under
  // the soak (+6.7% in 30 s, against +2.7% with reader-side filtering).
  qos.writer_resource_limits().reader_filters_allocation = eprosima::fastrtps::ResourceLimitedContainerConfig(0, 0, 0);
  // Keep the default PREALLOCATED_WITH_REALLOC memory policy: the samples hold unbounded sequences.
  return qos;
}

dds::DataReaderQos reader_qos(TopicKind kind) {
  dds::DataReaderQos qos = dds::DataReaderQos();
  apply(qos, kind);
  if (kind == TopicKind::kPlanRequest) {
    qos.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(kRequestLivelinessLeaseS);
  }
  return qos;
}

}  // namespace bigha::wire
