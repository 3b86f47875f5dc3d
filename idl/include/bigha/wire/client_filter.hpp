#pragma once
// A DDS content filter that passes the samples of one client: the client's plan_solution and
// plan_status readers use it, so a client never receives the traffic of the others (with a flooding
// client, that traffic would fill its receive thread and delay its own answers). Every participant
// made by create_participant() registers the filter class, so a daemon's writers can evaluate it
// for each reader and never send a client what its filter refuses (writer-side filtering).
//
// The filter reads the serialized sample directly: it takes the second field of the CDR payload,
// which is client_id in both PlanSolution and PlanStatus (bigha.idl; the first is request_id).
#include <cstddef>
#include <string>
#include <string_view>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace bigha::wire {

inline constexpr const char* kClientFilterClass = "BIGHA_CLIENT_ID";
inline constexpr const char* kClientFilterExpression = "client_id = %0";

// Registers the filter class with `participant` (create_participant does it for every participant).
void register_client_filter(eprosima::fastdds::dds::DomainParticipant* participant);

// Sets `out` to the second string field of a CDR-encapsulated payload (the client id); false when
// the payload is too short or malformed. Exposed for tests.
bool second_cdr_string(const unsigned char* data, std::size_t length, std::string_view& out);

}  // namespace bigha::wire
