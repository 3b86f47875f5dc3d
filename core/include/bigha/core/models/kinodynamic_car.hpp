#pragma once
// KinodynamicCar: a car with speed as state, on traversability + elevation (R4: x, y in metres,
// theta in radians, v in m/s signed along the heading; map frame as every model). A map without an
// elevation layer is flat.
//
// Controls: every steering angle x every acceleration (default 5 x 3 = 15): control =
// steer_index * accelerations + accel_index. One edge is steps_per_edge steps of dt. A step is
//   v' = v + a dt,  ds = (v + v') / 2 * dt,  an exact arc of curvature tan(steer) / wheelbase over ds,
// which is time-reversible: Backward recovers v = v' - a dt, the same ds, and drives the arc back, the
// exact inverse up to rounding.
//
// Feasibility, evaluated at EVERY state of the edge including both ends (s_0 .. s_n) with the edge's
// control, so that Forward from s_0 and Backward from s_n evaluate the same checks on the same states
// and agree whatever s_0 and s_n are:
//   - footprint free (FastCollisionChecker, map bounds first; traversability 0 = obstacle), with runs
//     of states far from obstacles certified by the clearance field (edge_collision.hpp; the same
//     answer as checking each state);
//   - |v| < max_speed_mps;
//   - attitude from the footprint corners' elevations (GridMap::elevation_at; a polygon footprint's
//     corners: +-length_m / 2, +-width_m / 2 about the state, its bounding box's extents): pitch from the front
//     and rear edge midpoints, roll from the left and right ones; |pitch| <= max_pitch and
//     |roll| <= max_roll;
//   - vertical load a_z = g cos(pitch) cos(roll) + a_v with a_v = v^2 * kz, where kz is the curvature
//     of the elevation profile along the heading, z'' / (1 + z'^2)^(3/2), with z'' the second
//     difference of the rear, centre and front elevations over half the footprint length (a crest
//     unloads the car, a dip loads it);  |a_z - g| < max_vertical_accel_dev_mps2;
//   - rollover index |a_y / a_z| < max_rollover_index with lateral acceleration a_y = v^2 * curvature
//     (a_z <= 0, i.e. airborne, is infeasible).
//
// Cost: time, dt * steps per edge (0.5 s), plus reversal_penalty_s (1 s) when the speed changes sign
// within the edge (some state's v < -1e-9 and another's > 1e-9; the same set of states in both
// directions).
//
// Goal region: the PoseBox of the tolerance around the goal plus |v - v_goal| <= tolerance.speed_mps;
// Backward target: the same with the start tolerance around the start (by default the start state
// itself). Heuristic (time, admissible, consistent): the largest of
//   distance to the region's rectangle / max_speed,  speed error beyond the band / max |accel|,
//   heading error beyond the band / (max_speed * max curvature)   (the largest yaw rate).
// With PlanOptions::heuristic = kObstacle also the obstacle-aware distance (obstacle_heuristic.hpp)
// / max_speed.
//
// Connection (connection.hpp): local steering by shooting (shooting.hpp). The motion is n steps of
// one duration h <= dt, with curvature and acceleration constant over each of up to four blocks of
// steps, anywhere inside the control set's ranges (the hull of its steering angles and
// accelerations); h and the block controls are solved for so that the motion ends on v. A solve
// that does not get within 1e-9 (m, rad, m/s) of v in every dimension fails: far below the single
// precision to which the search stores v itself (about 4e-6 m at 50 m), so the join that replays
// v's Backward branch from the motion's end follows the branch the search checked. The result is
// checked like an edge (every state: speed, footprint, attitude, load and rollover with the
// curvatures of the steps on either side), and the footprint along every step by the edges' own
// step check (the motion rule).
// Cost as for edges: time, plus reversal_penalty_s if the speed changes sign along the motion.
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

class KinodynamicCar {
 public:
  using State = std::array<double, 4>;
  static constexpr std::size_t kDim = 4;
  static constexpr std::string_view kName = "kinodynamic_car";
  static constexpr std::array<bool, 4> kPeriodic = {false, false, true, false};
  // Registry facts (models/registry.hpp): state names and units, cost unit, the default
  // near-meet radius per dimension (the paper's base LCR, state units, for the default parameters:
  // default_lcr() derives it for the model's own), footprint use.
  static constexpr std::array<std::string_view, 4> kStateNames = {"x", "y", "theta", "v"};
  static constexpr std::array<std::string_view, 4> kStateUnits = {"m", "m", "rad", "m/s"};
  static constexpr std::string_view kCostUnit = "s";
  static constexpr std::array<double, 4> kDefaultLcr = {1.0, 1.0, kPi / 2, 2.5};
  static constexpr bool kUsesFootprint = true;
  static constexpr std::size_t kPlanBytesPerVertex = 208;  // memory per stored vertex (model_info.hpp)
  // Sampled test problems (bench/problem_sampler.hpp) drive forward at 2..5 m/s (state index 3).
  static constexpr std::size_t kSampledSpeedIndex = 3;
  static constexpr std::array<double, 2> kSampledSpeedMps = {2.0, 5.0};

  // One step of a connection: curvature (1/m) and acceleration (m/s^2) held for dt_s seconds.
  struct Steer {
    double curvature;
    double accel_mps2;
    double dt_s;
  };

  // Throws std::invalid_argument for parameters outside their ranges (kinodynamic_car.cpp).
  KinodynamicCar(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
                 KinodynamicCarParams params = {}, StartTolerance start_tolerance = {});

  int num_controls() const { return static_cast<int>(controls_.size()); }

  double propagate(const State& s, int control, Direction dir, State& out) const {
    const Control& u = controls_[control];
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    const double dv = sign * u.accel * params_.dt_s;  // signed change of v per integration step
    // The checks of s_0 but the rollover limit are the same for every control: memoised.
    const StartChecks start = start_checks(s);
    if (!start.free || !rollover_ok(s[3], u.curvature, start.a_z)) return kInf;
    Integrator in{s[0], s[1], s[2], s[3], start.c, start.s};
    // v is linear in time, so no step is longer than dt times the larger end speed.
    const double step_reach = params_.dt_s * std::max(std::abs(s[3]), std::abs(s[3] + params_.steps_per_edge * dv));
    EdgeCollision collision(checker_, circumscribed_m_, step_reach);
    collision.start_from_clearance(0, start.clearance);
    double vmin = s[3], vmax = s[3];
    // v is linear along the edge, so at most one step changes its sign: step `turn` (-1: none).
    const double zero_at = dv != 0 ? -s[3] / dv : -1.0;  // in steps
    const int turn = zero_at > 0 && zero_at < params_.steps_per_edge ? static_cast<int>(zero_at) : -1;
    // Steps in chunks: integrate and check speed and footprint, then the terrain (the costliest
    // check, skipped when the edge collides; its states' look-ups overlap better back to back). All
    // checks are pure, so the edge passes exactly when every state passes every check (and the pose
    // where v = 0, if any, the footprint check), as it would in order.
    struct Sample {
      double x, y, c, s, v;
    };
    constexpr int kChunk = 16;
    Sample chunk[kChunk];
    for (int i = 0; i < params_.steps_per_edge;) {
      int n = 0;
      for (; n < kChunk && i < params_.steps_per_edge; ++n, ++i) {
        const Integrator before = in;
        in.step(u.curvature, dv, sign, params_.dt_s);
        if (!speed_ok(in.v)) return kInf;
        if (!step_free(before, in, u.curvature, dv, sign, params_.dt_s, i == turn, collision, i + 1)) return kInf;
        vmin = std::min(vmin, in.v);
        vmax = std::max(vmax, in.v);
        chunk[n] = {in.x, in.y, in.c, in.s, in.v};
      }
      for (int j = 0; j < n; ++j) {
        const Sample& p = chunk[j];
        if (!dynamics_ok(p.x, p.y, p.c, p.s, p.v, u.curvature)) return kInf;
      }
    }
    out = in.state();
    return edge_cost(vmin, vmax);
  }

  void edge_samples(const State& s, int control, Direction dir, std::vector<State>& samples) const {
    const Control& u = controls_[control];
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    const double dv = sign * u.accel * params_.dt_s;
    Integrator in{s[0], s[1], s[2], s[3], std::cos(s[2]), std::sin(s[2])};
    for (int i = 0; i < params_.steps_per_edge; ++i) {
      in.step(u.curvature, dv, sign, params_.dt_s);
      samples.push_back(in.state());
    }
  }

  double heuristic(const State& s, Direction dir) const {
    const PoseBox& box = regions_.box(dir);
    const double v_ref = dir == Direction::kForward ? goal_[3] : start_[3];
    const double t_pos = box.distance_m(s[0], s[1]) * inv_max_speed_;
    const double t_speed = time_for(std::abs(s[3] - v_ref) - regions_.speed_mps(dir), inv_max_accel_);
    const double t_turn = time_for(box.heading_excess_rad(s[2]), inv_max_yaw_rate_);
    return std::max({t_pos, t_speed, t_turn, obstacle_(s[0], s[1], dir)});
  }

  // The obstacle-aware heuristic (obstacle_bound.hpp): the region's rectangle; time per metre at
  // the top speed (|v| < max_speed_mps at every state).
  PoseBox target_area(Direction dir) const { return regions_.box(dir); }
  double cost_per_m() const { return inv_max_speed_; }
  void set_obstacle_heuristic(Direction dir, ObstacleHeuristicPtr h) { obstacle_.set(dir, std::move(h), cost_per_m()); }
  const ObstacleBound& obstacle_bound() const { return obstacle_; }

  bool in_target(const State& s, Direction dir) const {
    const PoseBox& box = regions_.box(dir);
    const double v_ref = dir == Direction::kForward ? goal_[3] : start_[3];
    return box.contains(s[0], s[1], s[2]) && std::abs(s[3] - v_ref) <= regions_.speed_mps(dir);
  }

  State sample_goal(std::mt19937_64& rng) const {
    State g;
    regions_.goal.sample(rng, g[0], g[1], g[2]);
    const double lo = std::max(goal_[3] - regions_.goal_speed_mps, -params_.max_speed_mps);
    const double hi = std::min(goal_[3] + regions_.goal_speed_mps, params_.max_speed_mps);
    g[3] = lo < hi ? std::uniform_real_distribution<double>(lo, hi)(rng) : goal_[3];
    return g;
  }

  // Inside the map, free, within the speed limit and on terrain the car can stand on (attitude and
  // load limits at rest-like curvature 0).
  bool is_valid(const State& s) const {
    if (!std::isfinite(s[2])) return false;
    return state_ok(s[0], s[1], s[2], std::cos(s[2]), std::sin(s[2]), s[3], 0.0);
  }

  // A lower bound of the time between two states: distance at top speed, speed change at the largest
  // acceleration, heading change at the largest yaw rate.
  double cost_lower_bound(const State& a, const State& b) const {
    const double t_pos = std::hypot(b[0] - a[0], b[1] - a[1]) * inv_max_speed_;
    const double t_speed = time_for(std::abs(b[3] - a[3]), inv_max_accel_);
    const double t_turn = time_for(std::abs(angle_diff(b[2], a[2])), inv_max_yaw_rate_);
    return std::max({t_pos, t_speed, t_turn});
  }

  // --- connections (connection.hpp; connect in kinodynamic_car_connect.cpp) ---
  State steer_step(const State& s, const Steer& u, Direction dir) const {
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    Integrator in{s[0], s[1], s[2], s[3], std::cos(s[2]), std::sin(s[2])};
    in.step(u.curvature, sign * u.accel_mps2 * u.dt_s, sign, u.dt_s);
    return {in.x, in.y, wrap_angle(in.th), in.v};
  }
  std::optional<Steer> infer_steer(const State& a, const State& b, double dt_s) const {
    if (!(dt_s > 0)) return std::nullopt;
    const double ds = 0.5 * (a[3] + b[3]) * dt_s;
    const double dtheta = angle_diff(b[2], a[2]);
    return Steer{std::abs(ds) > 1e-12 ? dtheta / ds : 0.0, (b[3] - a[3]) / dt_s, dt_s};
  }
  double steer_duration_s(const Steer& u) const { return u.dt_s; }
  bool steer_feasible(const State& a, const Steer& u, const State& b) const;
  double connection_cost(const std::vector<State>& states, const std::vector<Steer>& steers) const {
    double t = 0, vmin = states.empty() ? 0.0 : states.front()[3], vmax = vmin;
    for (const Steer& u : steers) t += u.dt_s;
    for (const State& s : states) {
      vmin = std::min(vmin, s[3]);
      vmax = std::max(vmax, s[3]);
    }
    return t + (vmin < -kSpeedSignEps && vmax > kSpeedSignEps ? params_.reversal_penalty_s : 0.0);
  }
  std::optional<Connection<State, Steer>> connect(const State& u, const State& v, Direction dir, double max_cost) const;
  double edge_step_duration_s(int /*control*/) const { return params_.dt_s; }
  bool straight_line_free(const State& a, const State& b) const;
  // Braking to rest (connection.hpp): straight ahead (the curvature nearest 0 the controls allow) at
  // the hardest deceleration of the control set, steps of dt, the last one shortened to end at v = 0.
  std::optional<Connection<State, Steer>> stop_motion(const State& s) const;
  double bridge_duration_s(const State& a, const State& b) const { return cost_lower_bound(a, b); }

  const State& start() const { return start_; }
  const State& goal() const { return goal_; }
  // The level-0 cell: params().level0_cell with a speed entry <= 0 derived as max_speed_mps (so a
  // level-0 cell spans half the speed range, 10 m/s for the default top speed, as in the paper).
  std::array<double, 4> level0_cell() const { return level0_cell_; }
  // The near-meet radius a plan uses when its options give none (planner.cpp): kDefaultLcr with the
  // speed entry in proportion to the top speed, 2.5 m/s at the default 10 m/s (a quarter of it).
  std::array<double, 4> default_lcr() const { return default_lcr_; }

  // The largest |value| of each dimension past x and y (those are bounded by the map; 0 here).
  State abs_limits() const { return {0.0, 0.0, kPi, params_.max_speed_mps}; }
  const KinodynamicCarParams& params() const { return params_; }
  double curvature(int control) const { return controls_[control].curvature; }
  double acceleration(int control) const { return controls_[control].accel; }
  const FastCollisionChecker& checker() const { return checker_; }

  // The per-state checks, exposed for tests and diagnostics: pose (x, y, theta) with heading
  // cosine/sine (c, s), speed v, path curvature k (1/m).
  bool state_ok(double x, double y, double theta, double c, double s, double v, double k) const {
    return speed_ok(v) && checker_.is_free(x, y, theta) && dynamics_ok(x, y, c, s, v, k);
  }
  bool speed_ok(double v) const { return std::abs(v) < params_.max_speed_mps; }
  // Attitude, vertical load and rollover (everything but the footprint and the speed limit).
  bool dynamics_ok(double x, double y, double c, double s, double v, double k) const {
    return rollover_ok(v, k, vertical_load(x, y, c, s, v));
  }
  // The vertical load a_z where the attitude and vertical-load limits hold, else NaN.
  double vertical_load(double x, double y, double c, double s, double v) const {
    const double g = params_.gravity_mps2;
    if (!elevation_) return g;
    // Corners: front/rear (+/- hl along the heading) x left/right (+/- hw across it).
    const double fx = c * half_length_, fy = s * half_length_, lx = -s * half_width_, ly = c * half_width_;
    const double x_fl = x + fx + lx, y_fl = y + fy + ly, x_fr = x + fx - lx, y_fr = y + fy - ly;
    const double x_rl = x - fx + lx, y_rl = y - fy + ly, x_rr = x - fx - lx, y_rr = y - fy - ly;
    // Grid coordinates of the centre (elevation samples at integers). Far enough from the border,
    // all five points take elevation_at's unclamped branch: then the per-point tests are skipped.
    const double gx = (x - origin_x_) * inv_res_ - 0.5, gy = (y - origin_y_) * inv_res_ - 0.5;
    const bool interior = gx >= interior_lo_ && gy >= interior_lo_ && gx < interior_hi_x_ && gy < interior_hi_y_;
    double z_fl, z_fr, z_rl, z_rr;
    if (interior) {
      z_fl = interior_elevation((x_fl - origin_x_) * inv_res_ - 0.5, (y_fl - origin_y_) * inv_res_ - 0.5);
      z_fr = interior_elevation((x_fr - origin_x_) * inv_res_ - 0.5, (y_fr - origin_y_) * inv_res_ - 0.5);
      z_rl = interior_elevation((x_rl - origin_x_) * inv_res_ - 0.5, (y_rl - origin_y_) * inv_res_ - 0.5);
      z_rr = interior_elevation((x_rr - origin_x_) * inv_res_ - 0.5, (y_rr - origin_y_) * inv_res_ - 0.5);
    } else {
      z_fl = elevation_at(x_fl, y_fl);
      z_fr = elevation_at(x_fr, y_fr);
      z_rl = elevation_at(x_rl, y_rl);
      z_rr = elevation_at(x_rr, y_rr);
    }
    const double z_front = 0.5 * (z_fl + z_fr), z_rear = 0.5 * (z_rl + z_rr);
    const double slope_long = (z_front - z_rear) * inv_length_;                   // tan(pitch)
    const double slope_lat = 0.5 * ((z_fl + z_rl) - (z_fr + z_rr)) * inv_width_;  // tan(roll)
    if (!(std::abs(slope_long) <= tan_max_pitch_) || !(std::abs(slope_lat) <= tan_max_roll_)) return kNaN;
    const double z_centre = interior ? interior_elevation(gx, gy) : elevation_at(x, y);
    const double z_dd = (z_front - 2.0 * z_centre + z_rear) * inv_half_length2_;
    const double q = 1.0 + slope_long * slope_long;
    const double profile_curvature = z_dd / (q * std::sqrt(q));
    // cos(atan(t)) = 1 / sqrt(1 + t^2).
    const double cos_pitch_cos_roll = 1.0 / std::sqrt(q * (1.0 + slope_lat * slope_lat));
    const double a_z = g * cos_pitch_cos_roll + v * v * profile_curvature;
    if (!(std::abs(a_z - g) < params_.max_vertical_accel_dev_mps2)) return kNaN;
    return a_z;
  }
  // Rollover with lateral acceleration a_y = v^2 k under vertical load a_z (false for a_z NaN or <= 0).
  bool rollover_ok(double v, double k, double a_z) const {
    if (!(a_z > 0)) return false;
    const double a_y = v * v * k;
    return std::abs(a_y) < params_.max_rollover_index * a_z;
  }

  // GridMap::elevation_at, inlined for the hot path (bilinear between cell centres, clamped at the
  // border).
  // Forced inline: called five times per state, and a call costs as much as the interpolation.
  [[gnu::always_inline]] double elevation_at(double x_m, double y_m) const {
    double fx = (x_m - origin_x_) * inv_res_ - 0.5;
    double fy = (y_m - origin_y_) * inv_res_ - 0.5;
    if (fx >= 0 && fy >= 0 && fx < max_col_ && fy < max_row_) return interior_elevation(fx, fy);  // the hot case
    fx = std::clamp(fx, 0.0, max_col_);
    fy = std::clamp(fy, 0.0, max_row_);
    const int c0 = static_cast<int>(fx), r0 = static_cast<int>(fy);
    const int c1 = std::min(c0 + 1, width_ - 1), r1 = std::min(r0 + 1, height_ - 1);
    return bilinear(fx - c0, fy - r0, elevation_ + static_cast<std::size_t>(r0) * width_,
                    elevation_ + static_cast<std::size_t>(r1) * width_, c0, c1);
  }

 private:
  // The elevation at grid coordinates (fx, fy) in [0, max_col) x [0, max_row) (no clamping needed).
  [[gnu::always_inline]] double interior_elevation(double fx, double fy) const {
    const int c0 = static_cast<int>(fx), r0 = static_cast<int>(fy);
    const float* row0 = elevation_ + static_cast<std::size_t>(r0) * width_;
    return bilinear(fx - c0, fy - r0, row0, row0 + width_, c0, c0 + 1);
  }
  [[gnu::always_inline]] static double bilinear(double tx, double ty, const float* row0, const float* row1, int c0,
                                                int c1) {
    const double top = row0[c0] + tx * (row0[c1] - row0[c0]);
    const double bottom = row1[c0] + tx * (row1[c1] - row1[c0]);
    return top + ty * (bottom - top);
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr double kSpeedSignEps = 1e-9;

  // Of an edge's first state s_0: heading cosine and sine, clearance, whether the speed and footprint
  // checks pass, and the vertical load (NaN where the attitude or load limits fail).
  struct StartChecks {
    double c, s, clearance, a_z;
    bool free;
  };
  StartChecks start_checks(const State& st) const {
    struct Memo {
      uint64_t serial = 0;  // 0: empty
      State key{};
      StartChecks checks{};
    };
    static thread_local Memo memo;
    if (memo.serial != serial_ || !same_bits(memo.key, st)) {
      StartChecks& k = memo.checks;
      k.c = std::cos(st[2]);
      k.s = std::sin(st[2]);
      k.clearance = checker_.map().clearance.clearance_m(st[0], st[1]);
      k.free = speed_ok(st[3]) && checker_.is_free_with_clearance(st[0], st[1], k.c, k.s, k.clearance);
      k.a_z = k.free ? vertical_load(st[0], st[1], k.c, k.s, st[3]) : kNaN;
      memo.serial = serial_;
      memo.key = st;
    }
    return memo.checks;
  }
  struct Control {
    double curvature;  // 1/m
    double accel;      // m/s^2
  };

  // The one integration step of every motion: edges (propagate, edge_samples), connection steps
  // (steer_step) and the shooting residual (kinodynamic_car_connect.cpp). With the signed speed
  // change dv and sign -1 for Backward: v' = v + dv, ds = sign (v + v') / 2 h, an exact arc of
  // curvature k over ds (planar_step.hpp). Heading both unwrapped (th) and as (c, s).
  struct Integrator {
    double x, y, th, v, c, s;

    void step(double k, double dv, double sign, double h) {
      const double v_next = v + dv;
      // Forward: ds from (v, v_next); Backward: the same pair in the other order, negated.
      const double ds = sign * 0.5 * (v + v_next) * h;
      const double half = 0.5 * k * ds;
      double hs, hc;
      sincos_small(half, hs, hc);
      arc_step(x, y, c, s, ds * sinc_small(half), hc, hs);
      th += 2.0 * half;
      v = v_next;
    }
    State state() const { return {x, y, wrap_near(th), v}; }
  };

  // The footprint along one step(k, dv, sign, h) from `before` to `after` (state `index`). The step
  // is an exact arc whatever the speed does, so its motion is the arc's geometry (arc_bend_m). Where
  // the speed changes sign inside it (`turns`), the car rolls on to v = 0, farther along the arc than
  // both states, and comes back: the two legs are checked, which cover the net arc too.
  bool step_free(const Integrator& before, const Integrator& after, double k, double dv, double sign, double h,
                 bool turns, EdgeCollision& collision, int index) const {
    auto leg = [&](const Integrator& from, double ds) {
      return [&from, k, ds](double f) {
        PlanarPose q{from.x, from.y, from.c, from.s};
        arc_advance(q.x, q.y, q.c, q.s, k, f * ds);
        return q;
      };
    };
    const PlanarPose b{after.x, after.y, after.c, after.s};
    const double ds = sign * 0.5 * (before.v + after.v) * h;  // the net arc (Integrator::step)
    if (turns && before.v * after.v < 0) {
      const double h_in = h * before.v / -dv;  // time to v = 0
      Integrator rest = before;
      rest.step(k, -before.v, sign, h_in);
      const double ds_in = sign * 0.5 * before.v * h_in, ds_back = ds - ds_in;
      const PlanarPose a{before.x, before.y, before.c, before.s}, r{rest.x, rest.y, rest.c, rest.s};
      return collision.leg_free(index, a, r, arc_bend_m(k * ds_in, ds_in, circumscribed_m_), leg(before, ds_in)) &&
             collision.step_free(index, r, b, arc_bend_m(k * ds_back, ds_back, circumscribed_m_), leg(rest, ds_back));
    }
    const PlanarPose a{before.x, before.y, before.c, before.s};
    return collision.step_free(index, a, b, arc_bend_m(k * ds, ds, circumscribed_m_), leg(before, ds));
  }

  // Time to cover `excess` at rate 1 / inv_rate; 0 when nothing is left (also for an infinite inverse
  // rate, i.e. a quantity the controls cannot change).
  static double time_for(double excess, double inv_rate) { return excess > 0 ? excess * inv_rate : 0.0; }

  double edge_cost(double vmin, double vmax) const {
    const bool reverses = vmin < -kSpeedSignEps && vmax > kSpeedSignEps;
    return edge_time_s_ + (reverses ? params_.reversal_penalty_s : 0.0);
  }

  uint64_t serial_ = next_model_serial();  // identifies this model's per-thread memos (start_memo.hpp)
  FastCollisionChecker checker_;
  State start_, goal_;
  KinodynamicCarParams params_;
  std::array<double, 4> level0_cell_{}, default_lcr_{};  // derived from params_ (level0_cell(), default_lcr())
  std::vector<Control> controls_;
  double min_curvature_ = kInf, max_curvature_ = -kInf;  // ranges of the control set (connections stay inside)
  double min_accel_ = kInf, max_accel_ = -kInf;
  double edge_time_s_ = 0, inv_max_speed_ = 0, inv_max_accel_ = 0, inv_max_yaw_rate_ = 0;
  double tan_max_roll_ = 0, tan_max_pitch_ = 0, circumscribed_m_ = 0;
  double inv_length_ = 0, inv_width_ = 0, inv_half_length2_ = 0;  // of the footprint, 1/m and 1/m^2
  const float* elevation_ = nullptr;  // the snapshot's elevation layer (kept alive by checker_), or null
  double inv_res_ = 1, max_col_ = 0, max_row_ = 0;
  double origin_x_ = 0, origin_y_ = 0;  // of the map, metres
  int width_ = 0, height_ = 0;          // of the map, cells
  double half_length_ = 0, half_width_ = 0;  // of the footprint, metres
  double interior_lo_ = 0, interior_hi_x_ = -1, interior_hi_y_ = -1;  // grid coordinates (vertical_load)
  TargetRegions regions_;
  ObstacleBound obstacle_;
};

static_assert(ConnectingModel<KinodynamicCar>);

}  // namespace bigha
