// Vehicle profiles (vehicle_profile.hpp): the YAML keys of each model's parameters, their checks,
// and the parser.
#include "bigha/core/vehicle_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "map_io_internal.hpp"

namespace bigha {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace vehicle_profile_detail {
namespace {

constexpr double kDegPerRad = 180.0 / kPi;
// tan(steer) / wheelbase is the curvature: at 90 degrees it is infinite. The models refuse 89 and up.
constexpr double kMaxSteeringDeg = 89.0;
constexpr std::size_t kMaxProfileBytes = std::size_t{1} << 20;

// One YAML key of a parameter struct: a number, a count or a list of numbers; `scale` converts the
// key's unit to the struct's (degrees to radians for the attitude limits).
template <class P>
struct Key {
  const char* name;
  std::variant<double P::*, int P::*, std::vector<double> P::*> field;
  double scale = 1.0;
};

template <class P>
struct Keys;
template <>
struct Keys<KinematicCarParams> {
  using P = KinematicCarParams;
  static constexpr std::string_view kModel = KinematicCar::kName;
  static inline const std::vector<Key<P>> kAll = {
      {"wheelbase_m", &P::wheelbase_m},       {"steering_deg", &P::steering_deg}, {"speeds_mps", &P::speeds_mps},
      {"dt_s", &P::dt_s},                     {"steps_per_edge", &P::steps_per_edge},
      {"reverse_penalty", &P::reverse_penalty},
  };
};
template <>
struct Keys<KinodynamicCarParams> {
  using P = KinodynamicCarParams;
  static constexpr std::string_view kModel = KinodynamicCar::kName;
  static inline const std::vector<Key<P>> kAll = {
      {"wheelbase_m", &P::wheelbase_m},
      {"steering_deg", &P::steering_deg},
      {"accelerations_mps2", &P::accelerations_mps2},
      {"max_speed_mps", &P::max_speed_mps},
      {"dt_s", &P::dt_s},
      {"steps_per_edge", &P::steps_per_edge},
      {"max_roll_deg", &P::max_roll_rad, 1.0 / kDegPerRad},
      {"max_pitch_deg", &P::max_pitch_rad, 1.0 / kDegPerRad},
      {"max_rollover_index", &P::max_rollover_index},
      {"max_vertical_accel_dev_mps2", &P::max_vertical_accel_dev_mps2},
      {"gravity_mps2", &P::gravity_mps2},
      {"reversal_penalty_s", &P::reversal_penalty_s},
  };
};
template <>
struct Keys<HovercraftParams> {
  using P = HovercraftParams;
  static constexpr std::string_view kModel = Hovercraft::kName;
  static inline const std::vector<Key<P>> kAll = {
      {"thrust_mps2", &P::thrust_mps2},
      {"torque_radps2", &P::torque_radps2},
      {"linear_damping_per_s", &P::linear_damping_per_s},
      {"angular_damping_per_s", &P::angular_damping_per_s},
      {"max_speed_mps", &P::max_speed_mps},
      {"max_yaw_rate_radps", &P::max_yaw_rate_radps},
      {"dt_s", &P::dt_s},
      {"steps_per_edge", &P::steps_per_edge},
  };
};

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// The checks, each naming its key. A Check collects the first refusal.
class Check {
 public:
  const std::optional<VehicleParamError>& error() const { return error_; }
  bool fail(const char* field, std::string message) {
    if (!error_) error_ = VehicleParamError{field, std::move(message)};
    return false;
  }
  bool positive(const char* field, double v, const char* unit) {
    return (v > 0 && std::isfinite(v)) || fail(field, "must be a positive finite number of " + std::string(unit) + ", got " + num(v));
  }
  bool at_least(const char* field, double v, double lo, const char* unit) {
    return (v >= lo && std::isfinite(v)) ||
           fail(field, "must be a finite number >= " + num(lo) + (*unit ? " " : "") + unit + ", got " + num(v));
  }
  bool steps(int steps_per_edge) {
    return steps_per_edge >= 1 || fail("steps_per_edge", "must be a count >= 1 of integration steps, got " + std::to_string(steps_per_edge));
  }
  // A control list: non-empty, finite, no value twice (a repeated control only doubles the work).
  bool controls(const char* field, const std::vector<double>& values, const char* unit) {
    if (values.empty()) return fail(field, std::string("must list at least one value (") + unit + "): an empty control set cannot move");
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) return fail(field, std::string("values must be finite numbers of ") + unit + ", got " + num(values[i]));
      for (std::size_t j = 0; j < i; ++j)
        if (values[j] == values[i]) return fail(field, "lists " + num(values[i]) + " " + unit + " twice");
    }
    return true;
  }
  bool steering(const std::vector<double>& deg) {
    if (!controls("steering_deg", deg, "degrees")) return false;
    for (double d : deg) {
      if (!(std::abs(d) < kMaxSteeringDeg))
        return fail("steering_deg", "|" + num(d) + "| degrees is not below " + num(kMaxSteeringDeg) +
                                        " degrees (the curvature tan(steer) / wheelbase_m grows without bound at 90)");
    }
    return true;
  }
  bool angle_limit(const char* field, double rad) {
    return (rad > 0 && rad < kPi / 2) || fail(field, "must lie strictly between 0 and 90 degrees, got " + num(rad * kDegPerRad));
  }

 private:
  std::optional<VehicleParamError> error_;
};

void check(Check& c, const KinematicCarParams& p) {
  c.positive("wheelbase_m", p.wheelbase_m, "metres") && c.steering(p.steering_deg) &&
      c.controls("speeds_mps", p.speeds_mps, "m/s") && c.positive("dt_s", p.dt_s, "seconds") && c.steps(p.steps_per_edge) &&
      c.at_least("reverse_penalty", p.reverse_penalty, 1.0, "(a factor: below 1 the heuristic would not be admissible)");
  if (c.error()) return;
  for (double v : p.speeds_mps)
    if (v == 0) c.fail("speeds_mps", "speeds must be non-zero (signed: > 0 forwards, < 0 in reverse), got 0 m/s");
}

void check(Check& c, const KinodynamicCarParams& p) {
  c.positive("wheelbase_m", p.wheelbase_m, "metres") && c.steering(p.steering_deg) &&
      c.controls("accelerations_mps2", p.accelerations_mps2, "m/s^2") && c.positive("max_speed_mps", p.max_speed_mps, "m/s") &&
      c.positive("dt_s", p.dt_s, "seconds") && c.steps(p.steps_per_edge) && c.angle_limit("max_roll_deg", p.max_roll_rad) &&
      c.angle_limit("max_pitch_deg", p.max_pitch_rad) && c.positive("max_rollover_index", p.max_rollover_index, "(|a_y / a_z|)") &&
      c.positive("max_vertical_accel_dev_mps2", p.max_vertical_accel_dev_mps2, "m/s^2") &&
      c.positive("gravity_mps2", p.gravity_mps2, "m/s^2") && c.at_least("reversal_penalty_s", p.reversal_penalty_s, 0.0, "s");
  if (c.error()) return;
  // From standstill an edge of acceleration a ends at |a| * edge time, and every state of it must stay
  // strictly below max_speed_mps: if even the gentlest non-zero acceleration overshoots, no edge can
  // leave v = 0 and the car never moves.
  double gentlest = std::numeric_limits<double>::infinity();
  for (double a : p.accelerations_mps2)
    if (a != 0) gentlest = std::min(gentlest, std::abs(a));
  if (std::isinf(gentlest)) {
    c.fail("accelerations_mps2", "needs a non-zero acceleration: with only 0 m/s^2 the speed never changes");
    return;
  }
  const double edge_s = p.dt_s * p.steps_per_edge;
  if (!(gentlest * edge_s < p.max_speed_mps)) {
    c.fail("max_speed_mps", num(p.max_speed_mps) + " m/s cannot be reached from standstill: one edge (dt_s * steps_per_edge = " +
                                num(edge_s) + " s) of the gentlest acceleration (" + num(gentlest) + " m/s^2) ends at " +
                                num(gentlest * edge_s) + " m/s, and |v| must stay below max_speed_mps");
  }
}

// The hovercraft's speed after one edge from rest at constant acceleration `accel` with damping
// `damping` (the model's Strang step: damp(dt/2) kick(dt/2) drift kick(dt/2) damp(dt/2)); from rest
// the speed grows at every step, so the edge's last state is its fastest.
double hovercraft_edge_speed(double accel, double damping, double dt, int steps) {
  const double damp = std::exp(-0.5 * dt * damping);
  double v = 0;
  for (int i = 0; i < steps; ++i) v = ((v * damp) + accel * dt) * damp;
  return v;
}

void check(Check& c, const HovercraftParams& p) {
  c.positive("thrust_mps2", p.thrust_mps2, "m/s^2 (with 0 the hovercraft cannot move)") &&
      c.positive("torque_radps2", p.torque_radps2, "rad/s^2 (with 0 the hovercraft cannot turn)") &&
      c.at_least("linear_damping_per_s", p.linear_damping_per_s, 0.0, "1/s") &&
      c.at_least("angular_damping_per_s", p.angular_damping_per_s, 0.0, "1/s") &&
      c.positive("max_speed_mps", p.max_speed_mps, "m/s") && c.positive("max_yaw_rate_radps", p.max_yaw_rate_radps, "rad/s") &&
      c.positive("dt_s", p.dt_s, "seconds") && c.steps(p.steps_per_edge);
  if (c.error()) return;
  // Every control thrusts at +-thrust_mps2 or 0 and torques at +-torque_radps2 or 0: if a full-thrust
  // (full-torque) edge from rest overshoots the limit, no edge can start moving (turning).
  const double v = hovercraft_edge_speed(p.thrust_mps2, p.linear_damping_per_s, p.dt_s, p.steps_per_edge);
  if (!(v <= p.max_speed_mps)) {
    c.fail("max_speed_mps", num(p.max_speed_mps) + " m/s cannot be reached from rest: one edge of thrust_mps2 (" + num(p.thrust_mps2) +
                                " m/s^2 for dt_s * steps_per_edge = " + num(p.dt_s * p.steps_per_edge) + " s) ends at " + num(v) + " m/s");
    return;
  }
  const double w = hovercraft_edge_speed(p.torque_radps2, p.angular_damping_per_s, p.dt_s, p.steps_per_edge);
  if (!(w <= p.max_yaw_rate_radps)) {
    c.fail("max_yaw_rate_radps", num(p.max_yaw_rate_radps) + " rad/s cannot be reached from rest: one edge of torque_radps2 (" +
                                     num(p.torque_radps2) + " rad/s^2) ends at " + num(w) + " rad/s");
  }
}

const char* kind(const YAML::Node& node) {
  return node.IsSequence() ? "a sequence" : node.IsMap() ? "a mapping" : node.IsNull() ? "no value" : "a scalar";
}

// Reads a profile's keys with errors that name the source, the line and the key; remembers where
// each key was so that a check after reading can point at it.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const auto at = lines_.find(key);
    const std::string where = at == lines_.end() ? std::string() : "line " + std::to_string(at->second) + ": ";
    throw std::invalid_argument(source_ + ": " + where + key + ": " + what);
  }
  void seen(const std::string& key, const YAML::Node& node) {
    const int line = node.Mark().line + 1;
    const auto [at, fresh] = lines_.emplace(key, line);
    if (!fresh) fail(key, "given twice (lines " + std::to_string(at->second) + " and " + std::to_string(line) + ")");
  }

  double number(const std::string& key, const YAML::Node& node) const {
    double v = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v))
      fail(key, "expected a number, got " + (node.IsScalar() ? map_io_detail::excerpt(node.Scalar()) : std::string(kind(node))));
    if (!std::isfinite(v)) fail(key, map_io_detail::excerpt(node.Scalar()) + " is not a finite number");
    return v;
  }
  int count(const std::string& key, const YAML::Node& node) const {
    long long v = 0;
    if (!node.IsScalar() || !YAML::convert<long long>::decode(node, v) || v < 0 || v > 1000000)
      fail(key, "expected a whole number 0..1000000, got " +
                    (node.IsScalar() ? map_io_detail::excerpt(node.Scalar()) : std::string(kind(node))));
    return static_cast<int>(v);
  }
  std::vector<double> numbers(const std::string& key, const YAML::Node& node) const {
    if (!node.IsSequence()) fail(key, std::string("expected a list of numbers such as [-25, 0, 25], got ") + kind(node));
    std::vector<double> out;
    for (const YAML::Node& item : node) out.push_back(number(key, item));
    return out;
  }
  std::string text(const std::string& key, const YAML::Node& node) const {
    if (!node.IsScalar()) fail(key, std::string("expected text, got ") + kind(node));
    return node.Scalar();
  }

  template <class P>
  void read(const std::string& key, const Key<P>& k, const YAML::Node& node, P& params) const {
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(params.*member)>;
          if constexpr (std::is_same_v<T, double>) params.*member = number(key, node) * k.scale;
          else if constexpr (std::is_same_v<T, int>) params.*member = count(key, node);
          else params.*member = numbers(key, node);
        },
        k.field);
  }

 private:
  const std::string& source_;
  std::map<std::string, int> lines_;  // key -> 1-based line
};

template <class P>
std::string key_list() {
  std::string s;
  for (const auto& k : Keys<P>::kAll) s += std::string(", ") + k.name;
  return s;
}

// The model's parameter keys of the document (name, model and footprint are read by the caller).
template <class P>
P read_params(Reader& r, const YAML::Node& doc) {
  P params;
  for (const auto& item : doc) {
    const std::string key = item.first.Scalar();
    if (key == "name" || key == "model" || key == "footprint") continue;
    const auto& all = Keys<P>::kAll;
    const auto k = std::find_if(all.begin(), all.end(), [&](const Key<P>& c) { return key == c.name; });
    if (k == all.end())
      r.fail(key, "unknown key for model " + std::string(Keys<P>::kModel) + " (known: name, model, footprint" + key_list<P>() + ")");
    r.read(key, *k, item.second, params);
  }
  return params;
}

// `footprint: {length_m, width_m}` (a rectangle) or `footprint: {polygon_m: [[u, v], ...]}` (a
// convex polygon in the vehicle's frame), never both; checked and normalised by
// normalize_footprint, whose refusals name their key (footprint.polygon_m[2], ...).
Footprint read_footprint(Reader& r, const YAML::Node& node) {
  if (!node.IsMap())
    r.fail("footprint", std::string("expected a mapping {length_m: ..., width_m: ...} or {polygon_m: [[u, v], ...]}, got ") + kind(node));
  Footprint f;
  const char* box_key = nullptr;  // the first of length_m and width_m given
  bool polygon = false;
  for (const auto& item : node) {
    const std::string key = "footprint." + item.first.Scalar();
    r.seen(key, item.first);
    if (key == "footprint.length_m" || key == "footprint.width_m") {
      (key == "footprint.length_m" ? f.length_m : f.width_m) = r.number(key, item.second);
      if (!box_key) box_key = key == "footprint.length_m" ? "footprint.length_m" : "footprint.width_m";
    } else if (key == "footprint.polygon_m") {
      polygon = true;
      if (!item.second.IsSequence()) r.fail(key, std::string("expected a list of [u, v] vertices in metres, got ") + kind(item.second));
      for (const YAML::Node& vertex : item.second) {
        r.seen(key + "[" + std::to_string(f.polygon_m.size()) + "]", vertex);  // the line of each vertex, for refusals
        const std::vector<double> uv = r.numbers(key, vertex);
        if (uv.size() != 2)
          r.fail(key, "vertex " + std::to_string(f.polygon_m.size()) + " has " + std::to_string(uv.size()) +
                          " numbers; each vertex is [u, v] in metres (u along the heading, v to the left)");
        f.polygon_m.push_back({uv[0], uv[1]});
      }
      if (f.polygon_m.empty()) r.fail(key, "is empty: list 3 to 16 [u, v] vertices, or give length_m and width_m instead");
    } else {
      r.fail(key, "unknown key (known: length_m, width_m, polygon_m)");
    }
  }
  if (polygon && box_key) r.fail("footprint.polygon_m", std::string("and ") + box_key + " are both given: a footprint is either a polygon or a length_m x width_m rectangle");
  if (const auto e = normalize_footprint(f)) r.fail("footprint." + e->field, e->message);
  return f;
}

template <class F>
auto for_params(std::string_view model, F&& f) -> std::optional<decltype(f(KinematicCarParams{}))> {
  if (model == KinematicCar::kName) return f(KinematicCarParams{});
  if (model == KinodynamicCar::kName) return f(KinodynamicCarParams{});
  if (model == Hovercraft::kName) return f(HovercraftParams{});
  return std::nullopt;
}

}  // namespace
}  // namespace vehicle_profile_detail
using namespace vehicle_profile_detail;

std::string_view vehicle_model(const VehicleParams& params) {
  return std::visit([](const auto& p) { return Keys<std::decay_t<decltype(p)>>::kModel; }, params);
}

double min_turning_radius_m(const VehicleParams& params) {
  return std::visit(
      [](const auto& p) -> double {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, HovercraftParams>) {
          return 0.0;
        } else {
          double max_steer_deg = 0;
          for (double s : p.steering_deg) max_steer_deg = std::max(max_steer_deg, std::abs(s));
          if (max_steer_deg == 0) return std::numeric_limits<double>::infinity();
          return p.wheelbase_m / std::tan(max_steer_deg / vehicle_profile_detail::kDegPerRad);
        }
      },
      params);
}

double top_speed_mps(const VehicleParams& params) {
  return std::visit(
      [](const auto& p) -> double {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, KinematicCarParams>) {
          double top = 0;
          for (double v : p.speeds_mps) top = std::max(top, std::abs(v));
          return top;
        } else {
          return p.max_speed_mps;
        }
      },
      params);
}

std::optional<VehicleParams> default_vehicle_params(std::string_view model) {
  return for_params(model, [](auto p) { return VehicleParams(p); });
}

std::optional<VehicleParamError> check_vehicle_params(const VehicleParams& params) {
  Check c;
  std::visit([&](const auto& p) { check(c, p); }, params);
  return c.error();
}

std::optional<VehicleParamError> check_vehicle_profile(const VehicleProfile& profile) {
  if (const auto e = footprint_problem(profile.footprint)) return VehicleParamError{"footprint." + e->field, e->message};
  if (vehicle_model(profile.params) != profile.model)
    return VehicleParamError{"model", "is " + profile.model + " but the parameters are " + std::string(vehicle_model(profile.params)) + "'s"};
  return check_vehicle_params(profile.params);
}

VehicleProfile parse_vehicle_profile(std::string_view yaml, const std::string& source) {
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                                std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  Reader r(source);
  VehicleProfile profile;
  profile.name = std::filesystem::path(source).stem().string();
  if (doc.IsNull()) {  // an empty file: every default
    profile.params = KinematicCarParams{};
    return profile;
  }
  if (!doc.IsMap())
    throw std::invalid_argument(source + ": expected a mapping of keys (model, footprint, wheelbase_m, ...), got " + kind(doc));
  for (const auto& item : doc) {
    if (!item.first.IsScalar()) throw std::invalid_argument(source + ": line " + std::to_string(item.first.Mark().line + 1) + ": a key must be text");
  }
  for (const auto& item : doc) r.seen(item.first.Scalar(), item.first);  // a key given twice fails here
  if (const YAML::Node n = doc["name"]) profile.name = r.text("name", n);
  if (const YAML::Node n = doc["model"]) profile.model = r.text("model", n);
  if (const YAML::Node n = doc["footprint"]) profile.footprint = read_footprint(r, n);
  auto params = for_params(profile.model, [&](auto defaults) { return VehicleParams(read_params<decltype(defaults)>(r, doc)); });
  if (!params) {
    r.fail("model", map_io_detail::excerpt(profile.model) + " has no vehicle profile (known: kinematic_car, kinodynamic_car, hovercraft)");
  }
  profile.params = std::move(*params);
  if (const auto e = check_vehicle_profile(profile)) r.fail(e->field, e->message);
  return profile;
}

VehicleProfile load_vehicle_profile(const std::string& path) {
  std::string text;
  try {
    text = map_io_detail::read_file(path, kMaxProfileBytes);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
  return parse_vehicle_profile(text, path);
}

void check_profile_model(const VehicleProfile& profile, std::string_view plan_model) {
  if (profile.model != plan_model) {
    throw std::invalid_argument("vehicle profile " + profile.name + " is for model " + profile.model + ", the plan's model is " +
                                std::string(plan_model) + " (leave --model out to plan with the profile's)");
  }
}

void apply_vehicle_profile(const VehicleProfile& profile, PlanProblem& problem) {
  problem.model = profile.model;
  problem.footprint = profile.footprint;
  problem.vehicle = profile.params;
}

}  // namespace bigha
