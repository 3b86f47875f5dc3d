#include "request_validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "bigha/wire/footprint.hpp"
#include "error_codes.hpp"

namespace bigha::service {

namespace {

Rejection reject(wire::ErrorCode code, std::string message) { return Rejection{code, std::move(message)}; }

std::optional<Rejection> check_id(const std::string& what, const std::string& id, uint32_t max_length, bool required) {
  if (required && id.empty()) return reject(wire::INVALID_REQUEST, what + " is empty");
  if (id.size() > max_length) {
    return reject(wire::INVALID_REQUEST, what + " has " + std::to_string(id.size()) + " characters, more than the " +
                                             std::to_string(max_length) + " this daemon allows");
  }
  return std::nullopt;
}

// The wire's options as the core's; an enum value this daemon does not know is refused by name.
std::optional<Rejection> convert_options(const wire::PlanRequestOptions& w, PlanOptions& o) {
  switch (w.planner()) {
    case wire::PLANNER_FORWARD: o.planner = PlannerKind::kForward; break;
    case wire::PLANNER_BACKWARD: o.planner = PlannerKind::kBackward; break;
    case wire::PLANNER_BIDIRECTIONAL: o.planner = PlannerKind::kBidirectional; break;
    default: return reject(wire::INVALID_REQUEST, "options.planner must be PLANNER_FORWARD, PLANNER_BACKWARD or PLANNER_BIDIRECTIONAL");
  }
  switch (w.schedule()) {
    case wire::SCHEDULE_DAEMON_CHOICE: o.schedule = Schedule::kThreads; break;  // the daemon's choice (bigha.idl)
    case wire::SCHEDULE_LOCKSTEP: o.schedule = Schedule::kLockstep; break;
    case wire::SCHEDULE_THREADS: o.schedule = Schedule::kThreads; break;
    default: return reject(wire::INVALID_REQUEST, "options.schedule must be SCHEDULE_DAEMON_CHOICE, SCHEDULE_LOCKSTEP or SCHEDULE_THREADS");
  }
  switch (w.variant()) {
    case wire::VARIANT_IGHA: o.variant = SearchVariant::kIgha; break;
    case wire::VARIANT_HASTAR: o.variant = SearchVariant::kHybridAStar; break;
    case wire::VARIANT_HASTAR_RESTART: o.variant = SearchVariant::kRestartPerLevel; break;
    default: return reject(wire::INVALID_REQUEST, "options.variant must be VARIANT_IGHA, VARIANT_HASTAR or VARIANT_HASTAR_RESTART");
  }
  switch (w.near_meet()) {
    case wire::NEAR_MEET_EXACT: o.near_meet = NearMeetMode::kExact; break;
    case wire::NEAR_MEET_PAPER: o.near_meet = NearMeetMode::kPaper; break;
    default: return reject(wire::INVALID_REQUEST, "options.near_meet must be NEAR_MEET_EXACT or NEAR_MEET_PAPER");
  }
  switch (w.heuristic()) {
    case wire::HEURISTIC_MODEL: o.heuristic = HeuristicKind::kModel; break;
    case wire::HEURISTIC_OBSTACLE: o.heuristic = HeuristicKind::kObstacle; break;
    default: return reject(wire::INVALID_REQUEST, "options.heuristic must be HEURISTIC_MODEL or HEURISTIC_OBSTACLE");
  }
  // Ranges are the core's to check (validate_problem): the same refusal offline and here.
  o.fixed_level = w.fixed_level();
  if (w.levels() != 0) o.num_levels = w.levels();  // 0 = the planner's default
  o.hysteresis = w.hysteresis();
  o.lcr = w.lcr();
  o.goal_samples = w.goal_samples();
  o.seed = w.seed();
  o.partial_path = w.partial_path();
  return std::nullopt;
}

// A sample of the search trees with the final status: what the request asks, capped at
// limits.max_debug_tree_vertices (a sample's size changes nothing about the plan).
void convert_tree_request(uint32_t max_vertices, const Limits& limits, PlanOptions& o) {
  const uint32_t n = std::min(max_vertices, limits.max_debug_tree_vertices());
  o.record_tree = n > 0;
  o.record_tree_max_vertices = n;
}

// 0 = up to this daemon's limit; above the limit: refused (bigha.idl PlanBudget).
std::optional<Rejection> convert_budget(const wire::PlanBudget& b, const Limits& limits, PlanOptions& o) {
  for (const auto& [name, value] : {std::pair{"budget.max_expansions_per_direction", b.max_expansions_per_direction()},
                                    std::pair{"budget.max_expansions_total", b.max_expansions_total()}}) {
    if (value > limits.max_expansions()) {
      return reject(wire::INVALID_REQUEST, std::string(name) + " " + std::to_string(value) + " is above this daemon's limit of " +
                                               std::to_string(limits.max_expansions()) + " expansions (0 = up to the limit)");
    }
  }
  if (!std::isfinite(b.deadline_ms()) || b.deadline_ms() < 0 || b.deadline_ms() > limits.max_deadline_ms()) {
    std::ostringstream msg;
    msg << "budget.deadline_ms must be in 0.." << limits.max_deadline_ms() << " ms (0 = up to this daemon's limit), got "
        << b.deadline_ms();
    return reject(wire::INVALID_REQUEST, msg.str());
  }
  auto or_limit = [](uint64_t v, uint64_t limit) { return v != 0 ? v : limit; };
  o.max_expansions_per_direction = or_limit(b.max_expansions_per_direction(), limits.max_expansions());
  o.max_expansions_total = or_limit(b.max_expansions_total(), limits.max_expansions());
  o.deadline_ms = b.deadline_ms() > 0 ? b.deadline_ms() : limits.max_deadline_ms();
  return std::nullopt;
}

}  // namespace

std::variant<ValidatedRequest, Rejection> validate_request(const wire::PlanRequest& r, const MapStore& maps,
                                                          const VehicleProfiles& vehicles, const DaemonConfig& config) {
  const Limits& limits = config.limits();
  const std::string request_id = r.request_id().to_string(), map_id = r.map_id().to_string(),
                    replaces = r.replaces().to_string();
  // The wire already bounds every id (bigha.idl); a configuration may only lower the bound.
  const uint32_t max_id = std::min<uint32_t>(limits.max_id_length(), BIGHA_MAX_ID_LENGTH);
  if (auto bad = check_id("request_id", request_id, max_id, true)) return *bad;
  if (auto bad = check_id("map_id", map_id, max_id, true)) return *bad;
  if (auto bad = check_id("replaces", replaces, max_id, false)) return *bad;
  const std::string vehicle = r.vehicle().to_string();
  if (auto bad = check_id("vehicle", vehicle, max_id, false)) return *bad;
  if (replaces == request_id) return reject(wire::INVALID_REQUEST, "a request cannot replace itself");

  ValidatedRequest out;
  PlanProblem& p = out.problem;
  p.model = r.model().to_string();
  p.start = r.start();
  p.goal = r.goal();
  const auto& tol = r.tolerance();
  p.tolerance = GoalTolerance{tol.along_track_m(), tol.cross_track_m(), tol.heading_rad(), tol.speed_mps()};
  const auto& st = r.start_tolerance();
  p.start_tolerance = StartTolerance{st.along_track_m(), st.cross_track_m(), st.heading_rad(), st.speed_mps()};
  if (!vehicle.empty()) {
    const VehicleProfile* profile = vehicles.find(vehicle);
    if (profile == nullptr) {
      return reject(wire::UNKNOWN_VEHICLE, "this daemon has no vehicle profile '" + vehicle + "' (it has: " + vehicles.names() +
                                               "; its status lists them, `bigha status`)");
    }
    if (!p.model.empty() && p.model != profile->model) {
      return reject(wire::INVALID_VEHICLE, "vehicle '" + vehicle + "' is a " + profile->model + " profile, the request's model is " +
                                               p.model + " (leave model empty for the profile's)");
    }
    apply_vehicle_profile(*profile, p);  // its model, footprint and parameters
  }
  const wire::VehicleFootprint& fp = r.footprint();
  if (!fp.polygon().empty() && (fp.length_m() != 0 || fp.width_m() != 0)) {
    return reject(wire::INVALID_FOOTPRINT, "footprint: a polygon and length_m, width_m both given; send one (a polygon "
                                           "with length_m = width_m = 0)");
  }
  if (auto footprint = wire::from_wire(fp)) p.footprint = *footprint;  // all zero: the profile's or the model's

  PlanOptions& o = out.options;
  if (auto bad = convert_options(r.options(), o)) return *bad;
  if (auto bad = convert_budget(r.budget(), limits, o)) return *bad;
  convert_tree_request(r.options().debug_tree_max_vertices(), limits, o);

  out.map = maps.get(map_id);
  if (!out.map) {
    std::string held;
    for (const auto& m : maps.list()) held += (held.empty() ? "" : ", ") + m.id;
    return reject(wire::UNKNOWN_MAP, "this daemon holds no map '" + map_id + "' (it holds: " +
                                         (held.empty() ? "none" : held) + "); publish it first with `bigha map publish`");
  }
  if (out.map->version < r.min_map_version()) {
    return reject(wire::STALE_MAP, "map '" + map_id + "' is at version " + std::to_string(out.map->version) +
                                       ", older than the requested minimum " + std::to_string(r.min_map_version()));
  }
  // Everything else is the core's check, the one `bigha plan` runs offline, mapped code for code.
  if (PlanError e = validate_problem(*out.map, p, o); !e.ok()) {
    return reject(to_wire(e.code), e.message + " (map '" + map_id + "' version " + std::to_string(out.map->version) + ")");
  }
  return out;
}

}  // namespace bigha::service
