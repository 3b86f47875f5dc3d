// Every core PlanErrorCode maps to its own wire::ErrorCode (issue 14): a code added to the core
// without a case in service/error_codes.cpp, or two codes sharing one wire code, fail here.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "error_codes.hpp"

namespace bigha::service {
namespace {

TEST(ErrorCodes, EveryCoreCodeMapsToItsOwnWireCode) {
  std::set<int> seen;
  for (int c = 0; c <= static_cast<int>(PlanErrorCode::kLast); ++c) {
    const auto code = static_cast<PlanErrorCode>(c);
    const wire::ErrorCode w = to_wire(code);
    EXPECT_NE(w, wire::INTERNAL) << to_string(code) << " has no wire code";
    EXPECT_NE(to_string(code), "?") << "core code " << c << " has no name";
    EXPECT_TRUE(seen.insert(static_cast<int>(w)).second) << to_string(code) << " shares its wire code";
  }
}

TEST(ErrorCodes, NamesMatch) {
  EXPECT_EQ(to_wire(PlanErrorCode::kNone), wire::ERROR_NONE);
  EXPECT_EQ(to_wire(PlanErrorCode::kStartOutsideMap), wire::START_OUTSIDE_MAP);
  EXPECT_EQ(to_wire(PlanErrorCode::kGoalOutsideMap), wire::GOAL_OUTSIDE_MAP);
  EXPECT_EQ(to_wire(PlanErrorCode::kStartInCollision), wire::START_IN_COLLISION);
  EXPECT_EQ(to_wire(PlanErrorCode::kGoalInCollision), wire::GOAL_IN_COLLISION);
  EXPECT_EQ(to_wire(PlanErrorCode::kUnknownModel), wire::UNKNOWN_MODEL);
  EXPECT_EQ(to_wire(PlanErrorCode::kInvalidState), wire::INVALID_STATE);
  EXPECT_EQ(to_wire(PlanErrorCode::kInvalidTolerance), wire::INVALID_TOLERANCE);
  EXPECT_EQ(to_wire(PlanErrorCode::kInvalidFootprint), wire::INVALID_FOOTPRINT);
  EXPECT_EQ(to_wire(PlanErrorCode::kInvalidOption), wire::INVALID_OPTION);
  EXPECT_EQ(to_wire(PlanErrorCode::kInvalidVehicle), wire::INVALID_VEHICLE);
}

}  // namespace
}  // namespace bigha::service
