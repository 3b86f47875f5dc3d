#pragma once
// The search's kinds, one enum per concept with its names beside it: shared by BiIgha (the search)
// and the planner facade, so neither converts the other's copy.
#include <cstdint>
#include <optional>
#include <string_view>

namespace bigha {

// Which directions search.
enum class PlannerKind : uint8_t { kForward, kBackward, kBidirectional };
// How the two searches share time: alternating pops on one thread, or one thread each.
enum class Schedule : uint8_t { kLockstep, kThreads };
// Which join gave a solution.
enum class SolutionSource : uint8_t {
  kForwardGoal,   // the Forward search reached the goal region
  kBackwardGoal,  // a Backward branch joined to the start
  kNearMeet,      // a Forward and a Backward branch joined where they met
  kPrevious       // a warm start: the request's previous path, joined to its start (planner.hpp)
};

inline constexpr std::string_view to_string(PlannerKind k) {
  switch (k) {
    case PlannerKind::kForward: return "forward";
    case PlannerKind::kBackward: return "backward";
    case PlannerKind::kBidirectional: return "bi";
  }
  return "?";
}
inline constexpr std::optional<PlannerKind> parse_planner_kind(std::string_view s) {
  if (s == "forward") return PlannerKind::kForward;
  if (s == "backward") return PlannerKind::kBackward;
  if (s == "bi" || s == "bidirectional") return PlannerKind::kBidirectional;
  return std::nullopt;
}

inline constexpr std::string_view to_string(Schedule s) { return s == Schedule::kLockstep ? "lockstep" : "threads"; }
inline constexpr std::optional<Schedule> parse_schedule(std::string_view s) {
  if (s == "lockstep") return Schedule::kLockstep;
  if (s == "threads") return Schedule::kThreads;
  return std::nullopt;
}

inline constexpr std::string_view to_string(SolutionSource s) {
  switch (s) {
    case SolutionSource::kForwardGoal: return "forward";
    case SolutionSource::kBackwardGoal: return "backward";
    case SolutionSource::kNearMeet: return "near-meet";
    case SolutionSource::kPrevious: return "previous";
  }
  return "?";
}

}  // namespace bigha
