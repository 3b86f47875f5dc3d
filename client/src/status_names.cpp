#include "bigha/client/client.hpp"

namespace bigha {

std::string_view to_string(RequestStatus s) {
  switch (s) {
    case RequestStatus::kAccepted: return "ACCEPTED";
    case RequestStatus::kExecuting: return "EXECUTING";
    case RequestStatus::kSucceeded: return "SUCCEEDED";
    case RequestStatus::kCanceled: return "CANCELED";
    case RequestStatus::kAborted: return "ABORTED";
    case RequestStatus::kRejected: return "REJECTED";
    case RequestStatus::kTimedOut: return "TIMED_OUT";
  }
  return "?";
}

std::string_view to_string(ErrorCode c) {
  switch (c) {
    case ErrorCode::kNone: return "NONE";
    case ErrorCode::kStartOutsideMap: return "START_OUTSIDE_MAP";
    case ErrorCode::kGoalOutsideMap: return "GOAL_OUTSIDE_MAP";
    case ErrorCode::kStartInCollision: return "START_IN_COLLISION";
    case ErrorCode::kGoalInCollision: return "GOAL_IN_COLLISION";
    case ErrorCode::kUnknownMap: return "UNKNOWN_MAP";
    case ErrorCode::kStaleMap: return "STALE_MAP";
    case ErrorCode::kUnknownModel: return "UNKNOWN_MODEL";
    case ErrorCode::kInvalidRequest: return "INVALID_REQUEST";
    case ErrorCode::kOverCapacity: return "OVER_CAPACITY";
    case ErrorCode::kNoPathInBudget: return "NO_PATH_IN_BUDGET";
    case ErrorCode::kInternal: return "INTERNAL";
    case ErrorCode::kInvalidState: return "INVALID_STATE";
    case ErrorCode::kInvalidTolerance: return "INVALID_TOLERANCE";
    case ErrorCode::kInvalidFootprint: return "INVALID_FOOTPRINT";
    case ErrorCode::kInvalidOption: return "INVALID_OPTION";
    case ErrorCode::kUnknownVehicle: return "UNKNOWN_VEHICLE";
    case ErrorCode::kInvalidVehicle: return "INVALID_VEHICLE";
  }
  return "?";
}

std::optional<Solution> PlanOutcome::best() const {
  std::optional<Solution> best;
  for (const auto& s : solutions) {
    if (!best || s.cost < best->cost) best = s;
  }
  return best;
}

}  // namespace bigha
