#pragma once
// Hovercraft: a planar rigid body that slides freely (R6: x, y in metres, theta in radians, vx, vy in
// m/s in the MAP frame, omega in rad/s; map frame as every model).
//
// Controls (9): body-frame thrust along the heading {-a, 0, +a} x yaw torque {-alpha, 0, +alpha}:
// control = thrust_index * 3 + torque_index. Optional linear damping: dv/dt = thrust - c v,
// domega/dt = torque - c_w omega.
//
// Integration: each of steps_per_edge steps of dt is a Strang splitting
//   damp(dt/2)  kick(dt/2)  drift(dt)  kick(dt/2)  damp(dt/2)
// with damp: v *= exp(-c dt/2), omega *= exp(-c_w dt/2); kick: v += dt/2 * a (cos theta, sin theta),
// omega += dt/2 * alpha; drift: (x, y) += dt v, theta += dt omega. The scheme is symmetric: the same
// step with -dt is its exact inverse (each stage inverts the other in reverse order), so Backward is
// the Forward code with dt negated and recovers the predecessor up to rounding, also with damping
// (it integrates the backward-in-time ODE with the adjoint scheme).
//
// Feasibility at every integration step (the edge's start state is a vertex, so it is valid):
// footprint free (FastCollisionChecker, map bounds first), |(vx, vy)| <= max_speed, |omega| <=
// max_yaw_rate. Runs of steps far from obstacles are certified by the clearance field with one
// look-up (edge_collision.hpp; the same answer as checking each step).
//
// Cost: time, dt * steps per edge (0.5 s). Goal region: the PoseBox of the tolerance around the goal
// and |(vx, vy) - goal velocity| <= tolerance.speed_mps (omega is free); Backward target: the same
// with the start tolerance around the start (by default the start state itself). Heuristic (time, admissible): the largest of
//   distance to the rectangle / (max_speed + a dt/2)        (fastest drift of a step),
//   velocity error beyond the band / (a + c max_speed)      (fastest change of velocity),
//   heading error beyond the band / (max_yaw_rate + alpha dt/2).
// With PlanOptions::heuristic = kObstacle also the obstacle-aware distance (obstacle_heuristic.hpp)
// / (max_speed + a dt/2).
//
// Connection (connection.hpp): local steering by shooting (shooting.hpp), as for the kinodynamic
// car: n steps of one duration h <= dt, thrust and torque constant over each of up to four blocks and
// anywhere in [-a, a] x [-alpha, alpha]; solved until the motion ends within 1e-9 (m, rad, m/s,
// rad/s) of v in every dimension, else it fails. Checked like edges: limits at every state, and the
// footprint along every step by the motion rule (within a step the pose moves only in the drift,
// linearly in time, while the heading turns at a constant rate). Cost: its duration.
//
// Joins replay first (kJoinByReplayFirst): driving v's Backward branch with its own controls from u
// reaches the goal region far more often than shooting from u to v succeeds (race-2, 12 problems:
// first solutions after a median 6.3k expansions against 26k, 4 joins per plan against 2).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"
#include "bigha/core/models/connection.hpp"
#include "bigha/core/models/edge_collision.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/models/obstacle_bound.hpp"
#include "bigha/core/models/planar_step.hpp"
#include "bigha/core/models/start_memo.hpp"
#include "bigha/core/models/target_region.hpp"
#include "bigha/core/models/vehicle_params.hpp"

namespace bigha {

class Hovercraft {
 public:
  using State = std::array<double, 6>;
  static constexpr std::size_t kDim = 6;
  static constexpr std::string_view kName = "hovercraft";
  static constexpr std::array<bool, 6> kPeriodic = {false, false, true, false, false, false};
  // Registry facts (models/registry.hpp): state names and units, cost unit, the default
  // near-meet radius per dimension (the paper's base LCR, state units, for the default parameters:
  // default_lcr() derives it for the model's own), footprint use.
  static constexpr std::array<std::string_view, 6> kStateNames = {"x", "y", "theta", "vx", "vy", "omega"};
  static constexpr std::array<std::string_view, 6> kStateUnits = {"m", "m", "rad", "m/s", "m/s", "rad/s"};
  static constexpr std::string_view kCostUnit = "s";
  static constexpr std::array<double, 6> kDefaultLcr = {1.0, 1.0, kPi / 2, 2.5, 2.5, kPi / 2};
  static constexpr bool kUsesFootprint = true;
  static constexpr std::size_t kPlanBytesPerVertex = 256;  // memory per stored vertex (model_info.hpp)
  static constexpr bool kJoinByReplayFirst = true;  // see the header comment

  // One step of a connection: body-frame thrust (m/s^2) and yaw torque (rad/s^2) held for dt_s.
  struct Steer {
    double thrust_mps2;
    double torque_radps2;
    double dt_s;
  };

  // Throws std::invalid_argument for parameters outside their ranges (hovercraft.cpp).
  Hovercraft(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
             HovercraftParams params = {}, StartTolerance start_tolerance = {});

  int num_controls() const { return static_cast<int>(controls_.size()); }

  double propagate(const State& s, int control, Direction dir, State& out) const {
    const StartPose start = start_pose(serial_, checker_, s[0], s[1], s[2]);
    Integrator in(*this, s, start.c, start.s, controls_[control], dir);
    // A step drifts dt * |v_half| with |v_half| <= |v| exp(c dt / 2) + a dt / 2 (the exponential for
    // Backward's undamping), and |v| is within the limit after every step (and, for valid states,
    // before the first).
    const double speed2 = s[3] * s[3] + s[4] * s[4];
    const double speed = speed2 <= max_speed2_ ? params_.max_speed_mps : std::max(std::hypot(s[3], s[4]), params_.max_speed_mps);
    const double step_reach = params_.dt_s * (speed * undamp_half_ + 0.5 * params_.dt_s * params_.thrust_mps2);
    EdgeCollision collision(checker_, circumscribed_m_, step_reach);
    collision.start_from_clearance(0, start.clearance);
    for (int i = 1; i <= params_.steps_per_edge; ++i) {
      const double x0 = in.x, y0 = in.y, th0 = in.th, c0 = in.c, s0 = in.s;
      in.step();
      if (!limits_ok(in.vx, in.vy, in.w)) return kInf;
      // Inside a step the craft moves in a straight line and turns at a constant rate (one drift
      // with the half-step velocity, one rotation).
      const double dx = in.x - x0, dy = in.y - y0, dth = in.th - th0;
      auto pose_at = [&](double f) {
        PlanarPose q{x0 + f * dx, y0 + f * dy, c0, s0};
        double rs, rc;
        sincos_small(f * dth, rs, rc);
        rotate(q.c, q.s, rc, rs);
        return q;
      };
      if (!collision.step_free(i, PlanarPose{x0, y0, c0, s0}, PlanarPose{in.x, in.y, in.c, in.s},
                               spin_bend_m(dth, circumscribed_m_), pose_at)) {
        return kInf;
      }
    }
    out = in.state();
    return edge_time_s_;
  }

  void edge_samples(const State& s, int control, Direction dir, std::vector<State>& samples) const {
    Integrator in(*this, s, std::cos(s[2]), std::sin(s[2]), controls_[control], dir);
    for (int i = 0; i < params_.steps_per_edge; ++i) {
      in.step();
      samples.push_back(in.state());
    }
  }

  double heuristic(const State& s, Direction dir) const {
    const PoseBox& box = regions_.box(dir);
    const State& ref = dir == Direction::kForward ? goal_ : start_;
    const double t_pos = box.distance_m(s[0], s[1]) * inv_drift_speed_;
    const double t_vel = time_for(std::hypot(s[3] - ref[3], s[4] - ref[4]) - regions_.speed_mps(dir), inv_accel_);
    const double t_turn = box.heading_excess_rad(s[2]) * inv_yaw_rate_;
    return std::max({t_pos, t_vel, t_turn, obstacle_(s[0], s[1], dir)});
  }

  // The obstacle-aware heuristic (obstacle_bound.hpp): the region's rectangle; time per metre at the
  // fastest drift of a step.
  PoseBox target_area(Direction dir) const { return regions_.box(dir); }
  double cost_per_m() const { return inv_drift_speed_; }
  void set_obstacle_heuristic(Direction dir, ObstacleHeuristicPtr h) { obstacle_.set(dir, std::move(h), cost_per_m()); }
  const ObstacleBound& obstacle_bound() const { return obstacle_; }

  bool in_target(const State& s, Direction dir) const {
    const PoseBox& box = regions_.box(dir);
    const State& ref = dir == Direction::kForward ? goal_ : start_;
    return box.contains(s[0], s[1], s[2]) && std::hypot(s[3] - ref[3], s[4] - ref[4]) <= regions_.speed_mps(dir);
  }

  State sample_goal(std::mt19937_64& rng) const {
    State g = goal_;
    regions_.goal.sample(rng, g[0], g[1], g[2]);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double r = std::min(regions_.goal_speed_mps, 2.0 * params_.max_speed_mps) * std::sqrt(unit(rng));
    const double a = kTwoPi * unit(rng);
    g[3] = goal_[3] + r * std::cos(a);
    g[4] = goal_[4] + r * std::sin(a);
    return g;
  }

  bool is_valid(const State& s) const {
    return std::isfinite(s[2]) && limits_ok(s[3], s[4], s[5]) && checker_.is_free(s[0], s[1], s[2]);
  }

  // A lower bound of the time between two states (see the heuristic's rates).
  double cost_lower_bound(const State& a, const State& b) const {
    return std::max({std::hypot(b[0] - a[0], b[1] - a[1]) * inv_drift_speed_,
                     time_for(std::hypot(b[3] - a[3], b[4] - a[4]), inv_accel_),
                     std::abs(angle_diff(b[2], a[2])) * inv_yaw_rate_, time_for(std::abs(b[5] - a[5]), inv_yaw_accel_)});
  }

  // --- connections (connection.hpp; connect in hovercraft_connect.cpp) ---
  State steer_step(const State& s, const Steer& u, Direction dir) const {
    const double dt = dir == Direction::kForward ? u.dt_s : -u.dt_s;
    Integrator in(*this, s, std::cos(s[2]), std::sin(s[2]), Control{u.thrust_mps2, u.torque_radps2}, dt);
    in.step();
    State out = in.state();
    out[2] = wrap_angle(out[2]);
    return out;
  }
  // Within a step the pose moves only in the drift: dt times the velocities after the first kick, so
  // those follow from the poses, and the controls from them.
  std::optional<Steer> infer_steer(const State& a, const State& b, double dt_s) const {
    if (!(dt_s > 0)) return std::nullopt;
    const double damp = std::exp(-0.5 * dt_s * params_.linear_damping_per_s);
    const double damp_w = std::exp(-0.5 * dt_s * params_.angular_damping_per_s);
    const double w_mid = angle_diff(b[2], a[2]) / dt_s;
    const double vx_mid = (b[0] - a[0]) / dt_s, vy_mid = (b[1] - a[1]) / dt_s;
    const double c = std::cos(a[2]), sn = std::sin(a[2]);
    const double thrust = ((vx_mid - damp * a[3]) * c + (vy_mid - damp * a[4]) * sn) * 2.0 / dt_s;
    return Steer{thrust, (w_mid - damp_w * a[5]) * 2.0 / dt_s, dt_s};
  }
  double steer_duration_s(const Steer& u) const { return u.dt_s; }
  bool steer_feasible(const State& a, const Steer& u, const State& b) const;
  double connection_cost(const std::vector<State>& /*states*/, const std::vector<Steer>& steers) const {
    double t = 0;
    for (const Steer& u : steers) t += u.dt_s;
    return t;
  }
  std::optional<Connection<State, Steer>> connect(const State& u, const State& v, Direction dir, double max_cost) const;
  double edge_step_duration_s(int /*control*/) const { return params_.dt_s; }
  bool straight_line_free(const State& a, const State& b) const;
  // Rest (connection.hpp): only a state at rest already (vx = vy = omega = 0). Thrust acts along the
  // heading only, so braking a sliding, turning craft is a steering problem of its own: not solved
  // here, such a state counts as one the craft cannot stop in.
  std::optional<Connection<State, Steer>> stop_motion(const State& s) const {
    if (s[3] != 0.0 || s[4] != 0.0 || s[5] != 0.0 || !is_valid(s)) return std::nullopt;
    return Connection<State, Steer>{{s}, {}, 0.0};
  }
  double bridge_duration_s(const State& a, const State& b) const { return cost_lower_bound(a, b); }

  const State& start() const { return start_; }
  const State& goal() const { return goal_; }
  // The level-0 cell: params().level0_cell with entries <= 0 past the heading derived: vx and vy
  // 2 * max_speed_mps, omega 2 * max_yaw_rate_radps (one cell spans the whole range; 10 m/s and
  // 3 rad/s for the defaults).
  std::array<double, 6> level0_cell() const { return level0_cell_; }
  // The near-meet radius a plan uses when its options give none (planner.cpp): kDefaultLcr with vx
  // and vy in proportion to the top speed (2.5 m/s at the default 5 m/s) and omega in proportion to
  // the largest yaw rate (pi/2 rad/s at the default 1.5 rad/s).
  std::array<double, 6> default_lcr() const { return default_lcr_; }

  // The largest |value| of each dimension past x and y (those are bounded by the map; 0 here).
  State abs_limits() const {
    return {0.0, 0.0, kPi, params_.max_speed_mps, params_.max_speed_mps, params_.max_yaw_rate_radps};
  }
  const HovercraftParams& params() const { return params_; }
  double thrust(int control) const { return controls_[control].thrust; }
  double torque(int control) const { return controls_[control].torque; }
  const FastCollisionChecker& checker() const { return checker_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Control {
    double thrust;  // m/s^2
    double torque;  // rad/s^2
  };

  // The one integrator of every motion (propagate, edge_samples, steer_step and the shooting
  // residual of hovercraft_connect.cpp): the splitting scheme with signed dt (negative for
  // Backward), heading carried as (cos, sin).
  struct Integrator {
    double x, y, th, vx, vy, w, c, s;
    double dt, half_thrust, half_torque, damp, damp_w;

    // (cos_th, sin_th): cosine and sine of st[2].
    Integrator(const Hovercraft& m, const State& st, double cos_th, double sin_th, const Control& u, Direction dir)
        : x(st[0]), y(st[1]), th(st[2]), vx(st[3]), vy(st[4]), w(st[5]), c(cos_th), s(sin_th) {
      const int d = static_cast<int>(dir);
      dt = m.dt_[d];
      half_thrust = 0.5 * dt * u.thrust;
      half_torque = 0.5 * dt * u.torque;
      damp = m.damp_[d];
      damp_w = m.damp_w_[d];
    }
    // A step of any signed duration (connections).
    Integrator(const Hovercraft& m, const State& st, double cos_th, double sin_th, const Control& u, double signed_dt)
        : x(st[0]), y(st[1]), th(st[2]), vx(st[3]), vy(st[4]), w(st[5]), c(cos_th), s(sin_th), dt(signed_dt) {
      half_thrust = 0.5 * dt * u.thrust;
      half_torque = 0.5 * dt * u.torque;
      damp = std::exp(-0.5 * dt * m.params_.linear_damping_per_s);
      damp_w = std::exp(-0.5 * dt * m.params_.angular_damping_per_s);
    }
    void step() {
      vx *= damp;
      vy *= damp;
      w *= damp_w;
      vx += half_thrust * c;
      vy += half_thrust * s;
      w += half_torque;
      x += dt * vx;
      y += dt * vy;
      const double dth = dt * w;
      double rs, rc;
      sincos_small(dth, rs, rc);
      rotate(c, s, rc, rs);
      th += dth;
      vx += half_thrust * c;
      vy += half_thrust * s;
      w += half_torque;
      vx *= damp;
      vy *= damp;
      w *= damp_w;
    }
    State state() const { return {x, y, wrap_near(th), vx, vy, w}; }
  };

  bool limits_ok(double vx, double vy, double w) const {
    return vx * vx + vy * vy <= max_speed2_ && std::abs(w) <= params_.max_yaw_rate_radps;
  }
  static double time_for(double excess, double inv_rate) { return excess > 0 ? excess * inv_rate : 0.0; }

  uint64_t serial_ = next_model_serial();  // identifies this model's per-thread memos (start_memo.hpp)
  FastCollisionChecker checker_;
  State start_, goal_;
  HovercraftParams params_;
  std::array<double, 6> level0_cell_{}, default_lcr_{};  // derived from params_ (level0_cell(), default_lcr())
  std::vector<Control> controls_;
  double edge_time_s_ = 0, max_speed2_ = 0, circumscribed_m_ = 0, undamp_half_ = 1;
  double dt_[2] = {0, 0}, damp_[2] = {1, 1}, damp_w_[2] = {1, 1};  // signed step and damping factors per direction
  double inv_drift_speed_ = 0, inv_accel_ = 0, inv_yaw_rate_ = 0, inv_yaw_accel_ = 0;
  TargetRegions regions_;
  ObstacleBound obstacle_;
};

static_assert(ConnectingModel<Hovercraft>);

}  // namespace bigha
