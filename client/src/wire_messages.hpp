#pragma once
// Conversions between the client's types and the wire types (private to the client library).
#include <string>

#include "bigha/client/client.hpp"
#include "bigha/wire/bigha.h"

namespace bigha::client_detail {

// The first PlanRequest field the wire does not carry that differs from its default (plan() refuses
// such a request rather than drop the field); empty when everything can be sent.
std::string option_the_wire_cannot_carry(const PlanRequest& request);
ErrorCode from_wire(wire::ErrorCode code);
wire::PlanRequest to_wire_request(const PlanRequest& request, const std::string& target_daemon);
wire::MapUpdate to_wire_full_map(const std::string& map_id, uint32_t epoch, uint64_t version, const GridMap& map);
wire::MapUpdate to_wire_patch(const std::string& map_id, uint32_t epoch, uint64_t version, uint64_t base_version, int col,
                              int row, const GridMap& patch);
Solution from_wire(const wire::PlanSolution& s);
StatusUpdate from_wire(const wire::PlanStatus& s);
PathValidity from_wire(const wire::PathValidity& v);
DaemonInfo from_wire(const wire::DaemonStatus& s);

}  // namespace bigha::client_detail
