#include "bigha/wire/topics.hpp"

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;

std::string pool_partition(std::string_view pool) { return "bigha.pool." + std::string(pool); }

bool declares_readers_first(const std::vector<uint8_t>& user_data) {
  return std::string_view(reinterpret_cast<const char*>(user_data.data()), user_data.size()) == kReadersFirstUserData;
}

namespace {
constexpr std::string_view kIdentityInfix = ".id.";
constexpr std::size_t kMaxSubjectInPartition = 200;
}  // namespace

bool subject_fits_partition(std::string_view subject) {
  return !subject.empty() && subject.size() <= kMaxSubjectInPartition &&
         subject.find_first_of("*?[]\\") == std::string_view::npos;
}

std::string identity_partition(std::string_view pool, std::string_view subject) {
  return pool_partition(pool) + std::string(kIdentityInfix) + std::string(subject);
}

std::string identity_partitions_pattern(std::string_view pool) { return identity_partition(pool, "*"); }

std::optional<std::string> subject_of_partition(std::string_view pool, std::string_view partition) {
  const std::string prefix = pool_partition(pool) + std::string(kIdentityInfix);
  if (partition.size() <= prefix.size() || partition.substr(0, prefix.size()) != prefix) return std::nullopt;
  std::string subject(partition.substr(prefix.size()));
  if (!subject_fits_partition(subject)) return std::nullopt;
  return subject;
}

namespace {

// Two kinds of topics:
//  - state, keyed by a small set of ids (maps, daemons): KEEP_LAST 1 per key, transient local, so a
//    late joiner gets the last sample of every key;
//  - events of requests (requests, cancels, solutions, statuses), unkeyed: nothing is kept per
//    request, so memory does not grow with the number of requests served. A volatile reliable
//    writer drops a sample once every matched reader acknowledged it, so its history holds only
//    the samples in flight.
// The daemon's answers are KEEP_LAST: a reader that stops acknowledging (one that never takes its
// samples) makes the writer drop that reader's oldest unacknowledged samples instead of blocking
// every write for max_blocking_time and starving the other readers (measured with KEEP_ALL: writes
// blocked 100 ms each and the other readers got 257 of 2000 samples; KEEP_LAST: no block, all 2000).
// The depth bounds the writer's memory with such a reader and must cover everything written to the
// healthy readers within one acknowledgement round trip (heartbeats every 100 ms).
// The clients' request and cancel writers are KEEP_ALL (bounded): a daemon takes its samples at once;
// the daemon's readers of them are KEEP_LAST (reader_side says why).
struct TopicQos {
  bool transient_local = false;
  bool keep_all = false;
  int depth = 1;          // KEEP_LAST
  int max_samples = 0;    // KEEP_ALL: samples held at most
};

TopicQos writer_side(TopicKind kind, bool per_identity) {
  // Secure mode: one answer writer per identity, whose only readers are that identity's (a few
  // requests at a time), so shallow histories bound the memory per identity.
  if (per_identity && kind == TopicKind::kPlanSolution) return {false, false, 16, 0};
  if (per_identity && (kind == TopicKind::kPlanStatus || kind == TopicKind::kPathValidity)) return {false, false, 64, 0};
  switch (kind) {
    // A burst of 1,000 requests in one second must fit: the excess is rejected by the daemon, not lost.
    case TopicKind::kPlanRequest: return {false, true, 0, 4096};
    case TopicKind::kPlanCancel: return {false, true, 0, 1024};
    case TopicKind::kMapUpdate: return {true, false, 1, 0};
    // Solutions can be large (paths of limits.max_path_states states), and come in bursts: the reply
    // outbox paces them (solution_pace) so that no sample leaves the history before a healthy reader
    // had a heartbeat period and a repair to acknowledge it (measured with 16 and no pacing: 196
    // of ~3,000 solutions lost in 24 of 100 fresh clients' first plans; with 64: none in 60).
    case TopicKind::kPlanSolution: return {false, false, 64, 0};
    // ACCEPTED, EXECUTING and the terminal status of every request; a burst of rejections must fit.
    case TopicKind::kPlanStatus: return {false, false, 4096, 0};
    case TopicKind::kDaemonStatus: return {true, false, 1, 0};
    // One per watched request and map version: two versions' worth of a daemon's default 256
    // watches (limits.max_watches) at once; each of them small (about 1 KB).
    case TopicKind::kPathValidity: return {false, false, 512, 0};
  }
  return {};
}

TopicQos reader_side(TopicKind kind) {
  switch (kind) {
    // The daemon's intake is KEEP_LAST, not KEEP_ALL: a reliable reader holds the samples that
    // arrive after a missing one (lost on a full shared-memory port) until the writer repairs the
    // gap, and a KEEP_ALL history that those samples fill refuses the repair itself, for ever. Three
    // flooding peers (tests/security/test_id_flood.cpp) wedged the daemon's request and cancel
    // readers that way: no request of anyone was taken again, the victim's timed out, the daemon's
    // transport threads spun on the refused resends. A keep-last history makes room by dropping its
    // oldest sample, so a flood cannot wedge the intake; the depth still takes a burst of 1,000
    // requests that the daemon then refuses or serves. The oldest sample may be another peer's: a
    // flood that outruns the daemon's listener by more than the depth can push out a victim's
    // request, so bigha's client writes a request again when no status came
    // (ClientOptions::resend_after_s).
    case TopicKind::kPlanRequest: return {false, false, 4096, 0};
    case TopicKind::kPlanCancel: return {false, false, 1024, 0};
    case TopicKind::kMapUpdate: return {true, false, 1, 0};
    case TopicKind::kPlanSolution: return {false, true, 0, 256};
    case TopicKind::kPlanStatus: return {false, true, 0, 4096};
    case TopicKind::kDaemonStatus: return {true, false, 1, 0};
    case TopicKind::kPathValidity: return {false, true, 0, 4096};
  }
  return {};
}

bool keyed(TopicKind kind) { return kind == TopicKind::kMapUpdate || kind == TopicKind::kDaemonStatus; }

template <class Qos>
void apply(Qos& qos, const TopicQos& t, bool is_keyed, int32_t max_instances) {
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  // Liveliness, deadline and ownership stay the DDS defaults (AUTOMATIC, infinite): any writer with
  // default QoS matches. Dead clients are found by their participant's lease (participant.hpp).
  // Same-host data sharing would put each writer's whole history in /dev/shm at the type's largest
  // size (80 MB for a map update): transports only.
  qos.data_sharing().off();
  if (t.keep_all) {
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = t.max_samples;
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples_per_instance = t.max_samples;
    qos.resource_limits().allocated_samples = 16;
  } else {
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = t.depth;
    if (is_keyed) {
      qos.resource_limits().max_instances = max_instances;
      qos.resource_limits().max_samples_per_instance = t.depth;
      qos.resource_limits().max_samples = max_instances * t.depth;
    } else {
      qos.resource_limits().max_instances = 1;
      qos.resource_limits().max_samples_per_instance = t.depth;
      qos.resource_limits().max_samples = t.depth;
    }
    qos.resource_limits().allocated_samples = 1;
  }
  qos.resource_limits().extra_samples = 1;
}

// A reliable reader drops the samples of a writer it has not matched yet (or, in secure mode, whose
// keys it has not received yet); the writer resends them after its next heartbeat. Fast DDS's default
// period of 3 s made a request or map sent right after a new endpoint matched take 3 s (measured:
// `bigha map publish` against a secure daemon 3.0 s instead of 0.2 s). Heartbeats are only sent while
// samples are unacknowledged, so a short period costs nothing in steady state.
const eprosima::fastrtps::Duration_t kHeartbeatPeriod(0, 100000000);

// A fresh volatile reader holds a writer's first sample until it learns which earlier sequence
// numbers it may skip: from the GAP a writer sends when it matches the reader (only when its history
// is not empty, and lost when the reader did not know the writer yet) or from a heartbeat. The reader
// asks for that heartbeat with its "initial" acknack, every initialAcknackDelay until one comes (Fast
// DDS 2.9: WriterProxy::perform_initial_ack_nack; the writer answers a preemptive acknack with a
// heartbeat). At the default 70 ms, a fresh bigha client's ACCEPTED and solution 0 waited 60-190 ms
// for the writer's periodic heartbeat in 14 of 20 first plans (bench/fresh_clients.cpp), though the
// daemon wrote them at once. Only the answer readers ask that often: the daemon's own readers keep
// the default. A reader repeats the ask until the writer's first heartbeat, and a writer that never
// sends one (it left, or it never wrote) would be asked every 2 ms until its lease ends: with every
// reader of the daemon doing that, 3 flood processes that exited kept bighad's shared-memory thread
// busy opening their ports and a victim went unanswered for 60 s (security.id_flood, 1 run in 3).
const eprosima::fastrtps::Duration_t kAnswerInitialAcknackDelay(0, 2000000);


}  // namespace

dds::DataWriterQos writer_qos(TopicKind kind, bool per_identity) {
  dds::DataWriterQos qos = dds::DataWriterQos();
  // A writer's instances are the keys it writes itself (a client's map ids, a daemon's name).
  apply(qos, writer_side(kind, per_identity), keyed(kind), 0);
  if (keyed(kind)) {
    qos.resource_limits().max_instances = 0;
    qos.resource_limits().max_samples = 0;
  }
  qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  // A KEEP_ALL writer whose history is full waits this long for acknowledgements, then the write fails.
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100000000);
  // The clients' content filter (client_filter.hpp) is evaluated where samples arrive, not by the
  // writer: Fast DDS 2.9's writer-side filtering made the daemon's memory grow without bound under
  // the soak (+6.7% in 30 s, against +2.7% with reader-side filtering).
  qos.writer_resource_limits().reader_filters_allocation = eprosima::fastrtps::ResourceLimitedContainerConfig(0, 0, 0);
  // Allocations of the size each sample needs, reused: the bounded types' largest sizes (a map
  // update's 80 MB) would make a preallocating history reserve that much per sample.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

dds::DataReaderQos reader_qos(TopicKind kind, const ReaderLimits& limits) {
  dds::DataReaderQos qos = dds::DataReaderQos();
  apply(qos, reader_side(kind), keyed(kind), limits.max_instances);
  if (kind == TopicKind::kPlanStatus || kind == TopicKind::kPlanSolution || kind == TopicKind::kPathValidity) {
    qos.reliable_reader_qos().times.initialAcknackDelay = kAnswerInitialAcknackDelay;
  }
  // Preallocated at the (guarded) type's largest size: Fast DDS refuses a larger sample as it
  // arrives, before storing it, and never allocates more than max_samples of them. The buffers are
  // zero pages until written, so a sample costs the memory it fills, not the bound.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  return qos;
}

SolutionPace solution_pace(bool per_identity) {
  // A sample leaves a keep-last history of depth D after D newer ones; with at most `burst` at once
  // and `rate_per_s` after that, that takes (D - burst) / rate: 160 ms for both, above the 100 ms
  // heartbeat period plus a resend.
  const int depth = writer_side(TopicKind::kPlanSolution, per_identity).depth;
  return per_identity ? SolutionPace{75.0, 4} : SolutionPace{300.0, depth / 4};
}

int32_t writer_max_samples(TopicKind kind, bool per_identity) {
  const TopicQos t = writer_side(kind, per_identity);
  return (t.keep_all ? t.max_samples : t.depth) + 1;
}

int32_t reader_max_samples(TopicKind kind, const ReaderLimits& limits) {
  const TopicQos t = reader_side(kind);
  return (t.keep_all ? t.max_samples : (keyed(kind) ? limits.max_instances * t.depth : t.depth)) + 1;
}

}  // namespace bigha::wire
