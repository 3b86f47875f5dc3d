#pragma once
// The core's reasons for refusing a problem, as wire error codes: one wire::ErrorCode per
// PlanErrorCode, by name (a switch, never a cast of the number), so the daemon and `bigha plan`
// offline refuse the same problems for the same reasons.
#include "bigha/core/planner.hpp"
#include "bigha/wire/bigha.h"

namespace bigha::service {

wire::ErrorCode to_wire(PlanErrorCode code);

}  // namespace bigha::service
