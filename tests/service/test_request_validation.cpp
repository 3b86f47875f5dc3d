// The daemon's boundary check (service/request_validation.cpp, issue 14): every wire option reaches
// the core's PlanOptions, an all-zero request keeps its meaning (forward IGHA*, the daemon's schedule,
// 5 levels), a budget of 0 means up to the daemon's limit, an enum value the daemon does not know is
// refused by name, and problem errors carry the core's code.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <variant>

#include "bigha/core/map_generator.hpp"
#include "config_loader.hpp"
#include "request_validation.hpp"

namespace bigha::service {
namespace {

struct Fixture {
  DaemonConfig config = parse_config(default_config_text(), "<embedded>");
  MapStore maps{MapStoreLimits{}};
  VehicleProfiles vehicles{config, "", "<embedded>"};
  Fixture() { maps.install(MapSnapshot::build(generate_city_map(7), "city")); }
};

wire::PlanRequest city_request() {
  const DemoProblem demo = city_demo_problem(7);
  wire::PlanRequest r;
  r.request_id("r1");
  r.model("kinematic_car");
  r.start(demo.start);
  r.goal(demo.goal);
  wire::GoalTolerance t;
  t.along_track_m(2), t.cross_track_m(2), t.heading_rad(0.2), t.speed_mps(1e9);
  r.tolerance(t);
  r.map_id("city");
  return r;
}

const ValidatedRequest& accepted(const std::variant<ValidatedRequest, Rejection>& v) {
  if (const auto* bad = std::get_if<Rejection>(&v)) ADD_FAILURE() << bad->message;
  static const ValidatedRequest none;
  const auto* ok = std::get_if<ValidatedRequest>(&v);
  return ok ? *ok : none;
}

TEST(RequestValidation, AllZeroOptionsKeepTheirOldMeaningAndBudgetsOfZeroGetTheLimits) {
  Fixture f;
  const auto v = validate_request(city_request(), f.maps, f.vehicles, f.config);
  const PlanOptions& o = accepted(v).options;
  EXPECT_EQ(o.planner, PlannerKind::kForward);
  EXPECT_EQ(o.schedule, Schedule::kThreads);  // SCHEDULE_DAEMON_CHOICE
  EXPECT_EQ(o.variant, SearchVariant::kIgha);
  EXPECT_EQ(o.num_levels, 5);
  EXPECT_EQ(o.hysteresis, 0);
  EXPECT_EQ(o.max_expansions_per_direction, f.config.limits().max_expansions());
  EXPECT_EQ(o.max_expansions_total, f.config.limits().max_expansions());
  EXPECT_EQ(o.deadline_ms, f.config.limits().max_deadline_ms());
}

TEST(RequestValidation, EveryOptionReachesThePlanner) {
  Fixture f;
  wire::PlanRequest r = city_request();
  wire::PlanRequestOptions& w = r.options();
  w.planner(wire::PLANNER_BACKWARD);
  w.schedule(wire::SCHEDULE_LOCKSTEP);
  w.variant(wire::VARIANT_HASTAR);
  w.fixed_level(3);
  w.levels(4);
  w.hysteresis(12);
  w.lcr({2.0, 2.0, 1.0});
  w.near_meet(wire::NEAR_MEET_PAPER);
  w.goal_samples(5);
  w.seed(99);
  w.heuristic(wire::HEURISTIC_OBSTACLE);
  r.budget().max_expansions_per_direction(1234);
  r.budget().max_expansions_total(2345);
  r.budget().deadline_ms(456);
  const auto v = validate_request(r, f.maps, f.vehicles, f.config);
  const PlanOptions& o = accepted(v).options;
  EXPECT_EQ(o.planner, PlannerKind::kBackward);
  EXPECT_EQ(o.schedule, Schedule::kLockstep);
  EXPECT_EQ(o.variant, SearchVariant::kHybridAStar);
  EXPECT_EQ(o.fixed_level, 3);
  EXPECT_EQ(o.num_levels, 4);
  EXPECT_EQ(o.hysteresis, 12);
  EXPECT_EQ(o.lcr, (std::vector<double>{2.0, 2.0, 1.0}));
  EXPECT_EQ(o.near_meet, NearMeetMode::kPaper);
  EXPECT_EQ(o.goal_samples, 5);
  EXPECT_EQ(o.seed, 99u);
  EXPECT_EQ(o.heuristic, HeuristicKind::kObstacle);
  EXPECT_EQ(o.max_expansions_per_direction, 1234u);
  EXPECT_EQ(o.max_expansions_total, 2345u);
  EXPECT_EQ(o.deadline_ms, 456);
}

TEST(RequestValidation, WhatTheDaemonCannotHonourIsRefusedByName) {
  Fixture f;
  auto refusal = [&](const std::function<void(wire::PlanRequest&)>& spoil) {
    wire::PlanRequest r = city_request();
    spoil(r);
    const auto v = validate_request(r, f.maps, f.vehicles, f.config);
    const auto* bad = std::get_if<Rejection>(&v);
    return bad ? *bad : Rejection{wire::ERROR_NONE, "accepted"};
  };
  Rejection e = refusal([](wire::PlanRequest& r) { r.options().planner(static_cast<wire::PlannerKind>(7)); });
  EXPECT_EQ(e.code, wire::INVALID_REQUEST);
  EXPECT_NE(e.message.find("options.planner"), std::string::npos) << e.message;
  e = refusal([](wire::PlanRequest& r) { r.options().schedule(static_cast<wire::ScheduleKind>(3)); });
  EXPECT_NE(e.message.find("options.schedule"), std::string::npos) << e.message;
  e = refusal([](wire::PlanRequest& r) { r.options().variant(static_cast<wire::VariantKind>(3)); });
  EXPECT_NE(e.message.find("options.variant"), std::string::npos) << e.message;
  e = refusal([](wire::PlanRequest& r) { r.options().heuristic(static_cast<wire::HeuristicKind>(2)); });
  EXPECT_NE(e.message.find("options.heuristic"), std::string::npos) << e.message;
  e = refusal([&](wire::PlanRequest& r) { r.budget().max_expansions_total(f.config.limits().max_expansions() + 1); });
  EXPECT_EQ(e.code, wire::INVALID_REQUEST);
  EXPECT_NE(e.message.find("budget.max_expansions_total"), std::string::npos) << e.message;
  // The core's checks, with the core's codes.
  e = refusal([](wire::PlanRequest& r) { r.options().levels(17); });
  EXPECT_EQ(e.code, wire::INVALID_OPTION);
  EXPECT_NE(e.message.find("num_levels"), std::string::npos) << e.message;
  e = refusal([](wire::PlanRequest& r) { r.options().variant(wire::VARIANT_HASTAR), r.options().planner(wire::PLANNER_BIDIRECTIONAL); });
  EXPECT_EQ(e.code, wire::INVALID_OPTION);
  e = refusal([](wire::PlanRequest& r) { r.options().goal_samples(-1); });
  EXPECT_EQ(e.code, wire::INVALID_OPTION);
  e = refusal([](wire::PlanRequest& r) { r.tolerance().heading_rad(0); });
  EXPECT_EQ(e.code, wire::INVALID_TOLERANCE);
  e = refusal([](wire::PlanRequest& r) { r.start({1.0, 2.0}); });
  EXPECT_EQ(e.code, wire::INVALID_STATE);
  e = refusal([](wire::PlanRequest& r) {
    std::vector<double> start = r.start();
    start[2] = 1e300;  // a heading of 1e300 rad: accepted and planned before issue 28
    r.start(start);
  });
  EXPECT_EQ(e.code, wire::INVALID_STATE);
  EXPECT_NE(e.message.find("start theta = 1e+300 rad"), std::string::npos) << e.message;
  e = refusal([](wire::PlanRequest& r) { r.start({-5.0, 2.0, 0.0}); });
  EXPECT_EQ(e.code, wire::START_OUTSIDE_MAP);
  EXPECT_NE(e.message.find(" m "), std::string::npos) << "units: " << e.message;
  e = refusal([](wire::PlanRequest& r) { r.model("submarine"); });
  EXPECT_EQ(e.code, wire::UNKNOWN_MODEL);
}

// A request names one of the daemon's profiles: it plans with the profile's model, footprint and
// parameters; a footprint of its own overrides the profile's; an unknown name and a profile of
// another model are refused with their own codes, naming the profile.
TEST(RequestValidation, AVehicleProfileGivesItsModelFootprintAndParameters) {
  Fixture f;
  wire::PlanRequest r = city_request();
  r.vehicle("long_wheelbase_car");
  const auto checked = validate_request(r, f.maps, f.vehicles, f.config);
  const ValidatedRequest& v = accepted(checked);
  const VehicleProfile* profile = f.vehicles.find("long_wheelbase_car");
  ASSERT_NE(profile, nullptr);
  EXPECT_EQ(v.problem.model, "kinematic_car");
  EXPECT_EQ(v.problem.footprint.length_m, 6.5);
  EXPECT_EQ(v.problem.footprint.width_m, 2.2);
  ASSERT_TRUE(v.problem.vehicle.has_value());
  EXPECT_EQ(std::get<KinematicCarParams>(*v.problem.vehicle).wheelbase_m, 5.2);
  EXPECT_TRUE(*v.problem.vehicle == profile->params);

  r.model("");  // empty: the profile's model
  const auto empty_model = validate_request(r, f.maps, f.vehicles, f.config);
  EXPECT_EQ(accepted(empty_model).problem.model, "kinematic_car");
  wire::VehicleFootprint fp;
  fp.length_m(3.0), fp.width_m(1.5);
  r.footprint(fp);
  const auto own_checked = validate_request(r, f.maps, f.vehicles, f.config);
  const ValidatedRequest& own = accepted(own_checked);
  EXPECT_EQ(own.problem.footprint.length_m, 3.0);
  EXPECT_EQ(own.problem.footprint.width_m, 1.5);
  EXPECT_EQ(std::get<KinematicCarParams>(*own.problem.vehicle).wheelbase_m, 5.2);

  // Without a vehicle nothing changes: the model's defaults.
  const auto plain_checked = validate_request(city_request(), f.maps, f.vehicles, f.config);
  const ValidatedRequest& plain = accepted(plain_checked);
  EXPECT_FALSE(plain.problem.vehicle.has_value());
  EXPECT_EQ(plain.problem.footprint.length_m, Footprint{}.length_m);
}

// A polygon footprint travels as its vertices (either order); with length_m or width_m as well, or
// not convex, it is refused naming the field.
TEST(RequestValidation, APolygonFootprintTravelsAndABadOneIsRefused) {
  Fixture f;
  auto with_polygon = [](std::vector<std::pair<double, double>> vertices) {
    wire::PlanRequest r = city_request();
    for (const auto& [x, y] : vertices) {
      wire::FootprintVertex v;
      v.x_m(x), v.y_m(y);
      r.footprint().polygon().push_back(v);
    }
    return r;
  };
  // Clockwise: normalised to counter-clockwise, with its bounding box's extents.
  const auto checked = validate_request(with_polygon({{-1.0, 0.8}, {2.0, 0.8}, {2.6, 0.0}, {2.0, -0.8}, {-1.0, -0.8}}),
                                        f.maps, f.vehicles, f.config);
  const Footprint& fp = accepted(checked).problem.footprint;
  ASSERT_EQ(fp.polygon_m.size(), 5u);
  EXPECT_DOUBLE_EQ(fp.length_m, 3.6);
  EXPECT_DOUBLE_EQ(fp.width_m, 1.6);
  double area2 = 0;  // twice the signed area: positive for counter-clockwise
  for (std::size_t i = 0; i < fp.polygon_m.size(); ++i) {
    const auto& a = fp.polygon_m[i];
    const auto& b = fp.polygon_m[(i + 1) % fp.polygon_m.size()];
    area2 += a[0] * b[1] - a[1] * b[0];
  }
  EXPECT_GT(area2, 0);

  auto refusal = [&](const wire::PlanRequest& r) {
    const auto v = validate_request(r, f.maps, f.vehicles, f.config);
    const auto* bad = std::get_if<Rejection>(&v);
    return bad ? *bad : Rejection{wire::ERROR_NONE, "accepted"};
  };
  wire::PlanRequest both = with_polygon({{-1, -1}, {1, -1}, {0, 1}});
  both.footprint().length_m(2.0);
  Rejection e = refusal(both);
  EXPECT_EQ(e.code, wire::INVALID_FOOTPRINT);
  EXPECT_NE(e.message.find("a polygon and length_m, width_m both given"), std::string::npos) << e.message;
  e = refusal(with_polygon({{-1, -1}, {1, -1}, {0, -0.5}, {1, 1}, {-1, 1}}));  // a notch: not convex
  EXPECT_EQ(e.code, wire::INVALID_FOOTPRINT);
  EXPECT_NE(e.message.find("polygon_m"), std::string::npos) << e.message;
  e = refusal(with_polygon({{-1, -1}, {1, -1}}));
  EXPECT_EQ(e.code, wire::INVALID_FOOTPRINT);
  e = refusal(with_polygon({{-1, -1}, {std::nan(""), -1}, {0, 1}}));
  EXPECT_EQ(e.code, wire::INVALID_FOOTPRINT);
}

TEST(RequestValidation, UnknownOrMismatchedVehicleProfilesAreRefusedWithTheirCodes) {
  Fixture f;
  wire::PlanRequest r = city_request();
  r.vehicle("submarine");
  auto v = validate_request(r, f.maps, f.vehicles, f.config);
  ASSERT_TRUE(std::holds_alternative<Rejection>(v));
  EXPECT_EQ(std::get<Rejection>(v).code, wire::UNKNOWN_VEHICLE);
  EXPECT_NE(std::get<Rejection>(v).message.find("no vehicle profile 'submarine' (it has: hovercraft, kinematic_car"),
            std::string::npos)
      << std::get<Rejection>(v).message;
  r.vehicle("hovercraft");  // a hovercraft profile for a kinematic car request
  v = validate_request(r, f.maps, f.vehicles, f.config);
  ASSERT_TRUE(std::holds_alternative<Rejection>(v));
  EXPECT_EQ(std::get<Rejection>(v).code, wire::INVALID_VEHICLE);
  EXPECT_NE(std::get<Rejection>(v).message.find("'hovercraft' is a hovercraft profile, the request's model is kinematic_car"),
            std::string::npos)
      << std::get<Rejection>(v).message;
  f.config.mutable_limits()->set_max_id_length(16);  // the wire holds 64: a configuration may lower it
  r.vehicle(std::string(17, 'v'));
  v = validate_request(r, f.maps, f.vehicles, f.config);
  ASSERT_TRUE(std::holds_alternative<Rejection>(v));
  EXPECT_EQ(std::get<Rejection>(v).code, wire::INVALID_REQUEST);
}

}  // namespace
}  // namespace bigha::service
