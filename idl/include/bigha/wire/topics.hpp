#pragma once
// Topic names, partitions and QoS of the bigha wire protocol (docs/WIRE.md is the contract). The
// daemon and the client both build their endpoints from these helpers, so their QoS always match.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace bigha::wire {

inline constexpr const char* kPlanRequestTopic = "bigha/plan_request";
inline constexpr const char* kPlanCancelTopic = "bigha/plan_cancel";
inline constexpr const char* kMapUpdateTopic = "bigha/map_update";
inline constexpr const char* kPlanSolutionTopic = "bigha/plan_solution";
inline constexpr const char* kPlanStatusTopic = "bigha/plan_status";
inline constexpr const char* kDaemonStatusTopic = "bigha/daemon_status";
inline constexpr const char* kPathValidityTopic = "bigha/path_validity";

inline constexpr const char* kDefaultPool = "default";

// A request writer's USER_DATA QoS: "this writer sends a request only once its participant's
// plan_status and plan_solution readers have matched the daemon's writers" (bigha's client does).
// A daemon then writes answers to that participant the moment they exist; to any other it holds the
// first answers until ReplyOutbox's settle has passed since its writers matched the readers (a
// reader that learns of a writer after the writer's first samples loses them). The claim concerns
// only the claimant's own answers: a peer that claims it falsely only loses its own.
inline constexpr std::string_view kReadersFirstUserData = "bigha:readers-first";
bool declares_readers_first(const std::vector<uint8_t>& user_data);

// Every publisher and subscriber of a pool uses the partition named after it, so pools sharing a
// domain never see each other's requests, maps or replies.
std::string pool_partition(std::string_view pool);

// Secure mode: a client's requests, cancels and maps, and the daemon's answers to it, travel in a
// partition of its own certificate subject; the DDS Security permissions let only that subject's
// grant use it, so the daemon learns the sender's subject from the partition and no other planner
// can read the answers. A subject with pattern characters (* ? [ ] \) cannot be named this way.
std::string identity_partition(std::string_view pool, std::string_view subject);
// What the daemon's readers subscribe to in secure mode: every identity partition of the pool.
std::string identity_partitions_pattern(std::string_view pool);
// The subject an identity partition of `pool` names, if `partition` is one.
std::optional<std::string> subject_of_partition(std::string_view pool, std::string_view partition);
// Whether `subject` can be named in a partition (no pattern characters, not empty, not too long).
bool subject_fits_partition(std::string_view subject);

enum class TopicKind {
  kPlanRequest,   // reliable, volatile, unkeyed events (KEEP_ALL, bounded)
  kPlanCancel,    // reliable, volatile, unkeyed
  kMapUpdate,     // reliable, transient local, keep last 1 per map id: late joiners get every map
  kPlanSolution,  // reliable, volatile, unkeyed: every anytime solution of every request
  kPlanStatus,    // reliable, volatile, unkeyed
  kDaemonStatus,  // reliable, transient local, keep last 1 per daemon: a new client sees daemons at once
  kPathValidity,  // reliable, volatile, unkeyed: a watched path re-validated on a map version (QoS as kPlanStatus)
};

// Readers of samples from peers, bounded: a reader keeps at most this many samples (and keyed
// readers this many instances) and preallocates them at the type's largest size, so that Fast DDS
// refuses a larger sample as it arrives.
struct ReaderLimits {
  int32_t max_instances = 64;  // keyed topics: map ids or daemons at once
};

// per_identity: a daemon's answer writer for one identity (secure mode), with a shallower history.
eprosima::fastdds::dds::DataWriterQos writer_qos(TopicKind kind, bool per_identity = false);
eprosima::fastdds::dds::DataReaderQos reader_qos(TopicKind kind, const ReaderLimits& limits = {});

// The most samples a reader of `kind` keeps at once (what its memory is sized for), and a writer of an
// unkeyed topic (or per key).
int32_t reader_max_samples(TopicKind kind, const ReaderLimits& limits = {});
int32_t writer_max_samples(TopicKind kind, bool per_identity = false);

// How fast a daemon may write solutions through one writer (a token bucket): slow enough that its
// keep-last history keeps every solution long enough for a healthy reader to acknowledge it.
struct SolutionPace {
  double rate_per_s;
  int burst;
};
SolutionPace solution_pace(bool per_identity);

// Secure mode: the identities a daemon keeps answer writers for at once.
inline constexpr int kMaxReplyIdentities = 16;

}  // namespace bigha::wire
