#pragma once
// Conversions between the wire types and the service's own types.
#include <cstdint>
#include <string>

#include "bigha/core/planner.hpp"
#include "bigha/wire/bigha.h"
#include "map_store.hpp"
#include "session_pool.hpp"

namespace bigha::service {

// Moves the layers out of the sample (no copy of the cells). `publisher`: the sender's identity.
MapUpdateData to_map_update(wire::MapUpdate&& sample, const std::string& publisher);

// `max_path_states` bounds the published path: longer paths are thinned evenly, keeping both ends.
wire::PlanSolution to_wire_solution(const std::string& daemon, const ReplyRoute& route, uint32_t sequence,
                                    uint64_t map_version, const PlanSolutionEvent& event, uint32_t max_path_states);

// Messages longer than the wire's bound are cut (at a character boundary of UTF-8 text).
// A partial path as a PlanSolution: source SOURCE_PARTIAL, reaches_goal false, thinned as solutions are.
wire::PlanSolution to_wire_partial(const std::string& daemon, const ReplyRoute& route, uint32_t sequence,
                                   uint64_t map_version, const PlanPartialPath& partial, uint32_t max_path_states);
wire::PlanStatus to_wire_status(const std::string& daemon, const StatusEvent& event);

// `text` cut to at most `max_bytes` bytes, never inside a UTF-8 sequence; "..." marks a cut.
std::string bounded_text(const std::string& text, std::size_t max_bytes);

}  // namespace bigha::service
