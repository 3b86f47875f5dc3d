#pragma once
// The goal region of a plan, and the start region, shared by the models and the planner facade.

namespace bigha {

struct GoalTolerance {
  double along_track_m = 2.0;   // |offset along the goal heading| (cars); the goal radius for point2d
  double cross_track_m = 2.0;   // |offset across the goal heading|
  double heading_rad = 0.2;     // |heading - goal heading|
  double speed_mps = 1e9;       // |v - goal v| (kinodynamic car); |velocity - goal velocity| (hovercraft)
};

// Where the Backward search may end, around the start state, with the same meaning per field as
// GoalTolerance. The default is the start state itself: a Backward branch then joins the start
// through the model's exact connection, and every emitted path begins at the exact start. A wider
// start region (e.g. for a vehicle that only needs to begin near a pose) is the caller's choice.
struct StartTolerance {
  double along_track_m = 0.0;
  double cross_track_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

}  // namespace bigha
