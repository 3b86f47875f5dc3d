// The fast footprint check against the exact FCL oracle: the fast check may be more careful than the
// exact one, never less (zero false "free"), and not much more careful.
#include "bigha/core/collision.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"

namespace bigha {
namespace {

// Uniform draws with our own formula (std::uniform_real_distribution differs between libraries).
class Sampler {
 public:
  explicit Sampler(uint64_t seed) : engine_(seed) {}
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }

 private:
  std::mt19937_64 engine_;
};

struct Pose {
  double x, y, theta;
};

struct Agreement {
  long poses = 0;
  long exact_free = 0;
  long fast_free = 0;
  long false_free = 0;    // fast free, exact collision: must never happen
  long conservative = 0;  // fast collision, exact free: allowed, should be rare
  double exact_seconds = 0, fast_seconds = 0;
  std::vector<Pose> false_free_examples;

  double conservative_share() const { return static_cast<double>(conservative) / static_cast<double>(poses); }
  void print(const std::string& name) const {
    std::cout << "[collision] " << name << ": " << poses << " poses, exact free " << exact_free << ", fast free "
              << fast_free << ", false free " << false_free << ", more conservative " << conservative << " ("
              << 100.0 * conservative_share() << "% of poses, "
              << (exact_free ? 100.0 * conservative / exact_free : 0.0) << "% of exact-free poses); exact "
              << 1e6 * exact_seconds / poses << " us/query, fast " << 1e6 * fast_seconds / poses << " us/query\n";
  }
};

Agreement compare(const FastCollisionChecker& fast, const ExactCollisionChecker& exact, const std::vector<Pose>& poses) {
  using Clock = std::chrono::steady_clock;
  Agreement a;
  a.poses = static_cast<long>(poses.size());
  std::vector<uint8_t> fast_says(poses.size()), exact_says(poses.size());
  auto t0 = Clock::now();
  for (std::size_t i = 0; i < poses.size(); ++i) fast_says[i] = fast.is_free(poses[i].x, poses[i].y, poses[i].theta);
  auto t1 = Clock::now();
  for (std::size_t i = 0; i < poses.size(); ++i) exact_says[i] = exact.is_free(poses[i].x, poses[i].y, poses[i].theta);
  auto t2 = Clock::now();
  a.fast_seconds = std::chrono::duration<double>(t1 - t0).count();
  a.exact_seconds = std::chrono::duration<double>(t2 - t1).count();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    a.exact_free += exact_says[i];
    a.fast_free += fast_says[i];
    if (fast_says[i] && !exact_says[i]) {
      ++a.false_free;
      if (a.false_free_examples.size() < 5) a.false_free_examples.push_back(poses[i]);
    }
    a.conservative += !fast_says[i] && exact_says[i];
  }
  return a;
}

void expect_no_false_free(const Agreement& a) {
  EXPECT_EQ(a.false_free, 0);
  for (const Pose& p : a.false_free_examples) {
    ADD_FAILURE() << "fast says free, exact says collision at x " << p.x << ", y " << p.y << ", theta " << p.theta;
  }
}

class BerlinCollision : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = MapSnapshot::build(load_movingai_map(std::string(BIGHA_DATA_DIR) + "/maps/street/Berlin_0_1024.map", 0.1),
                              "Berlin_0_1024");
  }
  static void TearDownTestSuite() { map_.reset(); }
  static MapSnapshotPtr map_;
};
MapSnapshotPtr BerlinCollision::map_;

TEST_F(BerlinCollision, UniformPosesNeverFalseFree) {
  const FastCollisionChecker fast(map_, Footprint{});
  const ExactCollisionChecker exact(map_, Footprint{});
  Sampler rng(20240611);
  std::vector<Pose> poses(100000);
  for (Pose& p : poses) {
    p = {rng.uniform(0, map_->grid.width_m()), rng.uniform(0, map_->grid.height_m()), rng.uniform(-kPi, kPi)};
  }
  const Agreement a = compare(fast, exact, poses);
  a.print("uniform");
  expect_no_false_free(a);
  EXPECT_LT(a.conservative_share(), 0.05);
  // Both kinds of pose occur often enough for the comparison to mean something.
  EXPECT_GT(a.exact_free, 20000);
  EXPECT_GT(a.poses - a.exact_free, 20000);
}

TEST_F(BerlinCollision, PosesNearObstacleBoundariesNeverFalseFree) {
  const GridMap& grid = map_->grid;
  const Footprint footprint;
  const FastCollisionChecker fast(map_, footprint);
  const ExactCollisionChecker exact(map_, footprint);
  // Obstacle cells with a free 4-neighbour: where the fast check's approximations matter.
  std::vector<std::pair<int, int>> boundary;
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) {
      if (grid.is_free_cell(c, r)) continue;
      if (grid.is_free_cell(c - 1, r) || grid.is_free_cell(c + 1, r) || grid.is_free_cell(c, r - 1) ||
          grid.is_free_cell(c, r + 1)) {
        boundary.emplace_back(c, r);
      }
    }
  }
  ASSERT_GT(boundary.size(), 1000u);
  Sampler rng(7);
  const double reach = footprint.circumscribed_radius_m() + 0.5;
  std::vector<Pose> poses(120000);
  for (Pose& p : poses) {
    const auto [c, r] = boundary[rng.index(boundary.size())];
    // Centre between the inscribed radius and a bit past the circumscribed one: the footprint's edge
    // passes near this cell.
    const double d = rng.uniform(0.75 * footprint.inscribed_radius_m(), reach), phi = rng.uniform(-kPi, kPi);
    p = {grid.x_of(c) + d * std::cos(phi), grid.y_of(r) + d * std::sin(phi), rng.uniform(-kPi, kPi)};
  }
  // And poses straddling the map border.
  for (int i = 0; i < 10000; ++i) {
    const double along = rng.uniform(0, grid.width_m()), in = rng.uniform(-0.5, reach);
    switch (i % 4) {
      case 0: poses.push_back({in, along, rng.uniform(-kPi, kPi)}); break;
      case 1: poses.push_back({grid.width_m() - in, along, rng.uniform(-kPi, kPi)}); break;
      case 2: poses.push_back({along, in, rng.uniform(-kPi, kPi)}); break;
      default: poses.push_back({along, grid.height_m() - in, rng.uniform(-kPi, kPi)}); break;
    }
  }
  const Agreement a = compare(fast, exact, poses);
  a.print("near boundaries");
  expect_no_false_free(a);
  EXPECT_GT(a.exact_free, 5000);  // the biased set does hold many free poses close to obstacles
  EXPECT_LT(a.conservative_share(), 0.05);
}

TEST_F(BerlinCollision, PublishedStartsAndGoalsAreFree) {
  const FastCollisionChecker fast(map_, Footprint{});
  const ExactCollisionChecker exact(map_, Footprint{});
  for (const Pose& p : {Pose{94.5, 82.9, -2.828}, Pose{38.7, 20.8, -0.632}, Pose{17.6, 30.4, -0.940}, Pose{40.3, 85.5, -1.091}}) {
    EXPECT_TRUE(exact.is_free(p.x, p.y, p.theta)) << p.x << ", " << p.y;
    EXPECT_TRUE(fast.is_free(p.x, p.y, p.theta)) << p.x << ", " << p.y;
  }
}

// --- Small synthetic cases ------------------------------------------------------------------------

// 10 m x 10 m at 0.1 m per cell, free except one obstacle cell covering x, y in [5.0, 5.1).
MapSnapshotPtr single_obstacle_map() {
  GridMap grid;
  grid.width = 100;
  grid.height = 100;
  grid.resolution_m = 0.1;
  grid.traversability.assign(100 * 100, 255);
  grid.traversability[grid.index(50, 50)] = 0;
  return MapSnapshot::build(std::move(grid), "single");
}

class SingleObstacle : public ::testing::Test {
 protected:
  MapSnapshotPtr map_ = single_obstacle_map();
  FastCollisionChecker fast_{map_, Footprint{}};
  ExactCollisionChecker exact_{map_, Footprint{}};

  // Both checkers must call the pose colliding.
  void expect_collision(double x, double y, double theta) {
    EXPECT_FALSE(exact_.is_free(x, y, theta)) << "exact, pose " << x << ", " << y << ", " << theta;
    EXPECT_FALSE(fast_.is_free(x, y, theta)) << "fast, pose " << x << ", " << y << ", " << theta;
  }
  // The exact checker must call the pose free; the fast one may be careful but never the reverse.
  void expect_exact_free(double x, double y, double theta) {
    EXPECT_TRUE(exact_.is_free(x, y, theta)) << "exact, pose " << x << ", " << y << ", " << theta;
  }
};

TEST_F(SingleObstacle, OpenAreaIsFreeInBoth) {
  for (const double theta : {0.0, 0.3, kPi / 2, -2.5}) {
    EXPECT_TRUE(exact_.is_free(2.5, 2.5, theta));
    EXPECT_TRUE(fast_.is_free(2.5, 2.5, theta));
    EXPECT_TRUE(exact_.is_free(7.5, 7.0, theta));
    EXPECT_TRUE(fast_.is_free(7.5, 7.0, theta));
  }
}

TEST_F(SingleObstacle, OverlappingTheCellCollidesInBoth) {
  expect_collision(5.05, 5.05, 0.7);        // centred on it
  expect_collision(3.72, 5.05, 0.0);        // front edge 2 cm into the cell
  expect_collision(5.05, 3.72, kPi / 2);    // same, heading down the rows
  expect_collision(5.88, 5.05, kPi / 2);    // side edge 2 cm into the cell
  expect_collision(6.38, 5.05, kPi);        // rear edge, heading backwards
  expect_exact_free(3.67, 5.05, 0.0);       // front edge 3 cm short of it
  expect_exact_free(5.92, 5.05, kPi / 2);   // side edge 2 cm clear of it
  expect_exact_free(5.05, 6.43, -kPi / 2);  // heading up the rows, front edge 3 cm below the cell
}

TEST_F(SingleObstacle, CornerOfARotatedFootprint) {
  // At 45 degrees the front-left corner sits 1.3 m along and 0.8 m across from the centre.
  const double theta = kPi / 4, c = std::cos(theta), s = std::sin(theta);
  const double corner_x = 1.3 * c - 0.8 * s, corner_y = 1.3 * s + 0.8 * c;
  // Put the corner 2 cm inside the cell's upper-left corner (5.0, 5.0), then 5 cm outside it.
  expect_collision(5.02 - corner_x, 5.05 - corner_y, theta);
  expect_exact_free(4.95 - corner_x, 4.95 - corner_y, theta);
}

TEST_F(SingleObstacle, PartlyOutsideTheMapCollides) {
  expect_collision(0.5, 5.0, 0.0);     // rear 0.8 m past the left border
  expect_collision(1.29, 5.0, 0.0);    // rear 1 cm past it
  expect_collision(5.0, 9.3, 0.0);     // side past the bottom border
  expect_collision(9.5, 2.0, kPi / 2); // side past the right border
  expect_collision(-3.0, 5.0, 0.0);    // entirely outside
  expect_exact_free(1.31, 5.0, 0.0);   // rear 1 cm inside
  expect_exact_free(5.0 + 1.6, 0.81, 0.0);
}

TEST_F(SingleObstacle, NonFiniteIsNeverFree) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(exact_.is_free(nan, 5.0, 0.0));
  EXPECT_FALSE(exact_.is_free(2.5, 2.5, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(fast_.is_free(nan, 5.0, 0.0));
}

TEST(ExactCollision, MovableAndValidatesInput) {
  const MapSnapshotPtr map = single_obstacle_map();
  ExactCollisionChecker a(map, Footprint{});
  ExactCollisionChecker b = std::move(a);
  EXPECT_TRUE(b.is_free(2.5, 2.5, 0.0));
  EXPECT_FALSE(b.is_free(5.05, 5.05, 0.0));
  EXPECT_THROW(ExactCollisionChecker(nullptr, Footprint{}), std::invalid_argument);
  EXPECT_THROW(ExactCollisionChecker(map, Footprint{0.0, 1.0}), std::invalid_argument);
}

// After the change of frame: on a map with an origin away from (0, 0) and unknown cells, the fast
// check (distance field and obstacle mask) still never calls free what FCL calls colliding, with the
// unknown cells as obstacles and as drivable; the policy changes the answer where unknown cells are.
TEST(CollisionWithUnknownCells, FastNeverFalseFreeUnderEitherPolicy) {
  GridMap grid;
  grid.width = 160;
  grid.height = 120;
  grid.resolution_m = 0.1;
  grid.origin_x_m = -7.3;
  grid.origin_y_m = 2.25;
  grid.traversability.assign(160 * 120, 255);
  grid.unknown.assign(160 * 120, 0);
  Sampler rng(1303);
  for (int k = 0; k < 60; ++k) {  // scattered obstacle and unknown blobs
    const int c0 = static_cast<int>(rng.index(150)), r0 = static_cast<int>(rng.index(110));
    for (int r = r0; r < r0 + 6; ++r)
      for (int c = c0; c < c0 + 8; ++c) (k % 2 ? grid.unknown : grid.traversability)[grid.index(c, r)] = k % 2 ? 1 : 0;
  }
  long differs = 0;
  std::vector<Pose> poses;
  for (int i = 0; i < 20000; ++i) {
    poses.push_back({rng.uniform(grid.origin_x_m, grid.origin_x_m + grid.width_m()),
                     rng.uniform(grid.origin_y_m, grid.origin_y_m + grid.height_m()), rng.uniform(-kPi, kPi)});
  }
  std::vector<bool> free_forbidden;
  for (const bool allow : {false, true}) {
    grid.allow_unknown = allow;
    const MapSnapshotPtr map = MapSnapshot::build(grid, allow ? "allow" : "forbid");
    const FastCollisionChecker fast(map, Footprint{});
    const ExactCollisionChecker exact(map, Footprint{});
    const Agreement a = compare(fast, exact, poses);
    a.print(allow ? "unknown drivable" : "unknown as obstacle");
    EXPECT_EQ(a.false_free, 0);
    EXPECT_LT(a.conservative_share(), 0.02);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const bool free = exact.is_free(poses[i].x, poses[i].y, poses[i].theta);
      if (!allow) free_forbidden.push_back(free);
      else differs += free != free_forbidden[i];
    }
  }
  EXPECT_GT(differs, 500) << "the policy must matter for poses over unknown cells";
}

}  // namespace
}  // namespace bigha
