#pragma once
// The settings of one IGHA* search direction (igha.hpp), and what it records of each solution.
#include <cstdint>
#include <vector>

#include "bigha/core/search/termination.hpp"

namespace bigha {

enum class IghaVariant : uint8_t {
  kIgha,            // freeze and re-activate across levels
  kHybridAStar,     // one fixed level; dominated vertices are never revisited; stops at the first solution
  kRestartPerLevel  // HA*M: Hybrid A* from scratch at level 0, 1, ..., keeping the incumbent cost
};

struct IghaConfig {
  int num_levels = 5;                 // levels 0..num_levels-1; past the last the level is clamped
  double division_factor = 2.0;
  std::vector<double> level0_cell;    // per dimension; empty = the model's level0_cell()
  int hysteresis = -1;                // H; < 0 means infinity (the level never drops); IGHA* only
  IghaVariant variant = IghaVariant::kIgha;
  int fixed_level = 2;                // level of kHybridAStar
  // Drop a successor when a vertex of no higher cost already sits in its cell one level finer than
  // the finest: states closer than that are not worth telling apart, and the tree stays finite.
  bool dedupe = true;
  SearchTermination termination;      // budgets, memory cap, deadline, stop tokens
  bool record_expansions = false;     // keep the order of expansions (tests)
};

struct SolutionRecord {
  double cost;
  uint64_t expansions;
  int level;
};

}  // namespace bigha
