#include "bigha/wire/wire_schemas.hpp"

#include "bigha/wire/bigha.h"

namespace bigha::wire {

namespace {

using K = WireField::Kind;
static_assert(BIGHA_MAX_TREE_COORDS == 4 * BIGHA_MAX_TREE_EDGES, "bigha.idl: four coordinates per tree edge");

WireField u32(const char* n) { return {n, K::kU32}; }
WireField u64(const char* n) { return {n, K::kU64}; }
WireField f64(const char* n) { return {n, K::kF64}; }
WireField str(const char* n, uint32_t bound) { return {n, K::kString, bound}; }
WireField doubles(const char* n, uint32_t bound) { return {n, K::kDoubles, bound}; }
WireField nested(const char* n, const WireSchema& s) { return {n, K::kStruct, 0, &s}; }

const WireSchema& goal_tolerance() {
  static const WireSchema s{"GoalTolerance", {f64("along_track_m"), f64("cross_track_m"), f64("heading_rad"), f64("speed_mps")}};
  return s;
}
const WireSchema& footprint_vertex() {
  static const WireSchema s{"FootprintVertex", {f64("x_m"), f64("y_m")}};
  return s;
}
const WireSchema& vehicle_footprint() {
  static const WireSchema s{"VehicleFootprint", {f64("length_m"), f64("width_m"),
                                                 {"polygon", K::kStructSeq, BIGHA_MAX_FOOTPRINT_VERTICES, &footprint_vertex()}}};
  return s;
}
const WireSchema& plan_budget() {
  static const WireSchema s{"PlanBudget", {u64("max_expansions_per_direction"), u64("max_expansions_total"), f64("deadline_ms")}};
  return s;
}
const WireSchema& plan_request_options() {
  static const WireSchema s{"PlanRequestOptions",
                            {u32("planner"), u32("schedule"), u32("variant"), u32("fixed_level"), u32("levels"),
                             u32("hysteresis"), doubles("lcr", BIGHA_MAX_STATE_DIM), u32("near_meet"), u32("goal_samples"),
                             u64("seed"), u32("debug_tree_max_vertices"), u32("heuristic"), {"partial_path", K::kBool}}};
  return s;
}
const WireSchema& path_piece() {
  static const WireSchema s{"PathPiece", {u32("kind"), u32("control"), u32("first_state"), u32("last_state"), f64("cost")}};
  return s;
}
const WireSchema& path_state() {
  static const WireSchema s{"PathState", {doubles("state", BIGHA_MAX_STATE_DIM), f64("time_s")}};
  return s;
}
const WireSchema& plan_statistics() {
  static const WireSchema s{"PlanStatistics",
                            {u32("solutions"), u32("solutions_dropped"), f64("best_cost"), u64("expansions_forward"),
                             u64("expansions_backward"), u64("vertices"), f64("planning_ms"), f64("total_ms"),
                             {"partial_sent", K::kBool}}};
  return s;
}
const WireSchema& map_version() {
  static const WireSchema s{"MapVersion", {str("map_id", BIGHA_MAX_ID_LENGTH), u32("epoch"), u64("version"), u32("width"),
                                           u32("height"), str("owner", BIGHA_MAX_IDENTITY_LENGTH)}};
  return s;
}
const WireSchema& map_rejection() {
  static const WireSchema s{"MapRejection", {str("map_id", BIGHA_MAX_ID_LENGTH), u32("epoch"), u64("version"),
                                             str("publisher", BIGHA_MAX_IDENTITY_LENGTH), str("reason", BIGHA_MAX_MESSAGE_LENGTH)}};
  return s;
}
const WireSchema& vehicle_info() {
  static const WireSchema s{"VehicleInfo", {str("name", BIGHA_MAX_ID_LENGTH), str("model", BIGHA_MAX_MODEL_LENGTH),
                                            nested("footprint", vehicle_footprint()), f64("min_turning_radius_m"),
                                            f64("max_speed_mps")}};
  return s;
}
const WireSchema& peer_refusal() {
  static const WireSchema s{"PeerRefusal", {str("peer", BIGHA_MAX_IDENTITY_LENGTH), str("topic", BIGHA_MAX_ID_LENGTH),
                                            str("reason", BIGHA_MAX_MESSAGE_LENGTH)}};
  return s;
}

}  // namespace

const WireSchema& plan_request_schema() {
  static const WireSchema s{"PlanRequest",
                            {str("request_id", BIGHA_MAX_ID_LENGTH), str("target_daemon", BIGHA_MAX_ID_LENGTH),
                             str("model", BIGHA_MAX_MODEL_LENGTH), doubles("start", BIGHA_MAX_STATE_DIM), doubles("goal", BIGHA_MAX_STATE_DIM),
                             nested("tolerance", goal_tolerance()), nested("footprint", vehicle_footprint()),
                             str("map_id", BIGHA_MAX_ID_LENGTH), u64("min_map_version"), nested("budget", plan_budget()),
                             nested("options", plan_request_options()), str("replaces", BIGHA_MAX_ID_LENGTH),
                             nested("start_tolerance", goal_tolerance()), str("vehicle", BIGHA_MAX_ID_LENGTH),
                             {"warm_start", K::kBool}, {"watch", K::kBool}}};
  return s;
}

const WireSchema& plan_cancel_schema() {
  static const WireSchema s{"PlanCancel", {str("request_id", BIGHA_MAX_ID_LENGTH)}};
  return s;
}

const WireSchema& map_update_schema() {
  static const WireSchema s{"MapUpdate",
                            {str("map_id", BIGHA_MAX_ID_LENGTH), u32("epoch"), u64("version"), u32("kind"), u64("base_version"),
                             f64("resolution_m"), f64("origin_x_m"), f64("origin_y_m"), u32("width"), u32("height"),
                             u32("patch_col"), u32("patch_row"), {"allow_unknown", K::kBool},
                             {"traversability", K::kOctets, BIGHA_MAX_MAP_CELLS}, {"elevation_m", K::kFloats, BIGHA_MAX_MAP_CELLS},
                             {"unknown", K::kOctets, BIGHA_MAX_MAP_CELLS}}};
  return s;
}

WireSchema map_update_schema_within(uint32_t max_cells) {
  WireSchema s = map_update_schema();
  for (const char* layer : {"traversability", "elevation_m", "unknown"}) s = with_bound(std::move(s), layer, max_cells);
  return s;
}

const WireSchema& plan_solution_schema() {
  static const WireSchema s{"PlanSolution",
                            {str("request_id", BIGHA_MAX_ID_LENGTH), str("requester", BIGHA_MAX_IDENTITY_LENGTH),
                             str("daemon", BIGHA_MAX_ID_LENGTH), u32("sequence_number"), f64("cost"),
                             {"path", K::kStructSeq, BIGHA_MAX_PATH_STATES, &path_state()}, u32("source"),
                             u32("level_forward"), u32("level_backward"), u64("expansions_forward"),
                             u64("expansions_backward"), f64("elapsed_ms"), u64("map_version"),
                             u32("path_states_planned"), {"executable", K::kBool},
                             {"pieces", K::kStructSeq, BIGHA_MAX_PATH_STATES, &path_piece()}, {"reaches_goal", K::kBool}}};
  return s;
}

const WireSchema& plan_status_schema() {
  static const WireSchema s{"PlanStatus",
                            {str("request_id", BIGHA_MAX_ID_LENGTH), str("requester", BIGHA_MAX_IDENTITY_LENGTH),
                             str("daemon", BIGHA_MAX_ID_LENGTH), u32("status"), u32("error_code"),
                             str("message", BIGHA_MAX_MESSAGE_LENGTH), u64("map_version"),
                             nested("statistics", plan_statistics()),
                             {"tree_xy_m", K::kFloats, BIGHA_MAX_TREE_COORDS},
                             {"tree_flags", K::kOctets, BIGHA_MAX_TREE_EDGES}}};
  return s;
}

const WireSchema& path_validity_schema() {
  static const WireSchema s{"PathValidity",
                            {str("request_id", BIGHA_MAX_ID_LENGTH), str("requester", BIGHA_MAX_IDENTITY_LENGTH),
                             str("daemon", BIGHA_MAX_ID_LENGTH), u64("map_version"), {"valid", K::kBool},
                             u32("first_invalid_index"), str("reason", BIGHA_MAX_MESSAGE_LENGTH), u32("sequence_number"),
                             f64("check_ms")}};
  return s;
}

WireSchema plan_status_schema_within(uint32_t max_tree_edges) {
  return with_bound(with_bound(plan_status_schema(), "tree_xy_m", 4 * max_tree_edges), "tree_flags", max_tree_edges);
}

const WireSchema& daemon_status_schema() {
  static const WireSchema s{"DaemonStatus",
                            {str("daemon", BIGHA_MAX_ID_LENGTH), str("pool", BIGHA_MAX_ID_LENGTH), f64("uptime_s"), u32("slots"),
                             u32("active_requests"), u32("queued_requests"), u64("requests_total"),
                             {"maps", K::kStructSeq, BIGHA_MAX_MAPS_LISTED, &map_version()}, f64("expansions_per_s"),
                             f64("status_period_s"), {"map_rejections", K::kStructSeq, BIGHA_MAX_REFUSALS_LISTED, &map_rejection()},
                             u64("memory_budget_bytes"), u64("memory_charged_bytes"), u64("maps_charged_bytes"),
                             u64("samples_refused"), u64("solutions_dropped"),
                             {"refusals", K::kStructSeq, BIGHA_MAX_REFUSALS_LISTED, &peer_refusal()}, u64("max_map_cells"),
                             {"vehicles", K::kStructSeq, BIGHA_MAX_VEHICLES_LISTED, &vehicle_info()}}};
  return s;
}

}  // namespace bigha::wire
