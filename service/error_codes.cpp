#include "error_codes.hpp"

namespace bigha::service {

wire::ErrorCode to_wire(PlanErrorCode code) {
  switch (code) {
    case PlanErrorCode::kNone: return wire::ERROR_NONE;
    case PlanErrorCode::kNoMap: return wire::UNKNOWN_MAP;
    case PlanErrorCode::kUnknownModel: return wire::UNKNOWN_MODEL;
    case PlanErrorCode::kInvalidState: return wire::INVALID_STATE;
    case PlanErrorCode::kStartOutsideMap: return wire::START_OUTSIDE_MAP;
    case PlanErrorCode::kGoalOutsideMap: return wire::GOAL_OUTSIDE_MAP;
    case PlanErrorCode::kStartInCollision: return wire::START_IN_COLLISION;
    case PlanErrorCode::kGoalInCollision: return wire::GOAL_IN_COLLISION;
    case PlanErrorCode::kInvalidTolerance: return wire::INVALID_TOLERANCE;
    case PlanErrorCode::kInvalidFootprint: return wire::INVALID_FOOTPRINT;
    case PlanErrorCode::kInvalidOption: return wire::INVALID_OPTION;
    case PlanErrorCode::kInvalidVehicle: return wire::INVALID_VEHICLE;
  }
  return wire::INTERNAL;  // a code added to the core without a case here: the unit test fails
}

}  // namespace bigha::service
