#pragma once
// The boundary check of a plan request: converts the wire request into core types and refuses, with
// a specific error code and a message a user can act on, anything the planner must not see.
#include <optional>
#include <string>
#include <variant>

#include "bigha/core/planner.hpp"
#include "bigha/wire/bigha.h"
#include "config.pb.h"
#include "map_store.hpp"
#include "vehicle_profiles.hpp"

namespace bigha::service {

struct ValidatedRequest {
  PlanProblem problem;
  PlanOptions options;
  MapSnapshotPtr map;  // the snapshot the request will plan on, kept for its whole life
};

struct Rejection {
  wire::ErrorCode code = wire::INVALID_REQUEST;
  std::string message;
};

// Checks, in order: ids, the vehicle profile (held: else UNKNOWN_VEHICLE; for the request's model:
// else INVALID_VEHICLE), the options' enum values, budgets against this daemon's limits (0 = up to
// the limit), the map (known, recent enough); then the core's validate_problem (model, states,
// tolerances, footprint, start and goal inside the map and collision free, option ranges, the
// vehicle's parameters), its PlanErrorCode mapped one to one (error_codes.hpp). Never plans.
std::variant<ValidatedRequest, Rejection> validate_request(const wire::PlanRequest& request, const MapStore& maps,
                                                          const VehicleProfiles& vehicles, const DaemonConfig& config);

}  // namespace bigha::service
