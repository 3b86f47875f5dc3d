// The simulator's pieces without a daemon: path classification, following the model's own
// trajectory, bridges, braking, the full-map checks, the window and goal projection.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <filesystem>

#include "bigha/core/angles.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "mission.hpp"
#include "vehicle.hpp"
#include "window.hpp"

namespace bigha::closed_loop {
namespace {

constexpr Footprint kCar{2.6, 1.6};
const GoalTolerance kAnyPose{2.0, 2.0, kPi, 20.0};

// A flat 40 m x 40 m map at 0.1 m/cell, free but for an optional block of cells.
MapSnapshotPtr flat_map(int block_col0 = -1, int block_col1 = -1) {
  GridMap g;
  g.width = g.height = 400;
  g.resolution_m = 0.1;
  g.traversability.assign(static_cast<std::size_t>(g.width) * g.height, 255);
  g.elevation_m.assign(g.traversability.size(), 50.0f);
  for (int r = 0; r < g.height; ++r)
    for (int c = std::max(0, block_col0); c < block_col1; ++c) g.traversability[g.index(c, r)] = 0;
  return MapSnapshot::build(std::move(g));
}

KinodynamicCar car_on(const MapSnapshotPtr& map) {
  const KinodynamicCar::State s{20, 20, 0, 0};
  return KinodynamicCar(map, kCar, s, s, kAnyPose);
}

// The states of consecutive edges of the model from `s` (every integration step) with their times.
void drive_edges(const KinodynamicCar& car, CarState s, const std::vector<int>& controls,
                 std::vector<std::vector<double>>& path, std::vector<double>& times) {
  path.push_back({s[0], s[1], s[2], s[3]});
  times.push_back(0.0);
  for (int c : controls) {
    std::vector<KinodynamicCar::State> samples;
    car.edge_samples(s, c, Direction::kForward, samples);
    for (const auto& x : samples) {
      path.push_back({x[0], x[1], x[2], x[3]});
      times.push_back(times.back() + car.params().dt_s);
    }
    s = samples.back();
  }
}

TEST(ClosedLoopVehicle, ModelEdgesAreRecognisedAndFollowedExactly) {
  const MapSnapshotPtr map = flat_map();
  const KinodynamicCar car = car_on(map);
  std::vector<std::vector<double>> path;
  std::vector<double> times;
  const int accelerate_left = 4 * 3 + 2;  // steer +25 degrees, +5 m/s^2
  drive_edges(car, {10, 20, 0, 1.0}, {accelerate_left, 7}, path, times);
  const Trajectory t = classify_path(car, path, times);
  for (std::size_t i = 1; i < t.control.size(); ++i) ASSERT_NE(t.control[i], Trajectory::kBridge) << "segment " << i;
  EXPECT_EQ(t.control[1], accelerate_left);
  EXPECT_EQ(t.control.back(), 7);

  Vehicle v(car, t.states.front(), BridgePolicy::kInterpolate);
  v.follow(t);
  // 0.04 s lands inside the first integration step: the exact arc, not a straight interpolation.
  const TickMotion m = v.advance(0.04);
  EXPECT_EQ(m.violation, Violation::kNone);
  const CarState expected = integrate(t.states[0], car.curvature(accelerate_left), 5.0, 0.04);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(v.state()[k], expected[k], 1e-12);
  EXPECT_NEAR(v.state()[3], 1.2, 1e-12);
  // Twelve more ticks (0.52 s in all) pass the first edge's end, a path state, on the way.
  for (int k = 0; k < 12; ++k) ASSERT_EQ(v.advance(0.04).violation, Violation::kNone);
  const CarState at = integrate(t.states[10], car.curvature(7), car.acceleration(7), 0.02);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(v.state()[k], at[k], 1e-6);
}

// An exact connection's steps hold controls between the model's discrete ones: recognised as
// connection steps (not bridges) and driven exactly, also inside a step.
TEST(ClosedLoopVehicle, ConnectionStepsAreRecognisedAndFollowedExactly) {
  const MapSnapshotPtr map = flat_map();
  const KinodynamicCar car = car_on(map);
  const KinodynamicCar::State u{10, 20, 0.1, 3.0};
  KinodynamicCar::State v = u;
  for (int i = 0; i < 8; ++i) v = car.steer_step(v, {0.07, 1.3, 0.05}, Direction::kForward);
  const auto c = car.connect(u, v, Direction::kForward, 1e9);
  ASSERT_TRUE(c.has_value());
  std::vector<std::vector<double>> path;
  std::vector<double> times = {0.0};
  for (std::size_t i = 0; i < c->states.size(); ++i) {
    path.push_back({c->states[i][0], c->states[i][1], c->states[i][2], c->states[i][3]});
    if (i > 0) times.push_back(times.back() + c->steers[i - 1].dt_s);
  }
  const Trajectory t = classify_path(car, path, times);
  for (std::size_t i = 1; i < t.control.size(); ++i) {
    ASSERT_EQ(t.control[i], Trajectory::kConnection) << "segment " << i;
    EXPECT_NEAR(t.curvature[i], c->steers[i - 1].curvature, 1e-9);
    EXPECT_NEAR(t.accel[i], c->steers[i - 1].accel_mps2, 1e-9);
  }
  EXPECT_EQ(first_undrivable_bridge_s(car, t), INFINITY);
  Vehicle veh(car, t.states.front(), BridgePolicy::kDrivable);
  veh.follow(t);
  const double tau = 0.6 * c->steers[0].dt_s;
  ASSERT_EQ(veh.advance(tau).violation, Violation::kNone);
  const CarState expected = integrate(t.states[0], c->steers[0].curvature, c->steers[0].accel_mps2, tau);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(veh.state()[k], expected[k], 1e-12);
}

TEST(ClosedLoopVehicle, BridgesAreFoundAndUndrivableOnesRefusedUnderTheDrivablePolicy) {
  const MapSnapshotPtr map = flat_map();
  const KinodynamicCar car = car_on(map);
  // A straight edge at 4 m/s, then a 1 m bridge that turns the car by 1 rad in 0.2 s.
  std::vector<std::vector<double>> path;
  std::vector<double> times;
  drive_edges(car, {10, 20, 0, 4.0}, {7}, path, times);
  const std::vector<double> last = path.back();
  path.push_back({last[0] + 1.0, last[1], 1.0, 4.0});
  times.push_back(times.back() + 0.2);
  const Trajectory t = classify_path(car, path, times);
  EXPECT_EQ(t.control.back(), Trajectory::kBridge);
  EXPECT_NEAR(first_undrivable_bridge_s(car, t), 0.5, 1e-12);

  Vehicle follows(car, t.states.front(), BridgePolicy::kInterpolate);
  follows.follow(t);
  TickMotion m;
  int bridges = 0, undrivable = 0;
  for (int k = 0; k < 14; ++k) {  // to 0.56 s: 0.06 s into the bridge
    m = follows.advance(0.04);
    bridges += m.bridges;
    undrivable += m.undrivable_bridges;
  }
  EXPECT_EQ(bridges, 1);
  EXPECT_EQ(undrivable, 1);
  EXPECT_NEAR(follows.state()[2], 0.3, 1e-9);  // 30% of the bridge's turn

  Vehicle refuses(car, t.states.front(), BridgePolicy::kDrivable);
  refuses.follow(t);
  for (int k = 0; k < 14; ++k) m = refuses.advance(0.04);
  EXPECT_TRUE(m.braking);
  EXPECT_NEAR(refuses.state()[2], 0.0, 1e-9);  // it did not turn
  EXPECT_LT(refuses.state()[3], 4.0);
}

TEST(ClosedLoopVehicle, BrakesToAStandWhenThePlanRunsOutAndCollisionsEndTheRide) {
  const MapSnapshotPtr map = flat_map(/*block_col0=*/200, /*block_col1=*/210);  // a wall at x = 20..21 m
  const KinodynamicCar car = car_on(map);
  Vehicle v(car, {10, 20, 0, 5.0}, BridgePolicy::kInterpolate);
  TickMotion m;
  for (int k = 0; k < 50 && v.state()[3] > 0; ++k) m = v.advance(0.04);
  EXPECT_EQ(v.state()[3], 0.0);
  EXPECT_NEAR(v.state()[0], 10 + 5.0 * 5.0 / (2 * 5.0), 1e-6);  // v^2 / 2a at 5 m/s^2
  EXPECT_EQ(m.violation, Violation::kNone);

  Vehicle crashes(car, {15, 20, 0, 9.0}, BridgePolicy::kInterpolate);
  for (int k = 0; k < 50 && m.violation == Violation::kNone; ++k) m = crashes.advance(0.04);
  EXPECT_EQ(m.violation, Violation::kCollision);
  EXPECT_LT(crashes.state()[0], 20.0);
}

TEST(ClosedLoopWindow, CopiesTheFullMapsCellsAroundTheVehicleWithItsOrigin) {
  GridMap full;
  full.width = 100;
  full.height = 80;
  full.resolution_m = 0.5;
  full.origin_x_m = 3.0;
  full.traversability.resize(static_cast<std::size_t>(full.width) * full.height);
  full.elevation_m.resize(full.traversability.size());
  for (int r = 0; r < full.height; ++r) {
    for (int c = 0; c < full.width; ++c) {
      full.traversability[full.index(c, r)] = static_cast<uint8_t>(1 + (c + r) % 250);
      full.elevation_m[full.index(c, r)] = static_cast<float>(c + 1000 * r);
    }
  }
  const GridMap w = robot_window(full, 3.0 + 2.2, 30.2, 10.0);  // 20 x 20 cells around cell (4, 60)
  ASSERT_EQ(w.width, 20);
  ASSERT_EQ(w.height, 20);
  EXPECT_DOUBLE_EQ(w.origin_x_m, 3.0 - 6 * 0.5);
  EXPECT_DOUBLE_EQ(w.origin_y_m, 50 * 0.5);
  for (int r = 0; r < w.height; ++r) {
    for (int c = 0; c < w.width; ++c) {
      const int fc = full.col_of(w.x_of(c)), fr = full.row_of(w.y_of(r));
      const std::size_t i = w.index(c, r);
      if (full.in_bounds(fc, fr)) {
        ASSERT_EQ(w.traversability[i], full.traversability[full.index(fc, fr)]) << c << "," << r;
        ASSERT_EQ(w.elevation_m[i], full.elevation_m[full.index(fc, fr)]);
      } else {
        ASSERT_EQ(w.traversability[i], 0) << "outside the map is obstacle";
        ASSERT_EQ(w.elevation_m[i], full.elevation_m[full.index(std::clamp(fc, 0, 99), std::clamp(fr, 0, 79))]);
      }
    }
  }
  EXPECT_THROW(robot_window(full, 5, 5, 0.0), std::invalid_argument);
}

TEST(ClosedLoopWindow, GoalsOutsideTheWindowAreProjectedTowardsTheWaypoint) {
  const MapSnapshotPtr map = flat_map(/*block_col0=*/300, /*block_col1=*/330);  // a wall at x = 30..33 m
  const KinodynamicCar car = car_on(map);
  const CarState vehicle{15, 20, 0, 2};
  const GridMap w = robot_window(map->grid, vehicle[0], vehicle[1], 20.0);  // x, y in [5, 25)
  const CarState inside{20, 22, 0.5, 3};
  auto g = window_goal(car, w, vehicle, inside, 2.5, 3.0);
  ASSERT_TRUE(g);
  EXPECT_FALSE(g->projected);
  EXPECT_EQ(g->state, inside);
  // Straight east, beyond the window: the point 2.5 m inside its east edge, facing the waypoint.
  g = window_goal(car, w, vehicle, {38, 20, 0, 3}, 2.5, 3.0);
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->projected);
  EXPECT_NEAR(g->state[0], 22.5, 1e-9);
  EXPECT_NEAR(g->state[1], 20.0, 1e-9);
  EXPECT_NEAR(g->state[2], 0.0, 1e-9);
  EXPECT_TRUE(car.is_valid({g->state[0], g->state[1], g->state[2], g->state[3]}));
}

// The stored missions (converted once to REP 103) stand on race-2 as loaded now: every start and
// waypoint is a valid state of the car on the full map, and each waypoint is one leg of 12 to 40 m.
TEST(ClosedLoopMissions, StoredMissionsStandOnRace2) {
  const std::string race2 = std::string(BIGHA_DATA_DIR) + "/maps/offroad/race-2.npy";
  if (!std::filesystem::exists(race2)) GTEST_SKIP() << race2 << " not found";
  const MapSnapshotPtr map = MapSnapshot::build(load_map(race2, 0.1), "race-2");
  const KinodynamicCar car = car_on(map);
  for (const char* file : {"race-2_study.csv", "race-2_smoke.csv"}) {
    SCOPED_TRACE(file);
    const std::vector<Mission> missions = read_missions_file(std::string(BIGHA_MISSIONS_DIR) + "/" + file);
    EXPECT_EQ(missions.size(), std::string(file) == "race-2_study.csv" ? 15u : 1u);
    for (const Mission& m : missions) {
      EXPECT_TRUE(car.is_valid(m.start)) << "mission " << m.index << " start";
      CarState prev = m.start;
      for (const CarState& w : m.waypoints) {
        EXPECT_TRUE(car.is_valid(w)) << "mission " << m.index;
        const double leg = std::hypot(w[0] - prev[0], w[1] - prev[1]);
        EXPECT_GE(leg, 12.0 - 1e-9);
        EXPECT_LE(leg, 40.0 + 1e-9);
        prev = w;
      }
    }
  }
}

}  // namespace
}  // namespace bigha::closed_loop
