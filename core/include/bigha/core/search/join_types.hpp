#pragma once
// How Bi-IGHA* joins its two searches, and what the joins cost: shared by the search and the
// planner facade.
#include <cstdint>
#include <optional>
#include <string_view>

namespace bigha {

enum class NearMeetMode : uint8_t {
  kExact,  // the model's connect(u, v) and the Backward branch's controls: executable paths, true costs
  kPaper   // the paper's open-loop rule: a straight bridge within R_LCR, free at half-cell spacing,
           // charged a lower bound of its cost (for reproduction; such paths are not executable)
};

inline std::string_view to_string(NearMeetMode m) { return m == NearMeetMode::kExact ? "exact" : "paper"; }
inline std::optional<NearMeetMode> parse_near_meet_mode(std::string_view s) {
  if (s == "exact") return NearMeetMode::kExact;
  if (s == "paper") return NearMeetMode::kPaper;
  return std::nullopt;
}

// Join statistics of a plan (both directions).
struct JoinCounts {
  uint64_t candidates = 0;  // near-meet pairs (and start joins) whose rank could beat the incumbent
  uint64_t attempts = 0;    // joins tried (connect or bridge, then the Backward branch)
  uint64_t successes = 0;   // joins that gave a drivable (exact) or bridgeable (paper) path
  uint64_t cached = 0;      // candidates skipped because the same pair had failed before
  uint64_t by_replay = 0;   // exact joins made by the Backward branch's controls alone, without connect
  uint64_t over_budget = 0; // candidates not tried because the direction had spent its join budget
};

}  // namespace bigha
