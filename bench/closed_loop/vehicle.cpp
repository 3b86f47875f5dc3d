#include "vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bigha/core/angles.hpp"
#include "bigha/core/models/planar_step.hpp"

namespace bigha::closed_loop {
namespace {

// A model step reproduces a path segment to this (metres, radians, m/s). Vertex states are stored in
// single precision (vertex_pool.hpp), so segments that start at a vertex match to about 1e-6 only.
constexpr double kSameStateTol = 1e-4;
// Braking is checked every 10 ms (0.1 m apart at the top speed).
constexpr double kSubstepS = 0.01;

bool same_state(const CarState& a, const CarState& b) {
  return std::abs(a[0] - b[0]) < kSameStateTol && std::abs(a[1] - b[1]) < kSameStateTol &&
         std::abs(angle_diff(a[2], b[2])) < kSameStateTol && std::abs(a[3] - b[3]) < kSameStateTol;
}

CarState lerp(const CarState& a, const CarState& b, double f) {
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), wrap_angle(a[2] + f * angle_diff(b[2], a[2])),
          a[3] + f * (b[3] - a[3])};
}

double max_abs_accel_mps2(const KinodynamicCar& car) {
  double a = 0;
  for (int c = 0; c < car.num_controls(); ++c) a = std::max(a, std::abs(car.acceleration(c)));
  return a;
}

// The bridge (maximal run of bridge segments first..last) that segment i belongs to.
struct BridgeRun {
  std::size_t first = 0, last = 0;
  double heading_change_rad = 0, speed_change_mps = 0;
  bool drivable = true;
};

BridgeRun bridge_run(const KinodynamicCar& car, const Trajectory& t, std::size_t i) {
  BridgeRun b;
  b.first = b.last = i;
  while (b.first > 1 && t.control[b.first - 1] == Trajectory::kBridge) --b.first;
  while (b.last + 1 < t.states.size() && t.control[b.last + 1] == Trajectory::kBridge) ++b.last;
  const CarState& from = t.states[b.first - 1];
  const CarState& to = t.states[b.last];
  double length = 0;
  for (std::size_t j = b.first; j <= b.last; ++j) {
    length += std::hypot(t.states[j][0] - t.states[j - 1][0], t.states[j][1] - t.states[j - 1][1]);
  }
  double max_curvature = 0;
  for (int c = 0; c < car.num_controls(); ++c) max_curvature = std::max(max_curvature, std::abs(car.curvature(c)));
  const double dt = t.times_s[b.last] - t.times_s[b.first - 1];
  b.heading_change_rad = std::abs(angle_diff(to[2], from[2]));
  b.speed_change_mps = std::abs(to[3] - from[3]);
  constexpr double kSlack = 1e-6;
  b.drivable = b.speed_change_mps <= max_abs_accel_mps2(car) * dt + kSlack &&
               b.heading_change_rad <= max_curvature * length + kSlack;
  return b;
}

}  // namespace

CarState integrate(const CarState& s, double k, double a, double tau) {
  const double v1 = s[3] + a * tau;
  const double ds = 0.5 * (s[3] + v1) * tau;
  const double half = 0.5 * k * ds;
  const double chord = ds * sinc_small(half);
  const double mid = s[2] + half;
  return {s[0] + chord * std::cos(mid), s[1] + chord * std::sin(mid), wrap_angle(s[2] + 2.0 * half), v1};
}

Trajectory classify_path(const KinodynamicCar& car, const std::vector<std::vector<double>>& path,
                         const std::vector<double>& times_s) {
  if (path.empty() || path.size() != times_s.size()) {
    throw std::invalid_argument("a plan needs one time stamp per state (" + std::to_string(path.size()) + " states, " +
                                std::to_string(times_s.size()) + " times)");
  }
  Trajectory t;
  t.states.reserve(path.size());
  t.control.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != 4) throw std::invalid_argument("a kinodynamic_car path state needs 4 numbers");
    t.states.push_back({path[i][0], path[i][1], path[i][2], path[i][3]});
    if (i > 0 && !(times_s[i] >= times_s[i - 1])) throw std::invalid_argument("plan time stamps must not decrease");
  }
  t.times_s = times_s;
  t.control.push_back(Trajectory::kBridge);  // unused: no segment ends at state 0
  t.curvature.push_back(0.0);
  t.accel.push_back(0.0);
  for (std::size_t i = 1; i < t.states.size(); ++i) {
    const double dt = times_s[i] - times_s[i - 1];
    int found = Trajectory::kBridge;
    double k = 0, a = 0;
    for (int c = 0; c < car.num_controls() && found == Trajectory::kBridge; ++c) {
      if (same_state(integrate(t.states[i - 1], car.curvature(c), car.acceleration(c), dt), t.states[i])) {
        found = c;
        k = car.curvature(c);
        a = car.acceleration(c);
      }
    }
    if (found == Trajectory::kBridge) {
      const auto u = car.infer_steer(t.states[i - 1], t.states[i], dt);
      if (u && same_state(integrate(t.states[i - 1], u->curvature, u->accel_mps2, dt), t.states[i]) &&
          car.steer_feasible(t.states[i - 1], *u, t.states[i])) {
        found = Trajectory::kConnection;
        k = u->curvature;
        a = u->accel_mps2;
      }
    }
    t.control.push_back(found);
    t.curvature.push_back(k);
    t.accel.push_back(a);
  }
  return t;
}

double first_undrivable_bridge_s(const KinodynamicCar& car, const Trajectory& t) {
  for (std::size_t i = 1; i < t.states.size(); ++i) {
    if (t.control[i] != Trajectory::kBridge) continue;
    const BridgeRun b = bridge_run(car, t, i);
    if (!b.drivable) return t.times_s[b.first - 1];
    i = b.last;
  }
  return INFINITY;
}

Vehicle::Vehicle(const KinodynamicCar& car, const CarState& start, BridgePolicy policy)
    : car_(car), policy_(policy), state_(start), max_accel_mps2_(max_abs_accel_mps2(car)) {}

void Vehicle::follow(Trajectory plan) {
  plan_ = std::move(plan);
  cursor_s_ = 0;
  next_ = 1;
  noted_ = 0;
  noted_drivable_ = true;
}

void Vehicle::drop_plan() { follow(Trajectory{}); }

Violation Vehicle::check(const CarState& s, double k, std::string& detail) const {
  if (!car_.checker().is_free(s[0], s[1], s[2])) {
    detail = "footprint";
    return Violation::kCollision;
  }
  if (!car_.speed_ok(s[3])) {
    detail = "speed";
    return Violation::kLimits;
  }
  const double a_z = car_.vertical_load(s[0], s[1], std::cos(s[2]), std::sin(s[2]), s[3]);
  if (std::isnan(a_z)) {
    detail = "roll, pitch or vertical load";
    return Violation::kLimits;
  }
  if (!car_.rollover_ok(s[3], k, a_z)) {
    detail = "rollover (curvature " + std::to_string(k) + " 1/m)";
    return Violation::kLimits;
  }
  return Violation::kNone;
}

bool Vehicle::reach(const CarState& s, double k, Where where, TickMotion& m) {
  m.distance_m += std::hypot(s[0] - state_[0], s[1] - state_[1]);
  m.passed.push_back(s);
  state_ = s;
  std::string detail;
  const Violation v = check(s, k, detail);
  if (v == Violation::kNone) return true;
  if (v == Violation::kLimits && (where == Where::kInsideStep || where == Where::kInsideBridge)) {
    ++m.limit_breaks_between_states;
    return true;
  }
  static constexpr const char* kWhere[] = {"at a plan state", "inside a model step", "inside a bridge", "while braking"};
  m.violation = v;
  m.at_violation = s;
  m.violation_detail = detail + ", " + kWhere[static_cast<int>(where)];
  return false;
}

double Vehicle::bridge_overlap_s(double t0, double t1) const {
  double total = 0;
  for (std::size_t i = 1; i < plan_.states.size(); ++i) {
    if (plan_.control[i] != Trajectory::kBridge) continue;
    total += std::max(0.0, std::min(t1, plan_.times_s[i]) - std::max(t0, plan_.times_s[i - 1]));
  }
  return total;
}

bool Vehicle::note_bridge(std::size_t i, TickMotion& m) {
  if (i <= noted_) return noted_drivable_;
  const BridgeRun b = bridge_run(car_, plan_, i);
  noted_ = b.last;
  noted_drivable_ = b.drivable;
  ++m.bridges;
  if (!b.drivable) ++m.undrivable_bridges;
  if (b.first == 1) ++m.start_bridges;
  m.max_bridge_heading_change_rad = std::max(m.max_bridge_heading_change_rad, b.heading_change_rad);
  m.max_bridge_speed_change_mps = std::max(m.max_bridge_speed_change_mps, b.speed_change_mps);
  return b.drivable;
}

bool Vehicle::brake(double dt_s, TickMotion& m) {
  if (!(dt_s > 0)) return true;
  m.braking = true;
  double left = dt_s;
  while (left > 1e-12) {
    const double tau = std::min(left, kSubstepS);
    left -= tau;
    const double v = state_[3];
    if (v == 0.0) {
      if (!reach(state_, 0.0, Where::kBraking, m)) return false;
      continue;
    }
    const double stop_s = std::abs(v) / max_accel_mps2_;
    CarState next = integrate(state_, 0.0, v > 0 ? -max_accel_mps2_ : max_accel_mps2_, std::min(tau, stop_s));
    if (stop_s <= tau) next[3] = 0.0;
    if (!reach(next, 0.0, Where::kBraking, m)) return false;
  }
  return true;
}

TickMotion Vehicle::advance(double dt_s) {
  TickMotion m;
  if (plan_.states.empty()) {
    brake(dt_s, m);
    return m;
  }
  const auto& st = plan_.states;
  const auto& ts = plan_.times_s;
  const double start = cursor_s_, target = cursor_s_ + dt_s, end = plan_.duration_s();
  auto curvature = [&](std::size_t i) { return plan_.curvature[i]; };
  double at = start;  // the plan time the vehicle has reached
  for (; next_ < st.size(); ++next_) {
    const bool bridge = plan_.control[next_] == Trajectory::kBridge;
    if (bridge && !note_bridge(next_, m) && policy_ == BridgePolicy::kDrivable) {
      // The car cannot make this jump: it leaves the plan here.
      m.bridge_time_s = bridge_overlap_s(start, at);
      drop_plan();
      brake(target - at, m);
      return m;
    }
    if (ts[next_] > target) {  // the tick ends inside this segment
      const std::size_t i = next_;
      const double tau = target - ts[i - 1], seg = ts[i] - ts[i - 1];
      const CarState s = bridge ? lerp(st[i - 1], st[i], seg > 0 ? tau / seg : 1.0)
                                : integrate(st[i - 1], plan_.curvature[i], plan_.accel[i], tau);
      m.bridge_time_s = bridge_overlap_s(start, target);
      if (reach(s, curvature(i), bridge ? Where::kInsideBridge : Where::kInsideStep, m)) cursor_s_ = target;
      return m;
    }
    if (!reach(st[next_], curvature(next_), Where::kPlanState, m)) return m;
    at = ts[next_];
  }
  // The plan ran out inside this tick: brake for the rest of it.
  m.bridge_time_s = bridge_overlap_s(start, end);
  drop_plan();
  brake(target - std::max(start, end), m);
  return m;
}

}  // namespace bigha::closed_loop
