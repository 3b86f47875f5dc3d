#pragma once
// Who sent a sample, from the transport: the daemon's view of its peers' identities.
//
// Plain mode: a peer is its DDS participant, named by the GUID prefix of the writer that sent the
// sample (SampleInfo::publication_handle). Secure mode: a peer is its certificate subject, read from
// the identity partition its writer uses (topics.hpp): DDS Security's access control let that writer
// match only because the subject's signed grant allows the partition, so the partition names the
// authenticated subject. A secure writer that names no identity partition of this pool has no
// identity, and its samples are refused.
//
// Fed from the participant's discovery callbacks (DDS threads); thread safe; never calls DDS.
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bigha/wire/identity.hpp"
#include "reply_route.hpp"

namespace bigha::service {

class PeerRegistry {
 public:
  PeerRegistry(bool secure, std::string pool);

  // A remote writer was discovered (or changed its QoS) with these partitions and USER_DATA;
  // writer_gone when removed.
  void writer_seen(const eprosima::fastrtps::rtps::GUID_t& writer, const std::vector<std::string>& partitions,
                   const std::vector<uint8_t>& user_data = {});
  void writer_gone(const eprosima::fastrtps::rtps::GUID_t& writer);
  // A remote participant left or was dropped: forgets its writers; returns the secure-mode
  // subjects that no live participant uses any more.
  std::vector<std::string> participant_gone(const wire::GuidPrefix& participant);

  // The route of a request from the writer `publication`; nullopt (with why) when it has no identity.
  std::optional<ReplyRoute> route_of(const eprosima::fastrtps::rtps::InstanceHandle_t& publication,
                                     std::string request_id, std::string* why = nullptr) const;
  // Whether a live participant uses `identity` (secure mode: a participant whose writers name it).
  bool identity_in_use(const std::string& identity) const;
  std::size_t writers() const;

 private:
  const bool secure_;
  const std::string pool_;
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::string> subject_of_writer_;  // secure mode only
  std::set<eprosima::fastrtps::rtps::GUID_t> readers_first_;  // writers declaring wire::kReadersFirstUserData
};

}  // namespace bigha::service
