#pragma once
// A DDS content filter that passes the answers addressed to one requester: a bigha client's
// plan_solution and plan_status readers use it with its own participant identity, so it never
// spends its receive thread on the answers to others (in plain mode every reader of the pool
// receives them; docs/WIRE.md). Every participant made by create_participant() registers the
// filter class.
//
// The filter reads the serialized sample directly: it takes the second field of the CDR payload,
// which is `requester` in PlanSolution, PlanStatus and PathValidity (bigha.idl; the first is request_id).
#include <cstddef>
#include <string>
#include <string_view>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace bigha::wire {

inline constexpr const char* kClientFilterClass = "BIGHA_CLIENT_ID";
inline constexpr const char* kClientFilterExpression = "requester = %0";

// Registers the filter class with `participant` (create_participant does it for every participant).
void register_client_filter(eprosima::fastdds::dds::DomainParticipant* participant);

// Sets `out` to the second string field of a CDR-encapsulated payload (the requester); false when
// the payload is too short or malformed. Exposed for tests.
bool second_cdr_string(const unsigned char* data, std::size_t length, std::string_view& out);

}  // namespace bigha::wire
