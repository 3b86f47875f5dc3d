#pragma once
// A toy model for the registry test: a point that walks one step_m along x or y (4 controls), cost
// the distance walked (m). The whole model is this header; test_model_registry.cpp registers it with
// one line (WithModels<BuiltinModels, ToyManhattan>) and plans it with BiIgha like any other model.
// Start and goal on the same step_m lattice let the two searches meet in coinciding states (a model
// without connect joins only those).
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string_view>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/models/point2d.hpp"  // segment_free

namespace bigha::test {

struct ToyManhattanParams {
  double step_m = 0.5;
};

class ToyManhattan {
 public:
  using State = std::array<double, 2>;
  static constexpr std::size_t kDim = 2;
  static constexpr std::string_view kName = "toy_manhattan";
  static constexpr std::array<bool, 2> kPeriodic = {false, false};
  static constexpr std::array<std::string_view, 2> kStateNames = {"x", "y"};
  static constexpr std::array<std::string_view, 2> kStateUnits = {"m", "m"};
  static constexpr std::string_view kCostUnit = "m";
  static constexpr std::array<double, 2> kDefaultLcr = {1.0, 1.0};
  static constexpr bool kUsesFootprint = false;
  static constexpr std::size_t kPlanBytesPerVertex = 160;

  // Goal region: L1 distance to the goal at most tolerance.along_track_m; start region likewise with
  // start_tolerance.along_track_m (0: the start itself).
  ToyManhattan(MapSnapshotPtr map, Footprint /*footprint*/, State start, State goal, GoalTolerance tolerance,
               ToyManhattanParams params = {}, StartTolerance start_tolerance = {})
      : map_(std::move(map)), start_(start), goal_(goal), goal_l1_m_(tolerance.along_track_m),
        start_l1_m_(start_tolerance.along_track_m), params_(params) {
    if (!map_) throw std::invalid_argument("toy_manhattan: no map");
  }

  int num_controls() const { return 4; }
  double propagate(const State& s, int control, Direction dir, State& out) const {
    const State to = move(s, control, dir);
    if (!is_valid(to) || !segment_free(map_->grid, s[0], s[1], to[0], to[1])) return kInf;
    out = to;
    return params_.step_m;
  }
  void edge_samples(const State& s, int control, Direction dir, std::vector<State>& samples) const {
    samples.push_back(move(s, control, dir));
  }
  double heuristic(const State& s, Direction dir) const {
    return dir == Direction::kForward ? std::max(0.0, l1(s, goal_) - goal_l1_m_) : std::max(0.0, l1(s, start_) - start_l1_m_);
  }
  bool in_target(const State& s, Direction dir) const {
    return dir == Direction::kForward ? l1(s, goal_) <= goal_l1_m_ : l1(s, start_) <= start_l1_m_;
  }
  State sample_goal(std::mt19937_64& /*rng*/) const { return goal_; }
  bool is_valid(const State& s) const { return map_->grid.contains(s[0], s[1]) && map_->grid.is_free_point(s[0], s[1]); }
  double cost_lower_bound(const State& a, const State& b) const { return l1(a, b); }
  const State& start() const { return start_; }
  const State& goal() const { return goal_; }
  std::array<double, 2> level0_cell() const { return {4 * params_.step_m, 4 * params_.step_m}; }
  State abs_limits() const { return {0.0, 0.0}; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static double l1(const State& a, const State& b) { return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]); }
  State move(const State& s, int control, Direction dir) const {
    const double d = (dir == Direction::kForward ? 1.0 : -1.0) * params_.step_m;
    return control < 2 ? State{s[0] + (control == 0 ? d : -d), s[1]} : State{s[0], s[1] + (control == 2 ? d : -d)};
  }

  MapSnapshotPtr map_;
  State start_, goal_;
  double goal_l1_m_, start_l1_m_;
  ToyManhattanParams params_;
};

}  // namespace bigha::test
