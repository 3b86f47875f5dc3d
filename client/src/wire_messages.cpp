#include "wire_messages.hpp"

#include <algorithm>

#include "bigha/wire/footprint.hpp"

namespace bigha::client_detail {

namespace {
// GoalTolerance and StartTolerance have the same fields; the wire has one type for both.
template <class Tolerance>
wire::GoalTolerance to_wire_tolerance(const Tolerance& t) {
  wire::GoalTolerance w;
  w.along_track_m(t.along_track_m);
  w.cross_track_m(t.cross_track_m);
  w.heading_rad(t.heading_rad);
  w.speed_mps(t.speed_mps);
  return w;
}
}  // namespace

std::string option_the_wire_cannot_carry(const PlanRequest& r) {
  const PlanOptions d;
  const PlanOptions& o = r.options;
  if (o.division_factor != d.division_factor) return "division_factor";
  if (!o.level0_cell.empty()) return "level0_cell";
  if (o.replay_before_connect.has_value()) return "replay_before_connect";
  if (o.max_join_attempts_per_vertex != d.max_join_attempts_per_vertex) return "max_join_attempts_per_vertex";
  if (o.max_join_ancestors != d.max_join_ancestors) return "max_join_ancestors";
  if (o.join_work_share != d.join_work_share) return "join_work_share";
  if (o.join_work_base_expansions != d.join_work_base_expansions) return "join_work_base_expansions";
  if (o.max_vertices != 0) return "max_vertices (the daemon's memory budget sets it)";
  if (r.problem.previous) return "problem.previous (a warm start travels as warm_start with replaces: the daemon keeps the path)";
  if (r.problem.vehicle) return "problem.vehicle (vehicle parameters do not travel: name one of the daemon's profiles in vehicle)";
  if (r.problem.start.size() > BIGHA_MAX_STATE_DIM || r.problem.goal.size() > BIGHA_MAX_STATE_DIM ||
      o.lcr.size() > BIGHA_MAX_STATE_DIM) {
    return "start, goal or lcr with more than " + std::to_string(BIGHA_MAX_STATE_DIM) + " numbers";
  }
  return {};
}

wire::PlanRequest to_wire_request(const PlanRequest& r, const std::string& target_daemon) {
  wire::PlanRequest w;
  w.request_id(r.request_id);
  w.target_daemon(target_daemon);
  w.model(r.problem.model);
  w.start(r.problem.start);
  w.goal(r.problem.goal);
  w.tolerance(to_wire_tolerance(r.problem.tolerance));
  w.vehicle(r.vehicle);
  w.warm_start(r.warm_start);
  w.watch(r.watch);
  if (r.vehicle.empty() || r.override_footprint) w.footprint(wire::to_wire(r.problem.footprint));  // else all zero: the profile's
  w.map_id(r.map_id);
  w.min_map_version(r.min_map_version);
  wire::PlanBudget budget;
  budget.max_expansions_per_direction(r.options.max_expansions_per_direction);
  budget.max_expansions_total(r.options.max_expansions_total);
  budget.deadline_ms(r.options.deadline_ms);
  w.budget(budget);
  wire::PlanRequestOptions options;
  const PlanOptions& o = r.options;
  switch (o.planner) {
    case PlannerKind::kForward: options.planner(wire::PLANNER_FORWARD); break;
    case PlannerKind::kBackward: options.planner(wire::PLANNER_BACKWARD); break;
    case PlannerKind::kBidirectional: options.planner(wire::PLANNER_BIDIRECTIONAL); break;
  }
  if (r.daemon_schedule) options.schedule(wire::SCHEDULE_DAEMON_CHOICE);
  else options.schedule(o.schedule == Schedule::kThreads ? wire::SCHEDULE_THREADS : wire::SCHEDULE_LOCKSTEP);
  switch (o.variant) {
    case SearchVariant::kIgha: options.variant(wire::VARIANT_IGHA); break;
    case SearchVariant::kHybridAStar: options.variant(wire::VARIANT_HASTAR); break;
    case SearchVariant::kRestartPerLevel: options.variant(wire::VARIANT_HASTAR_RESTART); break;
  }
  options.fixed_level(o.fixed_level);
  options.levels(o.num_levels);
  options.hysteresis(o.hysteresis);
  options.lcr(o.lcr);
  options.near_meet(o.near_meet == NearMeetMode::kPaper ? wire::NEAR_MEET_PAPER : wire::NEAR_MEET_EXACT);
  options.goal_samples(o.goal_samples);
  options.seed(o.seed);
  options.debug_tree_max_vertices(r.debug_tree_max_vertices);
  options.heuristic(o.heuristic == HeuristicKind::kObstacle ? wire::HEURISTIC_OBSTACLE : wire::HEURISTIC_MODEL);
  options.partial_path(o.partial_path);
  w.options(options);
  w.replaces(r.replaces);
  w.start_tolerance(to_wire_tolerance(r.problem.start_tolerance));
  return w;
}

wire::MapUpdate to_wire_full_map(const std::string& map_id, uint32_t epoch, uint64_t version, const GridMap& m) {
  wire::MapUpdate u;
  u.map_id(map_id);
  u.epoch(epoch);
  u.version(version);
  u.kind(wire::MAP_FULL);
  u.resolution_m(m.resolution_m);
  u.origin_x_m(m.origin_x_m);
  u.origin_y_m(m.origin_y_m);
  u.width(static_cast<uint32_t>(m.width));
  u.height(static_cast<uint32_t>(m.height));
  u.traversability(m.traversability);
  u.elevation_m(m.elevation_m);
  u.unknown(m.unknown);
  u.allow_unknown(m.allow_unknown);
  return u;
}

wire::MapUpdate to_wire_patch(const std::string& map_id, uint32_t epoch, uint64_t version, uint64_t base_version, int col,
                              int row, const GridMap& patch) {
  wire::MapUpdate u = to_wire_full_map(map_id, epoch, version, patch);
  u.kind(wire::MAP_PATCH);
  u.base_version(base_version);
  u.patch_col(static_cast<uint32_t>(col));
  u.patch_row(static_cast<uint32_t>(row));
  return u;
}

PathValidity from_wire(const wire::PathValidity& v) {
  PathValidity out;
  out.request_id = v.request_id().to_string();
  out.daemon = v.daemon().to_string();
  out.map_version = v.map_version();
  out.valid = v.valid();
  out.first_invalid_index = v.first_invalid_index();
  out.reason = v.reason().to_string();
  out.sequence = v.sequence_number();
  out.check_ms = v.check_ms();
  return out;
}

Solution from_wire(const wire::PlanSolution& s) {
  Solution out;
  out.request_id = s.request_id().to_string();
  out.daemon = s.daemon().to_string();
  out.sequence = s.sequence_number();
  out.cost = s.cost();
  out.path.reserve(s.path().size());
  out.times_s.reserve(s.path().size());
  for (const auto& p : s.path()) {
    out.path.push_back(p.state());
    out.times_s.push_back(p.time_s());
  }
  switch (s.source()) {
    case wire::SOURCE_FORWARD: out.source = SolutionSource::kForwardGoal; break;
    case wire::SOURCE_BACKWARD: out.source = SolutionSource::kBackwardGoal; break;
    case wire::SOURCE_NEAR_MEET: out.source = SolutionSource::kNearMeet; break;
    case wire::SOURCE_PREVIOUS: out.source = SolutionSource::kPrevious; break;
    case wire::SOURCE_PARTIAL: out.source = SolutionSource::kForwardGoal; break;  // the Forward tree's branch
  }
  out.reaches_goal = s.reaches_goal() && s.source() != wire::SOURCE_PARTIAL;
  out.level_forward = s.level_forward();
  out.level_backward = s.level_backward();
  out.expansions_forward = s.expansions_forward();
  out.expansions_backward = s.expansions_backward();
  out.elapsed_ms = s.elapsed_ms();
  out.map_version = s.map_version();
  out.path_states_planned = s.path_states_planned();
  out.executable = s.executable();
  out.pieces.reserve(s.pieces().size());
  for (const auto& p : s.pieces()) {
    const uint32_t kind = static_cast<uint32_t>(p.kind());
    out.pieces.push_back(PathPiece{kind <= 2 ? static_cast<PieceKind>(kind) : PieceKind::kBridge, p.control(),
                                   p.first_state(), p.last_state(), p.cost()});
  }
  return out;
}

ErrorCode from_wire(wire::ErrorCode c) {
  switch (c) {
    case wire::ERROR_NONE: return ErrorCode::kNone;
    case wire::START_OUTSIDE_MAP: return ErrorCode::kStartOutsideMap;
    case wire::GOAL_OUTSIDE_MAP: return ErrorCode::kGoalOutsideMap;
    case wire::START_IN_COLLISION: return ErrorCode::kStartInCollision;
    case wire::GOAL_IN_COLLISION: return ErrorCode::kGoalInCollision;
    case wire::UNKNOWN_MAP: return ErrorCode::kUnknownMap;
    case wire::STALE_MAP: return ErrorCode::kStaleMap;
    case wire::UNKNOWN_MODEL: return ErrorCode::kUnknownModel;
    case wire::INVALID_REQUEST: return ErrorCode::kInvalidRequest;
    case wire::OVER_CAPACITY: return ErrorCode::kOverCapacity;
    case wire::NO_PATH_IN_BUDGET: return ErrorCode::kNoPathInBudget;
    case wire::INTERNAL: return ErrorCode::kInternal;
    case wire::INVALID_STATE: return ErrorCode::kInvalidState;
    case wire::INVALID_TOLERANCE: return ErrorCode::kInvalidTolerance;
    case wire::INVALID_FOOTPRINT: return ErrorCode::kInvalidFootprint;
    case wire::INVALID_OPTION: return ErrorCode::kInvalidOption;
    case wire::UNKNOWN_VEHICLE: return ErrorCode::kUnknownVehicle;
    case wire::INVALID_VEHICLE: return ErrorCode::kInvalidVehicle;
  }
  return ErrorCode::kInternal;  // a code this client does not know
}

StatusUpdate from_wire(const wire::PlanStatus& s) {
  StatusUpdate out;
  out.request_id = s.request_id().to_string();
  out.daemon = s.daemon().to_string();
  switch (s.status()) {
    case wire::ACCEPTED: out.status = RequestStatus::kAccepted; break;
    case wire::EXECUTING: out.status = RequestStatus::kExecuting; break;
    case wire::SUCCEEDED: out.status = RequestStatus::kSucceeded; break;
    case wire::CANCELED: out.status = RequestStatus::kCanceled; break;
    case wire::ABORTED: out.status = RequestStatus::kAborted; break;
    case wire::REJECTED: out.status = RequestStatus::kRejected; break;
  }
  out.code = from_wire(s.error_code());
  out.message = s.message().to_string();
  out.map_version = s.map_version();
  out.solutions = s.statistics().solutions();
  out.solutions_dropped = s.statistics().solutions_dropped();
  out.best_cost = s.statistics().best_cost();
  out.expansions_forward = s.statistics().expansions_forward();
  out.expansions_backward = s.statistics().expansions_backward();
  out.vertices = s.statistics().vertices();
  out.planning_ms = s.statistics().planning_ms();
  out.total_ms = s.statistics().total_ms();
  out.partial_sent = s.statistics().partial_sent();
  const std::size_t edges = std::min(s.tree_flags().size(), s.tree_xy_m().size() / 4);
  out.tree.reserve(edges);
  for (std::size_t i = 0; i < edges; ++i) {
    const float* xy = &s.tree_xy_m()[4 * i];
    const uint8_t flags = s.tree_flags()[i];
    out.tree.push_back(TreeVertex{xy[0], xy[1], xy[2], xy[3], static_cast<uint8_t>(flags & 1), (flags & 2) != 0});
  }
  return out;
}

DaemonInfo from_wire(const wire::DaemonStatus& s) {
  DaemonInfo d;
  d.name = s.daemon().to_string();
  d.pool = s.pool().to_string();
  d.uptime_s = s.uptime_s();
  d.slots = s.slots();
  d.active_requests = s.active_requests();
  d.queued_requests = s.queued_requests();
  d.requests_total = s.requests_total();
  for (const auto& m : s.maps()) {
    d.maps.push_back({m.map_id().to_string(), m.epoch(), m.version(), m.width(), m.height(), m.owner().to_string()});
  }
  for (const auto& r : s.map_rejections()) {
    d.map_rejections.push_back({r.map_id().to_string(), r.epoch(), r.version(), r.publisher().to_string(), r.reason().to_string()});
  }
  for (const auto& r : s.refusals()) d.refusals.push_back({r.peer().to_string(), r.topic().to_string(), r.reason().to_string()});
  d.expansions_per_s = s.expansions_per_s();
  d.memory_budget_bytes = s.memory_budget_bytes();
  d.memory_charged_bytes = s.memory_charged_bytes();
  d.maps_charged_bytes = s.maps_charged_bytes();
  d.samples_refused = s.samples_refused();
  d.solutions_dropped = s.solutions_dropped();
  d.max_map_cells = s.max_map_cells();
  for (const auto& v : s.vehicles()) {
    d.vehicles.push_back({v.name().to_string(), v.model().to_string(), wire::from_wire(v.footprint()).value_or(Footprint{}),
                          v.min_turning_radius_m(), v.max_speed_mps()});
  }
  return d;
}

}  // namespace bigha::client_detail
