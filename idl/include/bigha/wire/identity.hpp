#pragma once
// Identities as the transport gives them. In plain mode a peer is its DDS participant, named by its
// GUID prefix ("guid:" and 24 hex digits); in secure mode a peer is its certificate subject
// ("subject:CN=...", learned from the partition its permissions let it use, topics.hpp). Either is
// what the daemon keys requests, fairness, rate limits and map ownership by; nothing a sample's
// fields claim is ever an identity.
#include <string>
#include <string_view>

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>

namespace bigha::wire {

using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

// The participant of the writer (or reader) a handle names (SampleInfo::publication_handle, a
// matched endpoint's handle).
GuidPrefix participant_of(const eprosima::fastrtps::rtps::InstanceHandle_t& endpoint);
GuidPrefix participant_of(const eprosima::fastrtps::rtps::GUID_t& endpoint);

// "guid:0f1e...": 12 bytes in hex.
std::string participant_identity(const GuidPrefix& prefix);
std::string subject_identity(std::string_view subject);

}  // namespace bigha::wire
