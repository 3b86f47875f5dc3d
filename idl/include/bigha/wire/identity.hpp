#pragma once
// Identities as the transport gives them. In plain mode a peer is its DDS participant, named by its
// GUID prefix ("guid:" and 24 hex digits); in secure mode a peer is its certificate subject
// ("subject:CN=...", learned from the partition its permissions let it use, topics.hpp). Either is
// what the daemon keys requests and map ownership by; nothing a sample's fields claim is ever an
// identity. Limits and fairness count accounts (process_account): a process, not a participant.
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

// The sending process of a participant, as far as its GUID prefix says ("process:" and hex):
//  - Fast DDS (vendor 01.0f): bytes 0-7 are vendor, host id and a per-process value (16 low bits of
//    the pid and 16 random bits; rtps/common/GuidUtils.hpp), bytes 8-11 the participant's number;
//  - Cyclone DDS (vendor 01.10): bytes 0-3 are vendor and 16 bits of a hash made once per domain
//    instance of a process, bytes 4-11 a counter per participant (two Cyclone processes share an
//    account with probability 2^-16, and then share its limits);
//  - any other vendor: the whole prefix (the participant), as before.
// A prefix is chosen by the sender: a process that sets its participants' prefixes itself can
// still look like many processes. Only secure mode (a certificate subject) binds limits to a peer.
std::string process_account(const GuidPrefix& prefix);

}  // namespace bigha::wire
