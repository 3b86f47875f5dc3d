// Vehicle profiles (vehicle_profile.hpp): every refusal names its key, the shipped profiles are the
// models' defaults, and what a profile sets reaches the plan (turning radius, heuristic, footprint).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/reeds_shepp.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/core/vehicle_profile.hpp"
#include "model_fixtures.hpp"

namespace bigha {
namespace {

using ::testing::HasSubstr;
using model_test::make_map;

// The shipped profiles, found from this file (tests/unit/ -> configs/vehicles/).
const std::filesystem::path kVehicles = std::filesystem::path(__FILE__).parent_path() / "../../configs/vehicles";

std::string refusal(const std::string& yaml) {
  try {
    parse_vehicle_profile(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(VehicleProfile, EmptyProfileIsTheDefaultKinematicCar) {
  const VehicleProfile p = parse_vehicle_profile("", "dir/car.yaml");
  EXPECT_EQ(p.name, "car");
  EXPECT_EQ(p.model, "kinematic_car");
  EXPECT_EQ(std::get<KinematicCarParams>(p.params), KinematicCarParams{});
  EXPECT_EQ(p.footprint.length_m, Footprint{}.length_m);
  EXPECT_EQ(p.footprint.width_m, Footprint{}.width_m);
}

TEST(VehicleProfile, KeysSetTheirFieldsInTheirUnits) {
  const VehicleProfile p = parse_vehicle_profile(
      "name: hilly\nmodel: kinodynamic_car\nfootprint: {length_m: 4.5, width_m: 1.9}\nwheelbase_m: 3\n"
      "steering_deg: [-30, 0, 30]\naccelerations_mps2: [-2, 0, 1]\nmax_speed_mps: 3\nmax_roll_deg: 20\nsteps_per_edge: 5\n",
      "x.yaml");
  EXPECT_EQ(p.name, "hilly");
  const auto& k = std::get<KinodynamicCarParams>(p.params);
  EXPECT_EQ(k.wheelbase_m, 3.0);
  EXPECT_EQ(k.steering_deg, (std::vector<double>{-30, 0, 30}));
  EXPECT_EQ(k.accelerations_mps2, (std::vector<double>{-2, 0, 1}));
  EXPECT_EQ(k.max_speed_mps, 3.0);
  EXPECT_NEAR(k.max_roll_rad, 20 * kPi / 180, 1e-15);
  EXPECT_EQ(k.max_pitch_rad, KinodynamicCarParams{}.max_pitch_rad);
  EXPECT_EQ(k.steps_per_edge, 5);
  EXPECT_EQ(p.footprint.length_m, 4.5);
  EXPECT_EQ(p.footprint.width_m, 1.9);
}

// Each bad profile, and what its message must say: the source, the line where there is one, the key.
TEST(VehicleProfile, InvalidProfilesAreRefusedNamingTheKey) {
  struct Case {
    const char* yaml;
    const char* message;
  };
  const Case cases[] = {
      {"wheelbase_m: 2.6\nwheelbse_m: 3\n", "test.yaml: line 2: wheelbse_m: unknown key for model kinematic_car (known: name, model, footprint, wheelbase_m"},
      {"model: kinodynamic_car\nspeeds_mps: [1]\n", "speeds_mps: unknown key for model kinodynamic_car"},
      {"footprint: {length_m: 3, wdth_m: 2}\n", "line 1: footprint.wdth_m: unknown key (known: length_m, width_m, polygon_m)"},
      {"model: submarine\n", "line 1: model: 'submarine' has no vehicle profile"},
      {"model: point2d\n", "model: 'point2d' has no vehicle profile"},
      {"steering_deg: [-95, 0, 95]\n", "line 1: steering_deg: |-95| degrees is not below 89 degrees"},
      {"steering_deg: [0, 89.5]\n", "steering_deg: |89.5| degrees is not below 89"},
      {"steering_deg: []\n", "steering_deg: must list at least one value (degrees)"},
      {"steering_deg: [0, 10, 10]\n", "steering_deg: lists 10 degrees twice"},
      {"steering_deg: 25\n", "steering_deg: expected a list of numbers"},
      {"speeds_mps: []\n", "speeds_mps: must list at least one value (m/s)"},
      {"speeds_mps: [0, 5]\n", "speeds_mps: speeds must be non-zero"},
      {"wheelbase_m: 0\n", "line 1: wheelbase_m: must be a positive finite number of metres, got 0"},
      {"wheelbase_m: -2.6\n", "wheelbase_m: must be a positive finite number of metres"},
      {"wheelbase_m: .nan\n", "wheelbase_m: '.nan' is not a finite number"},
      {"wheelbase_m: .inf\n", "wheelbase_m: '.inf' is not a finite number"},
      {"wheelbase_m: long\n", "wheelbase_m: expected a number, got 'long'"},
      {"dt_s: 0\n", "dt_s: must be a positive finite number of seconds"},
      {"steps_per_edge: 0\n", "steps_per_edge: must be a count >= 1"},
      {"steps_per_edge: 2.5\n", "steps_per_edge: expected a whole number"},
      {"reverse_penalty: 0.5\n", "reverse_penalty: must be a finite number >= 1"},
      {"footprint: {length_m: 0}\n", "footprint.length_m: must be 0.01..100 m, got 0 m"},
      {"footprint: {width_m: -1}\n", "footprint.width_m: must be 0.01..100 m, got -1 m"},
      {"footprint: 2.6\n", "footprint: expected a mapping"},
      // Polygon footprints: the one footprint check (collision.hpp), its refusals at the vertex's line.
      {"footprint: {polygon_m: [[0, 0], [1, 0]]}\n", "line 1: footprint.polygon_m: has 2 vertices; a footprint polygon needs 3 to 16"},
      {"footprint: {polygon_m: [[-1, -1], [1, -1], [1, 1]], length_m: 2}\n",
       "footprint.polygon_m: and footprint.length_m are both given"},
      {"footprint:\n  polygon_m:\n    - [0, 0]\n    - [2, 0]\n    - [1, 0.3]\n    - [2, 1]\n    - [0, 1]\n",
       "line 5: footprint.polygon_m[2]: (1, 0.3) m makes the outline non-convex"},
      {"footprint: {polygon_m: [[0, 0], [1, 0, 2], [0, 1]]}\n", "footprint.polygon_m: vertex 1 has 3 numbers"},
      {"footprint: {polygon_m: 3}\n", "footprint.polygon_m: expected a list of [u, v] vertices"},
      {"footprint: {polygon_m: [[0, 0], [.nan, 0], [0, 1]]}\n", "footprint.polygon_m: '.nan' is not a finite number"},
      {"wheelbase_m: 2\nwheelbase_m: 3\n", "wheelbase_m: given twice (lines 1 and 2)"},
      {"[1, 2]\n", "test.yaml: expected a mapping of keys"},
      {"wheelbase_m: [1\n", "test.yaml: line 2, column 1: not valid YAML"},
      // Kinodynamic car: the top speed must be reachable from standstill in one edge of the gentlest
      // non-zero acceleration (5 m/s^2 for 0.5 s ends at 2.5 m/s).
      {"model: kinodynamic_car\nmax_speed_mps: 2.5\n", "max_speed_mps: 2.5 m/s cannot be reached from standstill"},
      {"model: kinodynamic_car\naccelerations_mps2: [0]\n", "accelerations_mps2: needs a non-zero acceleration"},
      {"model: kinodynamic_car\naccelerations_mps2: []\n", "accelerations_mps2: must list at least one value"},
      {"model: kinodynamic_car\nmax_roll_deg: 90\n", "max_roll_deg: must lie strictly between 0 and 90 degrees, got 90"},
      {"model: kinodynamic_car\nmax_pitch_deg: 0\n", "max_pitch_deg: must lie strictly between 0 and 90"},
      {"model: kinodynamic_car\ngravity_mps2: 0\n", "gravity_mps2: must be a positive finite number"},
      {"model: kinodynamic_car\nreversal_penalty_s: -1\n", "reversal_penalty_s: must be a finite number >= 0 s"},
      {"model: kinodynamic_car\nsteering_deg: [90]\n", "steering_deg: |90| degrees is not below 89"},
      // Hovercraft: thrust and torque must move it; one full-thrust edge from rest (2 m/s^2 for 0.5 s
      // = 1 m/s) must stay within max_speed_mps.
      {"model: hovercraft\nthrust_mps2: 0\n", "thrust_mps2: must be a positive finite number of m/s^2 (with 0 the hovercraft cannot move)"},
      {"model: hovercraft\ntorque_radps2: 0\n", "torque_radps2: must be a positive finite number"},
      {"model: hovercraft\nmax_speed_mps: 0.9\n", "max_speed_mps: 0.9 m/s cannot be reached from rest"},
      {"model: hovercraft\nmax_yaw_rate_radps: 0.4\n", "max_yaw_rate_radps: 0.4 rad/s cannot be reached from rest"},
      {"model: hovercraft\nlinear_damping_per_s: -0.1\n", "linear_damping_per_s: must be a finite number >= 0"},
      {"model: hovercraft\nwheelbase_m: 2\n", "wheelbase_m: unknown key for model hovercraft"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(refusal(c.yaml), HasSubstr(c.message)) << c.yaml;
  }
}

TEST(VehicleProfile, LimitsJustInsideAreAccepted) {
  // 4.99 m/s^2 for 0.5 s ends at 2.495 m/s < 2.5: the car can start; strong damping lets a hovercraft
  // whose undamped edge would overshoot stay within its top speed.
  EXPECT_EQ(refusal("model: kinodynamic_car\nmax_speed_mps: 2.5\naccelerations_mps2: [-4.99, 0, 4.99]\n"), "(accepted)");
  EXPECT_EQ(refusal("model: hovercraft\nmax_speed_mps: 0.9\nlinear_damping_per_s: 1.0\n"), "(accepted)");
  EXPECT_EQ(refusal("steering_deg: [-88.9, 88.9]\n"), "(accepted)");
}

TEST(VehicleProfile, MissingFileNamesThePath) {
  EXPECT_THAT([] { load_vehicle_profile("/nonexistent/van.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("/nonexistent/van.yaml")));
}

TEST(VehicleProfile, ModelMismatchIsRefused) {
  const VehicleProfile car = parse_vehicle_profile("model: kinematic_car\n", "car.yaml");
  EXPECT_NO_THROW(check_profile_model(car, "kinematic_car"));
  EXPECT_THAT([&] { check_profile_model(car, "hovercraft"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("vehicle profile car is for model kinematic_car, the plan's model is hovercraft")));
  // The same through the planner: parameters of one model in a problem of another.
  const auto map = make_map(20, 20, 0.2, {});
  PlanProblem p;
  p.model = "hovercraft";
  p.start = {5, 5, 0, 0, 0, 0};
  p.goal = {15, 15, 0, 0, 0, 0};
  p.vehicle = KinematicCarParams{};
  const PlanError e = validate_problem(*map, p, PlanOptions{});
  EXPECT_EQ(e.code, PlanErrorCode::kInvalidVehicle);
  EXPECT_THAT(e.message, HasSubstr("vehicle parameters are for kinematic_car, the problem's model is hovercraft"));
  const PlanResult r = plan(map, p, PlanOptions{});
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_EQ(r.error, PlanErrorCode::kInvalidVehicle);
}

TEST(VehicleProfile, PlannerRefusesInvalidParametersNamingTheKey) {
  const auto map = make_map(20, 20, 0.2, {});
  PlanProblem p;
  p.start = {5, 5, 0};
  p.goal = {15, 15, 0};
  KinematicCarParams bad;
  bad.steering_deg = {-95, 0, 95};
  p.vehicle = bad;
  const PlanResult r = plan(map, p, PlanOptions{});
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_EQ(r.error, PlanErrorCode::kInvalidVehicle);
  EXPECT_THAT(r.message, HasSubstr("vehicle steering_deg: |-95| degrees is not below 89"));
}

// The shipped profiles are today's defaults written out; the long-wheelbase example is valid and
// differs where it says.
TEST(VehicleProfile, ShippedProfilesAreTheModelsDefaults) {
  for (const char* model : {"kinematic_car", "kinodynamic_car", "hovercraft"}) {
    const VehicleProfile p = load_vehicle_profile((kVehicles / (std::string(model) + ".yaml")).string());
    EXPECT_EQ(p.name, model);
    EXPECT_EQ(p.model, model);
    EXPECT_TRUE(p.params == *default_vehicle_params(model)) << model;
    EXPECT_EQ(p.footprint.length_m, Footprint{}.length_m) << model;
    EXPECT_EQ(p.footprint.width_m, Footprint{}.width_m) << model;
  }
  const VehicleProfile longer = load_vehicle_profile((kVehicles / "long_wheelbase_car.yaml").string());
  const auto& k = std::get<KinematicCarParams>(longer.params);
  EXPECT_EQ(k.wheelbase_m, 2 * KinematicCarParams{}.wheelbase_m);
  EXPECT_EQ(k.steering_deg, KinematicCarParams{}.steering_deg);
}

// Twice the wheelbase: twice the turning radius, and the Reeds-Shepp heuristic follows it. The RS
// metric scales with the radius, RS_2r(goal + 2d) = 2 RS_r(goal + d), so with the RS-ball goal of
// threshold 0 (h = RS(s, goal) exactly) h_2r(goal + 2d, theta) = 2 h_r(goal + d, theta); and h equals
// RS with the long car's radius.
TEST(VehicleProfile, TwiceTheWheelbaseTwiceTheTurningRadiusAndHeuristic) {
  const VehicleProfile def = parse_vehicle_profile("", "default.yaml");
  const VehicleProfile twice = load_vehicle_profile((kVehicles / "long_wheelbase_car.yaml").string());
  const auto map = make_map(200, 200, 0.5, {});
  const KinematicCar::State goal{100, 100, 0.3};
  auto car = [&](const VehicleProfile& v) {
    KinematicCarParams p = std::get<KinematicCarParams>(v.params);
    p.goal_form = GoalRegionForm::kReedsSheppBall;
    p.rs_threshold_m = 0;
    return KinematicCar(map, Footprint{}, {50, 50, 0}, goal, GoalTolerance{}, p);
  };
  const KinematicCar a = car(def), b = car(twice);
  EXPECT_NEAR(b.turning_radius_m(), 2 * a.turning_radius_m(), 1e-12);
  EXPECT_NEAR(a.turning_radius_m(), 2.6 / std::tan(25 * kPi / 180), 1e-12);
  int turning_dominated = 0;
  for (const auto& [dx, dy, theta] : std::vector<std::array<double, 3>>{
           {0, 0, 0.3 + kPi}, {1, 0.5, 2.0}, {-3, 2, -1.0}, {0, 4, 0.3}, {10, -7, 1.5}, {-0.5, -0.5, -2.8}, {20, 0, 0.3}}) {
    const double h1 = a.heuristic({goal[0] + dx, goal[1] + dy, theta}, Direction::kForward);
    const double h2 = b.heuristic({goal[0] + 2 * dx, goal[1] + 2 * dy, theta}, Direction::kForward);
    EXPECT_NEAR(h2, 2 * h1, 1e-9 * (1 + h2)) << dx << " " << dy << " " << theta;
    // At the same pose the long car's RS distance is its own, with twice the radius.
    const double same = b.heuristic({goal[0] + dx, goal[1] + dy, theta}, Direction::kForward);
    EXPECT_NEAR(same, reeds_shepp_length(goal[0] + dx, goal[1] + dy, theta, goal[0], goal[1], goal[2], b.turning_radius_m()),
                1e-9 * (1 + same));
    if (same > a.heuristic({goal[0] + dx, goal[1] + dy, theta}, Direction::kForward) + 1.0) ++turning_dominated;
  }
  EXPECT_GE(turning_dominated, 4);  // where turning matters, the long car's heuristic is far larger
}

// 20 m x 20 m, a wall at y 9..10 with a gap at x 8.9..11.1, and a plan heading up (+y) through it
// from (10, start_y) to (10, goal_y) for the vehicle of a profile.
const MapSnapshotPtr& gap_map() {
  static const MapSnapshotPtr map = make_map(20, 20, 0.1, {{0, 9, 8.9, 10}, {11.1, 9, 20, 10}});
  return map;
}
PlanProblem gap_problem(const VehicleProfile& profile, double start_y, double goal_y) {
  PlanProblem p;
  apply_vehicle_profile(profile, p);
  p.start = {10, start_y, kPi / 2};
  p.goal = {10, goal_y, kPi / 2};
  p.tolerance = GoalTolerance{1, 1, 0.3};
  return p;
}
PlanOptions gap_options() {
  PlanOptions o;
  o.num_levels = 3;
  o.max_expansions_per_direction = 200000;
  return o;
}

// The profile's footprint is the one planned with: a van (5 m x 2.4 m) cannot pass a 2.2 m gap in a
// wall that the default car (2.6 m x 1.6 m) drives through; its search space runs out.
TEST(VehicleProfile, LargerFootprintCannotPassTheGapTheDefaultPasses) {
  auto solve = [&](const std::string& yaml) {
    const PlanProblem p = gap_problem(parse_vehicle_profile(yaml, "gap.yaml"), 4, 15.5);
    EXPECT_TRUE(validate_problem(*gap_map(), p, gap_options()).ok()) << validate_problem(*gap_map(), p, gap_options()).message;
    return plan(gap_map(), p, gap_options());
  };
  EXPECT_EQ(solve("").status, PlanStatus::kSolved);
  const PlanResult van = solve("footprint: {length_m: 5.0, width_m: 2.4}\n");
  EXPECT_FALSE(van.best.has_value());
  EXPECT_EQ(van.status, PlanStatus::kExhausted) << van.message;
}

// A profile with a polygon footprint (a car drawn from its rear axle with a tapered nose, listed
// clockwise) plans through the gap, and every path it emits passes the validator (exact start,
// every step reproduced, FCL's prism at every state, the motion rule on every step).
TEST(VehicleProfile, APolygonFootprintPlansAValidPath) {
  const VehicleProfile profile = parse_vehicle_profile(
      "name: tapered\nmodel: kinematic_car\nfootprint:\n  polygon_m: [[-1.0, 0.85], [2.7, 0.85], [3.4, 0.4], [3.4, -0.4], "
      "[2.7, -0.85], [-1.0, -0.85]]\nwheelbase_m: 2.7\n",
      "tapered.yaml");
  ASSERT_EQ(profile.footprint.polygon_m.size(), 6u);
  EXPECT_EQ(profile.footprint.polygon_m[0], (std::array<double, 2>{-1.0, -0.85})) << "normalised counter-clockwise";
  EXPECT_DOUBLE_EQ(profile.footprint.length_m, 4.4);
  EXPECT_DOUBLE_EQ(profile.footprint.width_m, 1.7);
  // The shipped example is the same car.
  const VehicleProfile shipped = load_vehicle_profile((kVehicles / "tapered_nose_car.yaml").string());
  EXPECT_EQ(shipped.footprint.polygon_m, profile.footprint.polygon_m);
  EXPECT_EQ(shipped.name, "tapered_nose_car");
  const PlanProblem p = gap_problem(profile, 3, 14.5);
  ASSERT_TRUE(validate_problem(*gap_map(), p, gap_options()).ok()) << validate_problem(*gap_map(), p, gap_options()).message;
  std::vector<PlanSolutionEvent> solutions;
  std::mutex mu;
  const PlanResult r = plan(gap_map(), p, gap_options(), [&](const PlanSolutionEvent& e) {
    std::lock_guard<std::mutex> lock(mu);
    solutions.push_back(e);
  });
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
  ASSERT_FALSE(solutions.empty());
  for (const PlanSolutionEvent& e : solutions) EXPECT_EQ(validate_solution(gap_map(), p, e), "") << "solution " << e.sequence;
}

}  // namespace
}  // namespace bigha
