#pragma once
// KinematicCar: a car-like robot driving constant-curvature arcs (R3: x, y in metres, theta in
// radians, map frame; x += cos(theta) ds, y += sin(theta) ds, theta += curvature ds).
//
// Controls: every steering angle x every speed (default 5 x 2 = 10): control = steer_index * speeds
// + speed_index. Curvature tan(steer) / wheelbase. One edge is steps_per_edge steps of dt, each an
// exact arc (planar_step.hpp), so Backward (the same control with time reversed, giving the
// predecessor) is the exact inverse of Forward up to rounding. The footprint is checked along every
// step by the motion rule (edge_collision.hpp: the hull of the step's two footprints grown by the
// arc's bend; the map bounds first); the edge's own start state is not re-checked (it is a vertex, so
// it is valid). Runs of steps far from obstacles are certified by the clearance field with one look-up.
//
// Cost: path length |v| dt steps, times reverse_penalty for edges driven backwards (>= 1, so the
// Reeds-Shepp length stays a lower bound).
//
// Goal region (GoalRegionForm::kBox, the default): the PoseBox of the tolerance around the goal
// (|along| <= along_track_m, |cross| <= cross_track_m, |heading error| <= heading_rad); Backward
// target: the PoseBox of the start tolerance around the start (by default the start pose itself).
// Alternative goal (kReedsSheppBall): RS(s, goal) <= threshold.
//
// Heuristic (admissible for the region, not just the goal pose): with r the minimum turning radius
// wheelbase / tan(max |steer|) and D an upper bound of RS(g', goal) over the region's poses g'
// (reeds_shepp_box_bound, computed once at construction),
//   h(s) = max(distance from s to the region's rectangle,
//              r * (heading error beyond the band),      // |dtheta/ds| <= 1/r
//              RS(s, goal) - D)                          // triangle inequality for the RS metric
// Every term is a lower bound of the length of any path into the region, and cost >= length.
// For the RS ball: h(s) = max(0, RS(s, goal) - threshold). The Backward heuristic is the same with the
// start region and its own D.
// With PlanOptions::heuristic = kObstacle, h is the max of that and the obstacle-aware bound on the
// length through the free space eroded by the footprint's inscribed radius (obstacle_heuristic.hpp).
//
// Connection (connection.hpp): the shortest collision-free Reeds-Shepp path: the candidate words are
// tried in order of their cost (length, reverse segments times reverse_penalty) until one is free.
// Each segment is driven in integration steps of at most |v| dt at the model's fastest speed of that
// sign, with the curvatures +-1/r and 0 of the steering set's extremes and centre (r: the smaller of
// the left and right turning radii; words that need a speed sign or curvature the controls lack are
// skipped). Every step is checked by the motion rule, as edges' steps are. It ends on v up to
// rounding (< 1e-9 m).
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
#include "bigha/core/models/reeds_shepp.hpp"
#include "bigha/core/models/start_memo.hpp"
#include "bigha/core/models/target_region.hpp"
#include "bigha/core/models/vehicle_params.hpp"

namespace bigha {

class KinematicCar {
 public:
  using State = std::array<double, 3>;
  static constexpr std::size_t kDim = 3;
  static constexpr std::string_view kName = "kinematic_car";
  static constexpr std::array<bool, 3> kPeriodic = {false, false, true};
  // Registry facts (models/registry.hpp): state names and units, cost unit, the default
  // near-meet radius per dimension (the paper's base LCR, state units), footprint use.
  static constexpr std::array<std::string_view, 3> kStateNames = {"x", "y", "theta"};
  static constexpr std::array<std::string_view, 3> kStateUnits = {"m", "m", "rad"};
  static constexpr std::string_view kCostUnit = "m";
  static constexpr std::array<double, 3> kDefaultLcr = {1.0, 1.0, kPi / 2};
  static constexpr bool kUsesFootprint = true;
  static constexpr std::size_t kPlanBytesPerVertex = 160;  // memory per stored vertex (model_info.hpp)

  // One step of a connection: an arc of curvature `curvature` (1/m) and signed length ds_m (> 0
  // forwards), driven at speed_mps (> 0), so it lasts |ds_m| / speed_mps.
  struct Steer {
    double curvature;
    double ds_m;
    double speed_mps;
  };

  // Throws std::invalid_argument for parameters outside their ranges (kinematic_car.cpp).
  KinematicCar(MapSnapshotPtr map, Footprint footprint, State start, State goal, GoalTolerance tolerance,
               KinematicCarParams params = {}, StartTolerance start_tolerance = {});

  int num_controls() const { return static_cast<int>(arcs_.size()); }

  double propagate(const State& s, int control, Direction dir, State& out) const {
    const Arc& a = arcs_[control];
    const StartPose start = start_pose(serial_, checker_, s[0], s[1], s[2]);
    EdgeCollision collision(checker_, circumscribed_m_, a.step_length_m);
    collision.start_from_clearance(0, start.clearance);
    const double step_ds = (dir == Direction::kForward ? 1.0 : -1.0) * std::copysign(a.step_length_m, a.chord);
    const double bend = arc_bend_m(a.dtheta, step_ds, circumscribed_m_);
    PlanarPose before{s[0], s[1], start.c, start.s};
    auto free = [&](int i, double x, double y, double c, double sn, double /*theta*/) {
      const PlanarPose after{x, y, c, sn};
      auto pose_at = [&](double f) {  // the same arc, shorter
        PlanarPose q = before;
        arc_advance(q.x, q.y, q.c, q.s, a.curvature, f * step_ds);
        return q;
      };
      if (!collision.step_free(i, before, after, bend, pose_at)) return false;
      before = after;
      return true;
    };
    if (!drive(s, start.c, start.s, a, dir, free, out)) return kInf;
    EdgeMemo& e = edge_memo();
    e.serial = serial_;
    e.dir = dir;
    e.from = s;
    e.to = out;
    e.length_m = a.step_length_m * params_.steps_per_edge;
    return a.cost;
  }

  void edge_samples(const State& s, int control, Direction dir, std::vector<State>& samples) const {
    auto keep = [&](int /*i*/, double x, double y, double /*c*/, double /*sn*/, double theta) {
      samples.push_back({x, y, wrap_near(theta)});
      return true;
    };
    State end{};
    drive(s, std::cos(s[2]), std::sin(s[2]), arcs_[control], dir, keep, end);
  }

  double heuristic(const State& s, Direction dir) const { return std::max(own_heuristic(s, dir), obstacle_(s[0], s[1], dir)); }

  // The obstacle-aware heuristic (obstacle_bound.hpp): the region's rectangle (the RS ball: the
  // square of its threshold, as RS >= the straight distance); cost is at least the length.
  PoseBox target_area(Direction dir) const {
    if (rs_ball(dir)) return PoseBox(goal_[0], goal_[1], 0.0, region_bound_m_, region_bound_m_, kPi);
    return regions_.box(dir);
  }
  double cost_per_m() const { return 1.0; }
  void set_obstacle_heuristic(Direction dir, ObstacleHeuristicPtr h) { obstacle_.set(dir, std::move(h), cost_per_m()); }
  const ObstacleBound& obstacle_bound() const { return obstacle_; }

  // The model's own heuristic (PlanOptions::heuristic = kModel): the header's h(s).
  double own_heuristic(const State& s, Direction dir) const {
    const PoseBox& box = regions_.box(dir);
    const double bound = region_bound(dir);
    const double base = heuristic_base(box, s, dir);
    // Only an RS length above base + D can raise h. Usually RS is below: the edge s came from proves
    // that without an RS evaluation (rs_below_through_parent), else the RS search may stop early.
    const double floor = base + bound;
    if (rs_below_through_parent(s, dir, floor)) return base;
    if (rs_ball(dir)) return std::max(rs_from_reference(box, s, bound) - bound, 0.0);
    return std::max(base, rs_from_reference(box, s, floor) - bound);
  }

  bool in_target(const State& s, Direction dir) const {
    const PoseBox& box = regions_.box(dir);
    if (rs_ball(dir)) {
      // The same evaluation as the heuristic's, so that h is exactly 0 wherever this holds.
      return rs_from_reference(box, s, region_bound_m_) <= region_bound_m_;
    }
    return box.contains(s[0], s[1], s[2]);
  }

  State sample_goal(std::mt19937_64& rng) const {
    State g;
    if (params_.goal_form == GoalRegionForm::kBox) {
      regions_.goal.sample(rng, g[0], g[1], g[2]);
      return g;
    }
    // Rejection sampling from the ball's bounding box: |dx|, |dy| <= threshold, |dtheta| <= threshold / r.
    const double t = region_bound_m_;
    const PoseBox bounds(goal_[0], goal_[1], goal_[2], t, t, std::min(kPi, t / radius_m_));
    for (int tries = 0; tries < 256; ++tries) {
      bounds.sample(rng, g[0], g[1], g[2]);
      if (in_target(g, Direction::kForward)) return g;
    }
    return goal_;
  }

  bool is_valid(const State& s) const { return std::isfinite(s[2]) && checker_.is_free(s[0], s[1], s[2]); }

  // Euclidean distance: a lower bound of any connecting path's length (and cost: penalty >= 1).
  double cost_lower_bound(const State& a, const State& b) const { return std::hypot(b[0] - a[0], b[1] - a[1]); }

  // --- connections (connection.hpp) ---
  State steer_step(const State& s, const Steer& u, Direction dir) const {
    const Arc a = make_arc(u.curvature, dir == Direction::kForward ? u.ds_m : -u.ds_m);
    double x = s[0], y = s[1], c = std::cos(s[2]), sn = std::sin(s[2]);
    arc_step(x, y, c, sn, a.chord, a.half_cos, a.half_sin);
    return {x, y, wrap_angle(s[2] + a.dtheta)};
  }
  std::optional<Steer> infer_steer(const State& a, const State& b, double dt_s) const {
    if (!(dt_s > 0)) return std::nullopt;
    const double dtheta = angle_diff(b[2], a[2]);
    const double mid = a[2] + 0.5 * dtheta;
    // The chord of an arc points along the mid-step heading (backwards for ds < 0).
    const double along = std::cos(mid) * (b[0] - a[0]) + std::sin(mid) * (b[1] - a[1]);
    const double ds = along / sinc_small(0.5 * dtheta);
    if (!(std::abs(ds) > 1e-12)) return std::nullopt;
    return Steer{dtheta / ds, ds, std::abs(ds) / dt_s};
  }
  double steer_duration_s(const Steer& u) const { return std::abs(u.ds_m) / u.speed_mps; }
  bool steer_feasible(const State& a, const Steer& u, const State& b) const;
  double connection_cost(const std::vector<State>& /*states*/, const std::vector<Steer>& steers) const {
    double c = 0;
    for (const Steer& u : steers) c += std::abs(u.ds_m) * (u.ds_m < 0 ? params_.reverse_penalty : 1.0);
    return c;
  }
  std::optional<Connection<State, Steer>> connect(const State& u, const State& v, Direction dir, double max_cost) const;
  double edge_step_duration_s(int /*control*/) const { return params_.dt_s; }
  bool straight_line_free(const State& a, const State& b) const;
  // No speed in the state: the vehicle stops wherever it is free (connection.hpp).
  std::optional<Connection<State, Steer>> stop_motion(const State& s) const {
    if (!is_valid(s)) return std::nullopt;
    return Connection<State, Steer>{{s}, {}, 0.0};
  }
  // A straight bridge at the fastest speed (paper mode only).
  double bridge_duration_s(const State& a, const State& b) const {
    return cost_lower_bound(a, b) / std::max(forward_speed_, reverse_speed_);
  }

  const State& start() const { return start_; }
  const State& goal() const { return goal_; }
  std::array<double, 3> level0_cell() const { return params_.level0_cell; }
  // The near-meet radius a plan uses when its options give none: the paper's, whatever the
  // parameters (no entry is a speed; docs/VEHICLES.md says why positions and heading stay).
  std::array<double, 3> default_lcr() const { return kDefaultLcr; }

  // The largest |value| of each dimension past x and y (those are bounded by the map; 0 here).
  State abs_limits() const { return {0.0, 0.0, kPi}; }
  const KinematicCarParams& params() const { return params_; }
  double turning_radius_m() const { return radius_m_; }
  // D of the heuristic (kBox) or the RS threshold (kReedsSheppBall), metres; D of the start region.
  double region_bound_m() const { return region_bound_m_; }
  double start_region_bound_m() const { return start_bound_m_; }
  double curvature(int control) const { return arcs_[control].curvature; }
  const FastCollisionChecker& checker() const { return checker_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // RS(box reference, s) = RS(s, reference) (the metric is symmetric), with s expressed in the
  // reference's frame through its cached cosine and sine; exact above floor_m (reeds_shepp.hpp).
  double rs_from_reference(const PoseBox& box, const State& s, double floor_m) const {
    const double dx = s[0] - box.x, dy = s[1] - box.y;
    const double x = (box.cos_theta * dx + box.sin_theta * dy) * inv_radius_;
    const double y = (-box.sin_theta * dx + box.cos_theta * dy) * inv_radius_;
    return radius_m_ * reeds_shepp_length_unit_above(x, y, box.heading_error(s[2]), floor_m * inv_radius_);
  }

  // The start region is always a box; the goal region has the form of the parameters.
  bool rs_ball(Direction dir) const { return dir == Direction::kForward && params_.goal_form == GoalRegionForm::kReedsSheppBall; }
  double region_bound(Direction dir) const { return dir == Direction::kForward ? region_bound_m_ : start_bound_m_; }

  // The heuristic without its RS term: max(distance to the rectangle, r * heading excess) for kBox,
  // 0 for the RS ball.
  double heuristic_base(const PoseBox& box, const State& s, Direction dir) const {
    if (rs_ball(dir)) return 0.0;
    return std::max(box.distance_m(s[0], s[1]), radius_m_ * box.heading_excess_rad(s[2]));
  }

  // The search asks for the heuristic of an edge's end state right after propagate() integrated the
  // edge, so the thread keeps the last edge. When s is that edge's end, RS(s, ref) <= RS(parent, ref)
  // + the edge's length (triangle inequality; the edge is an arc of curvature <= 1/r, so at least
  // as long as the RS distance between its ends). An upper bound of RS(parent, ref), computed once
  // per parent, then shows RS(s, ref) <= floor for most children, where h is the base for sure.
  // rs_margin_m_ covers rounding (the bound must hold for the RS evaluation it replaces too).
  struct EdgeMemo {
    uint64_t serial = 0;  // 0: empty
    Direction dir = Direction::kForward;
    State from{}, to{};
    double length_m = 0;
  };
  static EdgeMemo& edge_memo() {
    static thread_local EdgeMemo memo;
    return memo;
  }
  bool rs_below_through_parent(const State& s, Direction dir, double floor) const {
    const EdgeMemo& e = edge_memo();
    if (e.serial != serial_ || e.dir != dir || !same_bits(e.to, s)) return false;
    struct ParentMemo {
      uint64_t serial = 0;
      Direction dir = Direction::kForward;
      State s{};
      double rs_upper_m = 0;  // the length of some RS path from the reference to s
    };
    static thread_local ParentMemo parent;
    if (parent.serial != serial_ || parent.dir != dir || !same_bits(parent.s, e.from)) {
      const PoseBox& box = regions_.box(dir);
      // A child's base is at least the parent's minus one edge (both terms are 1-Lipschitz along an
      // edge), so a bound below this floor serves every child; above it the RS search is exact.
      const double parent_floor = heuristic_base(box, e.from, dir) + region_bound(dir) - 2 * max_edge_m_ - rs_margin_m_;
      parent.rs_upper_m = rs_from_reference(box, e.from, parent_floor);
      parent.serial = serial_;
      parent.dir = dir;
      parent.s = e.from;
    }
    return parent.rs_upper_m + e.length_m <= floor - rs_margin_m_;
  }

  struct Arc {
    double curvature = 0;  // 1/m
    double dtheta = 0;     // heading change per step (Forward), radians
    double chord = 0;      // signed chord per step (Forward), metres
    double half_cos = 1, half_sin = 0;  // of dtheta / 2
    double cost = 0;
    double step_length_m = 0;  // arc length of one integration step
  };
  // One exact arc step of curvature k (1/m) and signed length ds (m), as edges and connections drive it.
  static Arc make_arc(double k, double ds) {
    Arc a;
    a.curvature = k;
    const double half = 0.5 * k * ds;
    a.dtheta = 2.0 * half;
    a.chord = ds * sinc_small(half);
    sincos_small(half, a.half_sin, a.half_cos);
    a.step_length_m = std::abs(ds);
    return a;
  }

  // The one integration loop of an edge (propagate, edge_samples): steps_per_edge steps of arc a
  // (Backward: the same steps with time reversed) from s, whose heading has cosine and sine (c, sn).
  // After step i (1-based) visit(i, x, y, c, sn, theta) runs (theta unwrapped); false stops the
  // edge, and drive returns false. Otherwise end is the edge's last state.
  template <class Visit>
  bool drive(const State& s, double c, double sn, const Arc& a, Direction dir, Visit&& visit, State& end) const {
    const double sign = dir == Direction::kForward ? 1.0 : -1.0;
    const double chord = sign * a.chord, hs = sign * a.half_sin, dth = sign * a.dtheta;
    double x = s[0], y = s[1];
    for (int i = 1; i <= params_.steps_per_edge; ++i) {
      arc_step(x, y, c, sn, chord, a.half_cos, hs);
      if (!visit(i, x, y, c, sn, s[2] + i * dth)) return false;
    }
    end = {x, y, wrap_near(s[2] + params_.steps_per_edge * dth)};
    return true;
  }
  uint64_t serial_ = next_model_serial();  // identifies this model's per-thread memos (start_memo.hpp)
  FastCollisionChecker checker_;
  State start_, goal_;
  KinematicCarParams params_;
  std::vector<Arc> arcs_;
  double radius_m_ = 0, inv_radius_ = 0, circumscribed_m_ = 0;
  double max_edge_m_ = 0;    // the longest edge (arc length), metres
  double rs_margin_m_ = 0;   // slack of the RS bound through the parent, metres
  double region_bound_m_ = 0, start_bound_m_ = 0;
  double min_curvature_ = kInf, max_curvature_ = -kInf;  // of the steering set, 1/m (connections stay inside)
  double forward_speed_ = 0, reverse_speed_ = 0;   // fastest |v| of each sign, m/s (0: none)
  double connect_radius_m_ = 0;                    // turning radius of connections; 0: no connections
  TargetRegions regions_;
  ObstacleBound obstacle_;
};

static_assert(ConnectingModel<KinematicCar>);

}  // namespace bigha
