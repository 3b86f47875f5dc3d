#pragma once
// The simulated vehicle of bigha-closed-loop: a KinodynamicCar state (x, y in metres, theta in
// radians, v in m/s) that drives along the states of a planned path by their time stamps; every
// state it reaches is checked against the FULL map with the model's own checks.
//
// Following: each segment of a received path (state i-1 -> state i) is classified once. A segment
// that one integration step of one of the model's controls reproduces (to 1e-4) is a model edge;
// one that a step of a control inside the model's ranges reproduces (KinodynamicCar::infer_steer,
// the steps of an exact connection) is a connection step. The vehicle moves along either exactly
// (constant curvature and acceleration), also to a time inside the step. Any other segment is a
// paper-mode near-meet bridge of Bi-IGHA* (a straight line in state space, which may change heading
// and speed faster than any control can). BridgePolicy says what the vehicle does with one:
//   kInterpolate  drives along the bridge's states by linear interpolation, whatever it takes (what
//                 the planner's bridge check assumes; the vehicle may then do what no control can);
//   kDrivable     drives a bridge only if it is drivable (below); it does not take a plan whose first
//                 tick holds an undrivable bridge (drive.hpp picks the cheapest solution that has
//                 none), and on reaching one later, while it keeps driving an older plan, it stops
//                 following that plan and brakes.
// A bridge (a run of bridge segments) is drivable when some control could cover it in its time:
// |dv| <= max |accel| * dt and |dtheta| <= max curvature * its length.
// When the path runs out the vehicle brakes straight ahead at the model's strongest deceleration
// until it stands.
//
// Checks, on the full map, of every path state passed, the state at the end of each tick and every
// 10 ms while braking: the footprint (FastCollisionChecker; outside the map is a collision), |v|
// below the top speed, and attitude / vertical load / rollover with the curvature of the driven
// segment (on a bridge 0, what the planner checks along bridges, KinodynamicCar::is_valid). A
// collision anywhere is a violation. A broken speed, attitude, load or rollover limit is a violation
// at the states the model defines feasibility by (path states: every integration state and the
// checked bridge points) and while braking; inside a step or bridge of the path it is only counted
// (limit_breaks_between_states): the model defines an edge's feasibility by its integration states,
// 0.05 s apart, not by the terrain between them.
#include <array>
#include <string>
#include <vector>

#include "bigha/core/models/kinodynamic_car.hpp"

namespace bigha::closed_loop {

using CarState = std::array<double, 4>;  // x_m, y_m, theta_rad, v_mps

// A received path, its segments classified.
struct Trajectory {
  std::vector<CarState> states;
  std::vector<double> times_s;     // from the plan's start
  // Per state i >= 1: the model control of segment i-1 -> i, kConnection or kBridge; with the
  // curvature (1/m) and acceleration (m/s^2) it is driven with (0 on bridges).
  std::vector<int> control;
  std::vector<double> curvature, accel;
  static constexpr int kBridge = -1;
  static constexpr int kConnection = -2;
  double duration_s() const { return times_s.empty() ? 0.0 : times_s.back(); }
};

// Classifies the segments of a path with the model's controls. Throws std::invalid_argument when the
// path is malformed (sizes, decreasing times, states of the wrong size).
Trajectory classify_path(const KinodynamicCar& car, const std::vector<std::vector<double>>& path,
                         const std::vector<double>& times_s);

// Where the first undrivable bridge of `t` starts, seconds from its start; infinity if it has none.
double first_undrivable_bridge_s(const KinodynamicCar& car, const Trajectory& t);

// The model's motion from `s`: control (curvature k in 1/m, acceleration a in m/s^2) held for tau
// seconds (the model's formulas: an exact arc of curvature k over the distance driven).
CarState integrate(const CarState& s, double curvature_per_m, double accel_mps2, double tau_s);

enum class BridgePolicy { kInterpolate, kDrivable };
enum class Violation { kNone, kCollision, kLimits };

struct TickMotion {
  Violation violation = Violation::kNone;
  CarState at_violation{};
  std::string violation_detail;  // which check failed, on what kind of state
  double distance_m = 0;         // driven in the tick (along the states checked)
  double bridge_time_s = 0;      // of the tick spent on bridges
  bool braking = false;          // the plan had run out (or, kDrivable, reached an undrivable bridge)
  int limit_breaks_between_states = 0;  // limits broken inside a step or bridge (not a violation)
  // Bridges the vehicle drove into in the tick, of them undrivable ones (kInterpolate drives them),
  // and start bridges: those at the start of a plan (Bi-IGHA*'s Backward search reached the start
  // region, which is the goal tolerance around the start, and bridged from the start state to it).
  int bridges = 0, undrivable_bridges = 0, start_bridges = 0;
  double max_bridge_heading_change_rad = 0, max_bridge_speed_change_mps = 0;
  std::vector<CarState> passed;  // every state checked, in order, ending with the tick's end state
};

class Vehicle {
 public:
  // `car` is the model on the full map (its checker and limits are the ground truth).
  Vehicle(const KinodynamicCar& car, const CarState& start, BridgePolicy policy);

  const CarState& state() const { return state_; }
  // Drives this path from its time 0 on (its first state is the current state).
  void follow(Trajectory plan);
  // Moves dt_s along the plan (then braking), checking every state reached; stops at the first
  // violation (state() is the offending state then).
  TickMotion advance(double dt_s);

 private:
  enum class Where { kPlanState, kInsideStep, kInsideBridge, kBraking };
  Violation check(const CarState& s, double curvature_per_m, std::string& detail) const;
  bool reach(const CarState& s, double curvature_per_m, Where where, TickMotion& m);
  // Counts the bridge segment i belongs to, once; returns whether that bridge is drivable.
  bool note_bridge(std::size_t i, TickMotion& m);
  bool brake(double dt_s, TickMotion& m);  // false: a violation
  double bridge_overlap_s(double t0_s, double t1_s) const;  // plan time on bridges within [t0, t1]
  void drop_plan();

  const KinodynamicCar& car_;
  BridgePolicy policy_;
  CarState state_;
  Trajectory plan_;
  double cursor_s_ = 0;          // time along plan_
  std::size_t next_ = 1;         // index of the first plan state not yet passed
  std::size_t noted_ = 0;        // the last bridge segment note_bridge counted
  bool noted_drivable_ = true;   // whether that bridge is drivable
  double max_accel_mps2_ = 0;
};

}  // namespace bigha::closed_loop
