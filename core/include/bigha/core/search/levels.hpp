#pragma once
// The one bound on resolution levels, shared by the search (igha.hpp) and the planner's validation.

namespace bigha {

// Resolution levels a search may use (num_levels in 1..kMaxLevels). Igha keys cells by 32-bit
// integers one level finer than the finest (the dedupe level): with division factor 2, 16 levels
// give 65536 cells per level-0 cell, so a 1 km map at a 1 m level-0 cell is 6.6e7 < 2^31 cells wide;
// more levels overflow the keys of real maps. (igha.hpp allowed 250 and the planner 16 before.)
inline constexpr int kMaxLevels = 16;

}  // namespace bigha
