#pragma once
// The layout of every bigha wire type, field by field with its bound, as bigha.idl declares it, for
// the bounds checks of wire_guard.hpp. A unit test (tests/service/test_wire_guard.cpp) serializes
// samples with the generated code at and one past every bound, so this file and the IDL cannot
// drift apart unnoticed.
#include "bigha/wire/wire_guard.hpp"

namespace bigha::wire {

const WireSchema& plan_request_schema();
const WireSchema& plan_cancel_schema();
const WireSchema& map_update_schema();
// The map update schema of a participant that takes at most `max_cells` cells: its three cell
// layers lowered to that bound (with_bound).
WireSchema map_update_schema_within(uint32_t max_cells);
const WireSchema& plan_solution_schema();
const WireSchema& plan_status_schema();
// The plan status schema with at most `max_tree_edges` search-tree edges (a daemon's
// limits.max_debug_tree_vertices), for its memory budget.
WireSchema plan_status_schema_within(uint32_t max_tree_edges);
const WireSchema& daemon_status_schema();
const WireSchema& path_validity_schema();

}  // namespace bigha::wire
