// The one world frame (REP 103): maps placed as ROS map_server places them, obstacles where Nav2 has
// them, headings counter-clockwise, pictures north up, and GridMap's world <-> cell transform exact.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "bigha/core/angles.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/core/render.hpp"
#include "map_test_files.hpp"

namespace bigha {
namespace {

using namespace bigha::test;
using ::testing::HasSubstr;
using FrameTest = MapFileTest;

// The map of issue 13: 80 x 60 pixels at 0.1 m, free (254) except a 30 x 20 pixel obstacle in the
// image's top-left corner. With origin (-2, -1) Nav2 puts the obstacle at x in [-2, 1], y in [3, 5].
constexpr int kWidthPx = 80, kHeightPx = 60;
std::string top_left_obstacle_pixels() {
  std::string pixels(static_cast<std::size_t>(kWidthPx) * kHeightPx, '\xfe');
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 30; ++col) pixels[static_cast<std::size_t>(row) * kWidthPx + col] = '\0';
  return pixels;
}

std::string ros_yaml(double ox, double oy) {
  return "image: asym.pgm\nresolution: 0.1\norigin: [" + std::to_string(ox) + ", " + std::to_string(oy) +
         ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

// Plans a kinematic car from start to goal; the status and, when refused, the reason.
PlanResult plan_car(const GridMap& grid, std::vector<double> start, std::vector<double> goal) {
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = std::move(start);
  p.goal = std::move(goal);
  p.tolerance = GoalTolerance{0.5, 0.5, 0.3};
  PlanOptions o;
  o.max_expansions_per_direction = 20000;
  return plan(MapSnapshot::build(grid), p, o);
}

// Checks the map against Nav2's placement of the obstacle, with the world shifted by (ox, oy).
void expect_nav2_placement(const GridMap& map, double ox, double oy) {
  // Obstacle cells: x in [ox, ox + 3), y in [oy + 4, oy + 6); the rest free.
  EXPECT_FALSE(map.is_free_point(ox + 0.05, oy + 5.95));  // the image's top-left pixel
  EXPECT_FALSE(map.is_free_point(ox + 2.95, oy + 4.05));
  EXPECT_TRUE(map.is_free_point(ox + 3.05, oy + 4.05));
  EXPECT_TRUE(map.is_free_point(ox + 2.95, oy + 3.95));
  EXPECT_TRUE(map.is_free_point(ox + 0.05, oy + 0.05));   // the image's bottom-left pixel
  // A start inside the obstacle is refused as in collision; one in the free space below it plans.
  const PlanResult inside = plan_car(map, {ox + 1.5, oy + 5.0, 0.0}, {ox + 6.0, oy + 2.0, 0.0});
  EXPECT_EQ(inside.status, PlanStatus::kInvalidInput);
  EXPECT_THAT(inside.message, HasSubstr("in collision"));
  const PlanResult below = plan_car(map, {ox + 1.5, oy + 2.0, 0.0}, {ox + 6.0, oy + 2.0, 0.0});
  EXPECT_EQ(below.status, PlanStatus::kSolved) << below.message;
}

TEST_F(FrameTest, RosMapPlacesTheObstacleWhereNav2Does) {
  write("asym.pgm", pgm(kWidthPx, kHeightPx, top_left_obstacle_pixels()));
  const GridMap map = load_ros_map(write("asym.yaml", ros_yaml(-2.0, -1.0)));
  EXPECT_DOUBLE_EQ(map.origin_x_m, -2.0);
  EXPECT_DOUBLE_EQ(map.origin_y_m, -1.0);
  expect_nav2_placement(map, -2.0, -1.0);
  // The issue's own coordinates: Nav2's obstacle spans x in [-2, 1], y in [3, 5].
  EXPECT_FALSE(map.is_free_point(-0.5, 4.0));
  EXPECT_TRUE(map.is_free_point(-0.5, 1.0));
}

TEST_F(FrameTest, PngAndMovingAiMapsHaveTheirLowerLeftCornerAtTheOrigin) {
  RgbImage picture(kWidthPx, kHeightPx, {254, 254, 254});
  picture.fill_rect(0, 0, 30, 20, {0, 0, 0});
  const std::string png = (dir_ / "asym.png").string();
  picture.write_png(png);
  std::string movingai = "type octile\nheight 60\nwidth 80\nmap\n";
  for (int row = 0; row < kHeightPx; ++row) movingai += std::string(30, row < 20 ? '@' : '.') + std::string(50, '.') + "\n";
  for (const std::string& path : {png, write("asym.map", movingai)}) {
    SCOPED_TRACE(path);
    const GridMap map = load_map(path, 0.1);
    EXPECT_DOUBLE_EQ(map.origin_x_m, 0.0);
    EXPECT_DOUBLE_EQ(map.origin_y_m, 0.0);
    expect_nav2_placement(map, 0.0, 0.0);
  }
}

TEST_F(FrameTest, OriginOffsetsMoveEverythingByExactlyTheOffset) {
  write("asym.pgm", pgm(kWidthPx, kHeightPx, top_left_obstacle_pixels()));
  const GridMap base = load_ros_map(write("a.yaml", ros_yaml(0.0, 0.0)));
  for (const auto& [ox, oy] : {std::pair{-2.0, -1.0}, std::pair{10.5, -7.25}, std::pair{-1000.0, 250.0}}) {
    SCOPED_TRACE(ox);
    const GridMap moved = load_ros_map(write("b.yaml", ros_yaml(ox, oy)));
    EXPECT_EQ(moved.traversability, base.traversability);
    for (int r = 0; r < base.height; ++r) {
      for (int c = 0; c < base.width; ++c) {
        ASSERT_EQ(moved.col_of(base.x_of(c) + ox), c);
        ASSERT_EQ(moved.row_of(base.y_of(r) + oy), r);
        ASSERT_NEAR(moved.x_of(c), base.x_of(c) + ox, 1e-9);
        ASSERT_NEAR(moved.y_of(r), base.y_of(r) + oy, 1e-9);
      }
    }
    expect_nav2_placement(moved, ox, oy);
  }
}

TEST(Frame, HeadingPlusHalfPiDrivesNorthAndLeftTurnsAreCounterClockwise) {
  GridMap g;
  g.width = g.height = 200;
  g.resolution_m = 0.1;
  g.traversability.assign(200 * 200, 255);
  const MapSnapshotPtr map = MapSnapshot::build(g);
  const KinematicCar::State s{10, 6, kPi / 2};
  const KinematicCar car(map, Footprint{}, s, {10, 15, kPi / 2}, GoalTolerance{});
  bool straight_north = false, left_turn_west = false;
  for (int c = 0; c < car.num_controls(); ++c) {
    KinematicCar::State out{};
    if (!std::isfinite(car.propagate(s, c, Direction::kForward, out)) || out[1] <= s[1]) continue;  // reversing
    straight_north = straight_north || (std::abs(out[0] - s[0]) < 1e-9 && out[1] > s[1] + 1.0);
    // Turning left (counter-clockwise, heading growing) while facing north moves the car west.
    if (angle_diff(out[2], s[2]) > 0.1) {
      EXPECT_LT(out[0], s[0]) << "control " << c;
      left_turn_west = true;
    }
  }
  EXPECT_TRUE(straight_north);
  EXPECT_TRUE(left_turn_west);

  // On the picture north is up: the car's heading tick runs towards smaller picture rows.
  RgbImage picture = render_map(g, 200);
  const MapToPixel& m = picture.map_to_pixel();
  EXPECT_LT(m.y_px(s[1] + std::sin(s[2])), m.y_px(s[1]));
  EXPECT_NEAR(m.x_px(s[0] + std::cos(s[2])), m.x_px(s[0]), 1e-9);
}

TEST(Frame, WorldCellWorldRoundTrip) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double resolutions[] = {1e-3, 0.05, 0.1, 0.37, 1.0, 10.0};
  for (const double res : resolutions) {
    for (const auto& [w, h] : {std::pair{1, 1}, std::pair{7, 3}, std::pair{257, 256}, std::pair{1023, 1}}) {
      GridMap g;
      g.width = w;
      g.height = h;
      g.resolution_m = res;
      g.origin_x_m = (unit(rng) - 0.5) * 2000.0;
      g.origin_y_m = (unit(rng) - 0.5) * 2000.0;
      for (int k = 0; k < 200; ++k) {
        const int c = static_cast<int>(unit(rng) * w), r = static_cast<int>(unit(rng) * h);
        // A point well inside cell (c, r) (away from its edges, where rounding may go either way).
        const double x = g.origin_x_m + (c + 0.01 + 0.98 * unit(rng)) * res;
        const double y = g.origin_y_m + (r + 0.01 + 0.98 * unit(rng)) * res;
        ASSERT_TRUE(g.contains(x, y));
        ASSERT_EQ(g.col_of(x), c) << res << " " << w << "x" << h;
        ASSERT_EQ(g.row_of(y), r) << res << " " << w << "x" << h;
        // Back to the world: the cell's centre lies within half a cell of the point.
        ASSERT_LE(std::abs(g.x_of(c) - x), 0.5 * res);
        ASSERT_LE(std::abs(g.y_of(r) - y), 0.5 * res);
        // And the centre maps to the same cell again.
        ASSERT_EQ(g.col_of(g.x_of(c)), c);
        ASSERT_EQ(g.row_of(g.y_of(r)), r);
        // Picture rows run the other way.
        ASSERT_EQ(g.row_of_image_row(g.image_row_of(r)), r);
        ASSERT_EQ(g.image_row_of(0), h - 1);
      }
    }
  }
}

// The IGHA* authors' Berlin_0_1024 cases (shared/data/README.md), converted once from their image frame
// (y' = 102.4 m - y, theta' = -theta). Best costs measured in the image frame, before the change of
// frame, with `bigha plan --tolerance 2,2,0.2` (lockstep, 50000 expansions per direction) on the issue-11
// branch (commit 64cccce: drivable paths with true costs): 95.000000 and 67.396598 m. (On main 1ba5ad4,
// whose bridges were charged a lower bound, they were 93.614266 and 65.860857 m.) With the sound
// motion rule (issue 26: swept hulls instead of sampled sub-poses, which had let a path through 1.6 mm
// of an obstacle) the second is 67.500000 m: the search refuses motions it had wrongly accepted.
struct AuthorsCase {
  std::vector<double> image_start, image_goal, start, goal;
  double cost_before_m;
};
const AuthorsCase kBerlinCases[] = {
    {{94.5, 19.5, 2.828}, {38.7, 81.6, 0.632}, {94.5, 82.9, -2.828}, {38.7, 20.8, -0.632}, 95.000000},
    {{17.6, 72.0, 0.940}, {40.3, 16.9, 1.091}, {17.6, 30.4, -0.940}, {40.3, 85.5, -1.091}, 67.500000},
};

double berlin_cost(const MapSnapshotPtr& map, const std::vector<double>& start, const std::vector<double>& goal) {
  PlanProblem p;
  p.model = "kinematic_car";
  p.start = start;
  p.goal = goal;
  p.tolerance = GoalTolerance{2.0, 2.0, 0.2};
  const PlanResult r = plan(map, p, PlanOptions{});
  EXPECT_EQ(r.status, PlanStatus::kSolved) << r.message;
  return r.best ? r.best->cost : 0.0;
}

TEST(Frame, ConvertedAuthorsBerlinCasesKeepTheirBestCost) {
  GridMap grid = load_map(std::string(BIGHA_DATA_DIR) + "/maps/street/Berlin_0_1024.map", 0.1);
  ASSERT_DOUBLE_EQ(grid.height_m(), 102.4);
  const MapSnapshotPtr berlin = MapSnapshot::build(grid);
  // The grid as main loaded it (file row 0 first) is this grid with its rows flipped: the authors'
  // image-frame states on it are main's computation.
  for (int top = 0, bottom = grid.height - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(grid.traversability.begin() + grid.index(0, top), grid.traversability.begin() + grid.index(0, top + 1),
                     grid.traversability.begin() + grid.index(0, bottom));
  }
  const MapSnapshotPtr image_frame = MapSnapshot::build(std::move(grid));
  for (const AuthorsCase& c : kBerlinCases) {
    SCOPED_TRACE(c.cost_before_m);
    // The same physical problem in both frames: the same best cost. Not to the bit: the search's
    // cells (4 m at level 0, counted from y = 0) do not mirror onto themselves across 102.4 m, so
    // the anytime search may take another course (measured before the motion rule: 95.000 and
    // 67.500 m against 67.397 in the image frame, 0.0% and +0.15%; with it both frames agree). The
    // image-frame run on the flipped grid is the old computation itself: it must match to the digit.
    const double image = berlin_cost(image_frame, c.image_start, c.image_goal);
    const double converted = berlin_cost(berlin, c.start, c.goal);
    std::printf("authors' Berlin case: before %.6f m, image frame now %.6f m, converted (REP 103) %.6f m\n",
                c.cost_before_m, image, converted);
    EXPECT_NEAR(image, c.cost_before_m, 1e-5);
    EXPECT_NEAR(converted, c.cost_before_m, 0.02 * c.cost_before_m);
  }
}

}  // namespace
}  // namespace bigha
