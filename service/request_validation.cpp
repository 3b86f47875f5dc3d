#include "request_validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bigha/core/collision.hpp"

namespace bigha::service {

namespace {

bool all_finite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::string state_text(const std::vector<double>& s) {
  std::ostringstream out;
  out << "(";
  for (std::size_t i = 0; i < s.size(); ++i) out << (i ? ", " : "") << s[i];
  out << ")";
  return out.str();
}

Rejection reject(wire::ErrorCode code, std::string message) { return Rejection{code, std::move(message)}; }

std::optional<Rejection> check_id(const std::string& what, const std::string& id, uint32_t max_length, bool required) {
  if (required && id.empty()) return reject(wire::INVALID_REQUEST, what + " is empty");
  if (id.size() > max_length) {
    return reject(wire::INVALID_REQUEST, what + " has " + std::to_string(id.size()) + " characters, more than the " +
                                             std::to_string(max_length) + " this daemon allows");
  }
  return std::nullopt;
}

// Inside the map and collision free for the footprint (point2d: the cell itself).
bool pose_free(const FastCollisionChecker& checker, const std::string& model, const std::vector<double>& s) {
  if (model == "point2d" || s.size() < 3) return checker.map().grid.is_free_point(s[0], s[1]);
  return checker.is_free(s[0], s[1], s[2]);
}

}  // namespace

std::variant<ValidatedRequest, Rejection> validate_request(const wire::PlanRequest& r, const MapStore& maps,
                                                          const DaemonConfig& config) {
  const Limits& limits = config.limits();
  const std::string request_id = r.request_id().to_string(), map_id = r.map_id().to_string(), model = r.model().to_string(),
                    replaces = r.replaces().to_string();
  // The wire already bounds every id (bigha.idl); a configuration may only lower the bound.
  const uint32_t max_id = std::min<uint32_t>(limits.max_id_length(), BIGHA_MAX_ID_LENGTH);
  if (auto bad = check_id("request_id", request_id, max_id, true)) return *bad;
  if (auto bad = check_id("map_id", map_id, max_id, true)) return *bad;
  if (auto bad = check_id("replaces", replaces, max_id, false)) return *bad;
  if (replaces == request_id) return reject(wire::INVALID_REQUEST, "a request cannot replace itself");

  const int dim = model_state_dim(model);
  if (dim <= 0) {
    std::string known;
    for (const auto& name : model_names()) known += (known.empty() ? "" : ", ") + name;
    return reject(wire::UNKNOWN_MODEL, "unknown model '" + model + "'; known models: " + known);
  }
  if (static_cast<int>(r.start().size()) != dim || static_cast<int>(r.goal().size()) != dim) {
    return reject(wire::INVALID_REQUEST, "model " + model + " needs states of " + std::to_string(dim) +
                                             " numbers; start has " + std::to_string(r.start().size()) + ", goal has " +
                                             std::to_string(r.goal().size()));
  }
  if (!all_finite(r.start())) return reject(wire::INVALID_REQUEST, "start " + state_text(r.start()) + " holds a non-finite number");
  if (!all_finite(r.goal())) return reject(wire::INVALID_REQUEST, "goal " + state_text(r.goal()) + " holds a non-finite number");

  ValidatedRequest out;
  PlanProblem& p = out.problem;
  p.model = model;
  p.start = r.start();
  p.goal = r.goal();
  const auto& tol = r.tolerance();
  for (double v : {tol.along_track_m(), tol.cross_track_m(), tol.heading_rad(), tol.speed_mps()}) {
    if (std::isnan(v) || v <= 0) {
      return reject(wire::INVALID_REQUEST, "goal tolerances must be positive numbers (along_track_m, cross_track_m, "
                                           "heading_rad, speed_mps; use a huge value to ignore one)");
    }
  }
  p.tolerance = GoalTolerance{tol.along_track_m(), tol.cross_track_m(), tol.heading_rad(), tol.speed_mps()};
  const auto& st = r.start_tolerance();
  for (double v : {st.along_track_m(), st.cross_track_m(), st.heading_rad(), st.speed_mps()}) {
    if (!std::isfinite(v) || v < 0) {
      return reject(wire::INVALID_REQUEST, "start_tolerance values must be finite and >= 0 (along_track_m, "
                                           "cross_track_m, heading_rad, speed_mps; all 0 = the exact start state)");
    }
  }
  p.start_tolerance = StartTolerance{st.along_track_m(), st.cross_track_m(), st.heading_rad(), st.speed_mps()};
  const auto& fp = r.footprint();
  if (fp.length_m() != 0 || fp.width_m() != 0) {
    // The collision checker splits the footprint into about length / width pieces: a 100 m x 1e-7 m
    // footprint made one check run for minutes (found by fuzz/fuzz_request), hence the 1 cm and 100:1.
    if (!std::isfinite(fp.length_m()) || !std::isfinite(fp.width_m()) || fp.length_m() < 0.01 || fp.width_m() < 0.01 ||
        fp.length_m() > 100 || fp.width_m() > 100 || fp.length_m() > 100 * fp.width_m() ||
        fp.width_m() > 100 * fp.length_m()) {
      return reject(wire::INVALID_REQUEST, "footprint length_m and width_m must be in [0.01, 100] metres, neither more "
                                           "than 100 times the other (0, 0 = default)");
    }
    p.footprint = Footprint{fp.length_m(), fp.width_m()};
  }

  PlanOptions& o = out.options;
  o.schedule = Schedule::kThreads;
  o.planner = r.options().bidirectional() ? PlannerKind::kBidirectional : PlannerKind::kForward;
  o.hysteresis = r.options().hysteresis();
  switch (r.options().near_meet()) {
    case wire::NEAR_MEET_EXACT: o.near_meet = NearMeetMode::kExact; break;
    case wire::NEAR_MEET_PAPER: o.near_meet = NearMeetMode::kPaper; break;
    default: return reject(wire::INVALID_REQUEST, "options.near_meet must be NEAR_MEET_EXACT or NEAR_MEET_PAPER");
  }
  if (o.hysteresis < -1) return reject(wire::INVALID_REQUEST, "hysteresis must be -1 (never drop a level) or >= 0");
  if (!r.options().lcr().empty()) {
    if (static_cast<int>(r.options().lcr().size()) != dim) {
      return reject(wire::INVALID_REQUEST, "lcr needs one radius per state dimension (" + std::to_string(dim) + "), got " +
                                               std::to_string(r.options().lcr().size()));
    }
    for (double v : r.options().lcr()) {
      if (!std::isfinite(v) || v <= 0) return reject(wire::INVALID_REQUEST, "every lcr radius must be a positive number");
    }
    o.lcr = r.options().lcr();
  }
  const auto& b = r.budget();
  if (b.max_expansions_per_direction() > limits.max_expansions() || b.max_expansions_total() > limits.max_expansions()) {
    return reject(wire::INVALID_REQUEST, "expansion budget above this daemon's limit of " +
                                             std::to_string(limits.max_expansions()));
  }
  if (!std::isfinite(b.deadline_ms()) || b.deadline_ms() < 0 || b.deadline_ms() > limits.max_deadline_ms()) {
    std::ostringstream msg;
    msg << "deadline_ms must be in 0.." << limits.max_deadline_ms() << " (0 = the daemon's default), got " << b.deadline_ms();
    return reject(wire::INVALID_REQUEST, msg.str());
  }
  o.max_expansions_per_direction = b.max_expansions_per_direction();
  o.max_expansions_total = b.max_expansions_total();
  if (o.max_expansions_per_direction == 0 && o.max_expansions_total == 0) {
    o.max_expansions_per_direction = config.defaults().max_expansions_per_direction();
  }
  o.deadline_ms = b.deadline_ms() > 0 ? b.deadline_ms() : config.defaults().deadline_ms();
  if (o.max_expansions_per_direction == 0 && o.max_expansions_total == 0 && o.deadline_ms <= 0) {
    return reject(wire::INVALID_REQUEST, "the request has no budget: give max expansions or a deadline");
  }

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
  const GridMap& grid = out.map->grid;
  auto where = [&](const std::vector<double>& s) {
    std::ostringstream m;
    m << state_text(s) << " lies outside map '" << map_id << "' (x in [" << grid.origin_x_m << ", "
      << grid.origin_x_m + grid.width_m() << "), y in [" << grid.origin_y_m << ", " << grid.origin_y_m + grid.height_m()
      << ") metres)";
    return m.str();
  };
  if (!grid.contains(p.start[0], p.start[1])) return reject(wire::START_OUTSIDE_MAP, "start " + where(p.start));
  if (!grid.contains(p.goal[0], p.goal[1])) return reject(wire::GOAL_OUTSIDE_MAP, "goal " + where(p.goal));
  const FastCollisionChecker checker(out.map, p.footprint);
  if (!pose_free(checker, p.model, p.start)) {
    return reject(wire::START_IN_COLLISION, "start " + state_text(p.start) + ": the vehicle footprint touches an obstacle of map '" +
                                                map_id + "' version " + std::to_string(out.map->version));
  }
  if (!pose_free(checker, p.model, p.goal)) {
    return reject(wire::GOAL_IN_COLLISION, "goal " + state_text(p.goal) + ": the vehicle footprint touches an obstacle of map '" +
                                               map_id + "' version " + std::to_string(out.map->version));
  }
  if (std::string message = validate_problem(*out.map, p, o); !message.empty()) {
    return reject(wire::INVALID_REQUEST, message);
  }
  return out;
}

}  // namespace bigha::service
