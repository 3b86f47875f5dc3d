#pragma once
// What the code around the search needs to know of a model by name, without its header: filled from
// the models' own constants by the registry (registry.hpp), looked up here by name.
#include <array>
#include <cstddef>
#include <span>
#include <string_view>

namespace bigha {

struct ModelInfo {
  std::string_view name;                         // the model's kName, e.g. "kinematic_car"
  std::size_t dim = 0;                           // state dimension
  std::span<const std::string_view> state_names; // per dimension, e.g. x, y, theta (JSON keys)
  std::span<const std::string_view> state_units; // per dimension: m, rad, m/s, rad/s
  std::string_view cost_unit;                    // "m" (path length) or "s" (time)
  // Near-meet radius per dimension, state units, for the default parameters; a plan without an LCR
  // in its options takes the built model's, derived from its parameters (model_default_lcr).
  std::span<const double> default_lcr;
  bool uses_footprint = true;                    // false: a point robot (start/goal checked as points)
  // Memory one stored vertex costs a plan (the daemon's vertex cap, service/memory_budget.cpp): peak
  // RSS growth over stored vertices of one bidirectional plan run to a 1,000,000-expansion budget
  // (thread schedule) on this project's maps: kinematic_car 129 B (Berlin, 876k vertices),
  // kinodynamic_car 164 B and hovercraft 203 B (generated terrain, 508k and 4.0M vertices); forward-only
  // runs cost less (80, 97, 176 B); point2d's searches stay small. Rounded up by a quarter for
  // allocator slack: 160, 208, 256 B (point2d as kinematic_car).
  std::size_t plan_bytes_per_vertex = 0;
  // Sampled test problems draw this dimension in [lo, hi] (a forward speed); dim = none.
  std::size_t sampled_speed_index = 0;
  std::array<double, 2> sampled_speed_mps{};
};

// The production models in registry order.
std::span<const ModelInfo> builtin_models();
// The model named `name`, or nullptr.
const ModelInfo* find_model(std::string_view name);

}  // namespace bigha
