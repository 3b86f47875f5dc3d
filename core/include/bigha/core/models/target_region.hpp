#pragma once
// The goal and start regions of the pose models (kinematic car, kinodynamic car, hovercraft), built
// the same way by each: the PoseBox of the goal tolerance around the goal pose and the PoseBox of the
// start tolerance around the start pose (by default the start pose itself), with each side's speed
// band in m/s (for the models whose state has a speed). Forward searches end in the goal region,
// Backward searches in the start region.
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/models/pose_box.hpp"

namespace bigha {

struct TargetRegions {
  PoseBox goal, start;
  double goal_speed_mps = 0, start_speed_mps = 0;  // |speed error| bands, m/s

  TargetRegions() = default;
  // States whose first three entries are x, y (metres) and theta (radians, wrapped).
  template <class State>
  TargetRegions(const State& start_state, const State& goal_state, const GoalTolerance& tolerance,
                const StartTolerance& start_tolerance)
      : goal(goal_state[0], goal_state[1], goal_state[2], tolerance.along_track_m, tolerance.cross_track_m,
             tolerance.heading_rad),
        start(start_state[0], start_state[1], start_state[2], start_tolerance.along_track_m,
              start_tolerance.cross_track_m, start_tolerance.heading_rad),
        goal_speed_mps(tolerance.speed_mps), start_speed_mps(start_tolerance.speed_mps) {}

  // The region a search in direction dir must reach: the goal's Forward, the start's Backward.
  const PoseBox& box(Direction dir) const { return dir == Direction::kForward ? goal : start; }
  double speed_mps(Direction dir) const { return dir == Direction::kForward ? goal_speed_mps : start_speed_mps; }
};

}  // namespace bigha
