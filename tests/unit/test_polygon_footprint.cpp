// Convex polygon footprints (issue 27): the one footprint check and its messages, the helpers, the
// fast check against FCL's exact one and against the independent separating-axis depth of
// motion_oracle.hpp on Berlin_0_1024, the rectangle given as a polygon against the rectangle, the
// motion rule against the dense oracle, and the renderer drawing one (a profile with a polygon
// planning a valid path: test_vehicle_profile.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/edge_collision.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/core/render.hpp"
#include "model_fixtures.hpp"
#include "motion_oracle.hpp"
#include "real_maps.hpp"

namespace bigha {
namespace {

using testing::berlin;
using testing::MotionOracle;

#if defined(__SANITIZE_ADDRESS__)
#define BIGHA_POLYGON_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BIGHA_POLYGON_UNDER_ASAN 1
#endif
#endif
// Poses compared with FCL. Under AddressSanitizer (some 15x slower) fewer: that stage checks memory;
// the Release suite checks the geometry with all of them.
#ifdef BIGHA_POLYGON_UNDER_ASAN
constexpr int kFclPoses = 10000;
constexpr int kEqualPoses = 20000;
constexpr int kOracleMotions = 300;
#else
constexpr int kFclPoses = 100000;
constexpr int kEqualPoses = 200000;
constexpr int kOracleMotions = 800;
#endif

// A car 4.4 m long drawn from its rear axle (the state's origin, 1 m ahead of the rear bumper) with
// a tapered nose: the bounding box is off the origin.
Footprint tapered_car() {
  Footprint f;
  f.polygon_m = {{-1.0, -0.85}, {2.7, -0.85}, {3.4, -0.4}, {3.4, 0.4}, {2.7, 0.85}, {-1.0, 0.85}};
  return f;
}
// An irregular pentagon whose origin lies outside it, given clockwise.
Footprint offset_pentagon() {
  Footprint f;
  f.polygon_m = {{0.3, 0.2}, {0.5, 1.6}, {1.9, 1.9}, {2.6, 0.9}, {1.6, 0.1}};
  return f;
}

Footprint rectangle_as_polygon(const Footprint& r) {
  Footprint f;
  const double hl = 0.5 * r.length_m, hw = 0.5 * r.width_m;
  f.polygon_m = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
  return f;
}

std::string problem_text(const Footprint& f) {
  const auto e = footprint_problem(f);
  return e ? e->text() : "(accepted)";
}

// --- The check, its messages and the helpers -----------------------------------------------------

TEST(PolygonFootprint, InvalidPolygonsAreRefusedNamingTheField) {
  struct Case {
    std::vector<std::array<double, 2>> polygon;
    const char* message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::array<double, 2>> seventeen;
  for (int i = 0; i < 17; ++i) seventeen.push_back({std::cos(i * kTwoPi / 17), std::sin(i * kTwoPi / 17)});
  const Case cases[] = {
      {{{0, 0}, {1, 0}}, "polygon_m: has 2 vertices; a footprint polygon needs 3 to 16 (u, v) vertices, metres"},
      {seventeen, "polygon_m: has 17 vertices; a footprint polygon needs 3 to 16"},
      {{{0, 0}, {2, 0}, {1, 0.3}, {2, 1}, {0, 1}}, "polygon_m[2]: (1, 0.3) m makes the outline non-convex"},
      {{{0, 0}, {nan, 0}, {0, 1}}, "polygon_m[1]: (nan, 0) m is not a pair of finite numbers"},
      {{{0, 0}, {1, std::numeric_limits<double>::infinity()}, {0, 1}}, "polygon_m[1]: (1, inf) m is not a pair of finite numbers"},
      {{{0, 0}, {1, 0}, {2, 0}, {1, 1}}, "polygon_m[1]: (1, 0) m lies on the line through its neighbours (0, 0) m and (2, 0) m"},
      {{{0, 0}, {1, 0}, {2, 0}}, "polygon_m: encloses no area: its vertices lie on one line"},
      {{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, "polygon_m[2]: repeats polygon_m[1] (1, 0) m"},
      {{{0, 0}, {200, 0}, {0, 1}}, "polygon_m[1]: (200, 0) m lies more than 100 m from the state's origin"},
      {{{0, 0}, {0.005, 0}, {0, 0.005}}, "polygon_m: the bounding box's extent along the heading (u) must be 0.01..100 m, got 0.005 m"},
      {{{0, 0}, {20, 0}, {0, 0.1}}, "polygon_m: the bounding box's 20 m x 0.1 m: neither extent may be more than 100 times the other"},
      // A pentagram: every turn goes the same way, but the outline goes round twice.
      {{{1, 0}, {-0.809, 0.588}, {0.309, -0.951}, {0.309, 0.951}, {-0.809, -0.588}}, "polygon_m: goes round more than once"},
  };
  for (const Case& c : cases) {
    Footprint f;
    f.polygon_m = c.polygon;
    EXPECT_NE(problem_text(f).find(c.message), std::string::npos) << "got: " << problem_text(f) << "\nwant: " << c.message;
    Footprint g = f;
    EXPECT_TRUE(normalize_footprint(g).has_value());
    ASSERT_EQ(g.polygon_m.size(), f.polygon_m.size());
    EXPECT_EQ(std::memcmp(g.polygon_m.data(), f.polygon_m.data(), f.polygon_m.size() * sizeof f.polygon_m[0]), 0)
        << "a refused polygon is left as it was";
    EXPECT_THROW(FastCollisionChecker(berlin(), f), std::invalid_argument);
    EXPECT_THROW(ExactCollisionChecker(berlin(), f), std::invalid_argument);
  }
  // The rectangle's rule, by the same function.
  EXPECT_EQ(problem_text(Footprint{0.0, 1.0}), "length_m: must be 0.01..100 m, got 0 m");
  EXPECT_EQ(problem_text(Footprint{2.0, 200.0}), "width_m: must be 0.01..100 m, got 200 m");
  EXPECT_EQ(problem_text(Footprint{}), "(accepted)");
}

TEST(PolygonFootprint, ClockwiseIsNormalisedNotRefused) {
  Footprint cw = offset_pentagon();  // clockwise
  ASSERT_EQ(problem_text(cw), "(accepted)");
  const auto given = cw.polygon_m;
  ASSERT_FALSE(normalize_footprint(cw).has_value());
  const std::vector<std::array<double, 2>> reversed_given(given.rbegin(), given.rend());
  EXPECT_EQ(cw.polygon_m, reversed_given);
  // Counter-clockwise is kept as given, and normalising twice changes nothing.
  Footprint ccw = tapered_car();
  const auto before = ccw.polygon_m;
  ASSERT_FALSE(normalize_footprint(ccw).has_value());
  EXPECT_EQ(ccw.polygon_m, before);
  // length_m and width_m: the bounding box's extents.
  EXPECT_DOUBLE_EQ(ccw.length_m, 4.4);
  EXPECT_DOUBLE_EQ(ccw.width_m, 1.7);
  EXPECT_DOUBLE_EQ(cw.length_m, 2.3);
  EXPECT_DOUBLE_EQ(cw.width_m, 1.8);
  // Both orders give the same answers.
  Footprint reversed = tapered_car();
  std::reverse(reversed.polygon_m.begin(), reversed.polygon_m.end());
  const FastCollisionChecker a(berlin(), tapered_car()), b(berlin(), reversed);
  EXPECT_EQ(a.footprint().polygon_m, b.footprint().polygon_m);
}

TEST(PolygonFootprint, RadiiAndBoundingBox) {
  const Footprint car = tapered_car();
  EXPECT_DOUBLE_EQ(car.circumscribed_radius_m(), std::hypot(3.4, 0.4));
  EXPECT_DOUBLE_EQ(car.inscribed_radius_m(), 0.85);  // the sides; the rear is 1 m away
  const FootprintBox box = car.bounding_box_m();
  EXPECT_EQ(box.u_min_m, -1.0);
  EXPECT_EQ(box.u_max_m, 3.4);
  EXPECT_EQ(box.v_min_m, -0.85);
  EXPECT_EQ(box.v_max_m, 0.85);
  // The nose's slanted edges: the distance of the origin from the line through (2.7, 0.85), (3.4, 0.4).
  Footprint nose;
  nose.polygon_m = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  EXPECT_DOUBLE_EQ(nose.inscribed_radius_m(), 1.0);
  nose.polygon_m = {{-1, -1}, {1, 0}, {-1, 1}};  // a triangle: the slanted edges are 1/sqrt(5) m away
  EXPECT_NEAR(nose.inscribed_radius_m(), 1 / std::sqrt(5.0), 1e-15);
  EXPECT_EQ(offset_pentagon().inscribed_radius_m(), 0.0);  // the origin is outside it
  EXPECT_DOUBLE_EQ(offset_pentagon().circumscribed_radius_m(), std::hypot(2.6, 0.9));
  // The rectangle's helpers are today's.
  const Footprint r;
  EXPECT_DOUBLE_EQ(r.inscribed_radius_m(), 0.8);
  EXPECT_DOUBLE_EQ(r.circumscribed_radius_m(), 0.5 * std::hypot(2.6, 1.6));
  EXPECT_EQ(r.bounding_box_m().u_max_m, 1.3);
  EXPECT_EQ(r.bounding_box_m().v_min_m, -0.8);
}

TEST(PolygonFootprint, PlannerRefusesAnInvalidPolygonWithItsMessage) {
  PlanProblem p;
  p.start = {94.5, 82.9, -2.828};
  p.goal = {38.7, 20.8, -0.632};
  p.footprint.polygon_m = {{0, 0}, {2, 0}, {1, 0.3}, {2, 1}, {0, 1}};
  const PlanError e = validate_problem(*berlin(), p, PlanOptions{});
  EXPECT_EQ(e.code, PlanErrorCode::kInvalidFootprint);
  EXPECT_EQ(e.message.find("footprint polygon_m[2]: (1, 0.3) m makes the outline non-convex"), 0u) << e.message;
  p.footprint = tapered_car();
  EXPECT_TRUE(validate_problem(*berlin(), p, PlanOptions{}).ok()) << validate_problem(*berlin(), p, PlanOptions{}).message;
}

// --- The fast check against FCL and against the independent depth ----------------------------------

// Poses whose footprint's edge passes near an obstacle: centres 0.3 to 1 times the footprint's
// reach, plus 1 m, from an obstacle cell with a free 4-neighbour; a tenth straddle the map border.
std::vector<MotionOracle::Pose> poses_near_obstacles(const GridMap& grid, double reach_m, int count, uint64_t seed) {
  std::vector<std::pair<int, int>> boundary;
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) {
      if (grid.is_free_cell(c, r)) continue;
      if (grid.is_free_cell(c - 1, r) || grid.is_free_cell(c + 1, r) || grid.is_free_cell(c, r - 1) || grid.is_free_cell(c, r + 1))
        boundary.emplace_back(c, r);
    }
  }
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
  std::vector<MotionOracle::Pose> poses;
  for (int i = 0; i < count; ++i) {
    if (i % 10 == 9) {  // the map's border
      const double along = uniform(0, grid.width_m()), in = uniform(-0.5, reach_m);
      const double theta = uniform(-kPi, kPi);
      switch (i % 4) {
        case 0: poses.push_back({in, along, theta}); break;
        case 1: poses.push_back({grid.width_m() - in, along, theta}); break;
        case 2: poses.push_back({along, in, theta}); break;
        default: poses.push_back({along, grid.height_m() - in, theta}); break;
      }
      continue;
    }
    const auto [c, r] = boundary[rng() % boundary.size()];
    const double d = uniform(0.3 * reach_m, reach_m + 1.0), phi = uniform(-kPi, kPi);
    poses.push_back({grid.x_of(c) + d * std::cos(phi), grid.y_of(r) + d * std::sin(phi), uniform(-kPi, kPi)});
  }
  return poses;
}

// A disagreement is allowed only at a pose that touches: the independent overlap depth (the
// smallest overlap over the separating axes, metres) within 1e-9 m of zero. The fast check must
// also agree with that depth's sign everywhere else (free exactly when depth <= 0).
constexpr double kTouchingM = 1e-9;

struct Agreement {
  long poses = 0, free = 0;
  long fast_free_fcl_not = 0, fcl_free_fast_not = 0;  // disagreements with FCL, touching poses only
  long untouching_disagreements = 0;                  // disagreements with FCL away from touching: must be 0
  long fast_vs_depth = 0;                             // fast's answer against the depth's sign (|depth| > 1e-9)
};

void compare_with_fcl(const char* name, const Footprint& footprint, int count, uint64_t seed) {
  const MapSnapshotPtr& map = berlin();
  const FastCollisionChecker fast(map, footprint);
  const ExactCollisionChecker exact(map, footprint);
  MotionOracle oracle(map->grid, footprint);
  Agreement a;
  for (const MotionOracle::Pose& p : poses_near_obstacles(map->grid, footprint.circumscribed_radius_m(), count, seed)) {
    ++a.poses;
    const bool f = fast.is_free(p.x, p.y, p.theta), e = exact.is_free(p.x, p.y, p.theta);
    // Centres outside the map are refused by both checkers (a state must lie in the map).
    const bool centre_in = map->grid.contains(p.x, p.y);
    const double depth = centre_in ? oracle.pose_depth_at(p) : 1.0;
    const bool touching = std::abs(depth) <= kTouchingM;
    a.free += f;
    if (f != e) {
      (f ? a.fast_free_fcl_not : a.fcl_free_fast_not) += 1;
      if (!touching) {
        ++a.untouching_disagreements;
        if (a.untouching_disagreements <= 5)
          ADD_FAILURE() << name << ": fast " << f << ", FCL " << e << " at " << p.x << ", " << p.y << ", " << p.theta << " (depth "
                        << depth << " m)";
      }
    }
    if (!touching && f != (depth <= 0)) {
      ++a.fast_vs_depth;
      if (a.fast_vs_depth <= 5)
        ADD_FAILURE() << name << ": fast " << f << " but depth " << depth << " m at " << p.x << ", " << p.y << ", " << p.theta;
    }
  }
  std::printf("[polygon] %s: %ld poses near obstacles, %ld free; disagreements with FCL at touching poses: fast free %ld, "
              "FCL free %ld; elsewhere %ld; fast against the depth's sign %ld\n",
              name, a.poses, a.free, a.fast_free_fcl_not, a.fcl_free_fast_not, a.untouching_disagreements, a.fast_vs_depth);
  EXPECT_EQ(a.untouching_disagreements, 0);
  EXPECT_EQ(a.fast_vs_depth, 0);
  EXPECT_LE(a.fast_free_fcl_not + a.fcl_free_fast_not, a.poses / 10000) << "touching poses are rare in random draws";
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GT(a.free, a.poses / 10);
  EXPECT_GT(a.poses - a.free, a.poses / 10);
}

TEST(PolygonFootprint, FastAgreesWithFclNearObstaclesOnBerlin) {
  compare_with_fcl("tapered car", tapered_car(), kFclPoses, 2701);
  compare_with_fcl("offset pentagon (origin outside)", offset_pentagon(), kFclPoses / 4, 2702);
}

// The rectangle as a 4-vertex polygon takes the polygon code path (its own hierarchy, separating
// axes and hull), and must give the rectangle's answers.
TEST(PolygonFootprint, TheRectangleAsAPolygonAnswersAsTheRectangle) {
  const MapSnapshotPtr& map = berlin();
  for (const Footprint& r : {Footprint{}, Footprint{4.8, 1.9}, Footprint{0.9, 1.5}}) {
    const FastCollisionChecker rect(map, r), poly(map, rectangle_as_polygon(r));
    std::mt19937_64 rng(2703);
    auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
    long poses = 0, pose_differs = 0, motions = 0, motion_differs = 0, free_motions = 0;
    for (const MotionOracle::Pose& p : poses_near_obstacles(map->grid, r.circumscribed_radius_m(), kEqualPoses, 2704)) {
      ++poses;
      pose_differs += rect.is_free(p.x, p.y, p.theta) != poly.is_free(p.x, p.y, p.theta);
      // A motion from this pose: up to 0.6 m and 0.3 rad, bend up to 5 mm.
      const double th_b = p.theta + uniform(-0.3, 0.3), step = uniform(0, 0.6), dir = p.theta + uniform(-0.5, 0.5);
      const PlanarPose a{p.x, p.y, std::cos(p.theta), std::sin(p.theta)};
      const PlanarPose b{p.x + step * std::cos(dir), p.y + step * std::sin(dir), std::cos(th_b), std::sin(th_b)};
      const double bend = uniform(0, 0.005);
      const bool m = rect.motion_free(a, b, bend);
      ++motions;
      free_motions += m;
      motion_differs += m != poly.motion_free(a, b, bend);
    }
    std::printf("[polygon] rectangle %g x %g m as a polygon: %ld poses (%ld differ), %ld motions (%ld free, %ld differ)\n",
                r.length_m, r.width_m, poses, pose_differs, motions, free_motions, motion_differs);
    EXPECT_EQ(pose_differs, 0);
    EXPECT_EQ(motion_differs, 0);
    EXPECT_GT(free_motions, motions / 50);
    EXPECT_LT(free_motions, motions - motions / 50);
  }
}

// The motion rule for a polygon, against the dense oracle: straight drifts turning at a constant
// rate from poses near obstacles; every motion called free is free all along it.
TEST(PolygonFootprint, MotionsCalledFreeAreFreeByTheOracle) {
  const MapSnapshotPtr& map = berlin();
  for (const Footprint& f : {tapered_car(), offset_pentagon()}) {
    const FastCollisionChecker fast(map, f);
    MotionOracle oracle(map->grid, f);
    std::mt19937_64 rng(2705);
    auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53); };
    const double reach = f.circumscribed_radius_m();
    long free = 0, overlaps = 0, refused = 0, false_refusals = 0;
    const int count = kOracleMotions;
    for (const MotionOracle::Pose& p : poses_near_obstacles(map->grid, reach, count, 2706)) {
      const double dtheta = uniform(-0.15, 0.15), step = uniform(0, 0.25), dir = uniform(-kPi, kPi);
      const MotionOracle::Pose q{p.x + step * std::cos(dir), p.y + step * std::sin(dir), p.theta + dtheta};
      if (!map->grid.contains(p.x, p.y) || !map->grid.contains(q.x, q.y)) continue;
      // The motion rule as the models call it: the drift's bend, cut into pieces (edge_collision.hpp).
      const bool called_free = drift_free(fast, std::array<double, 3>{p.x, p.y, p.theta}, std::array<double, 3>{q.x, q.y, q.theta}, reach);
      const double depth = oracle.drift_depth(p, q, dtheta);
      if (called_free) {
        ++free;
        if (depth > 1e-6) {
          ++overlaps;
          ADD_FAILURE() << "a motion called free overlaps by " << depth << " m from " << p.x << ", " << p.y << ", " << p.theta;
        }
      } else {
        ++refused;
        false_refusals += depth <= 0;
      }
    }
    std::printf("[polygon] %zu-vertex polygon: %ld motions called free (%ld overlap by the oracle), %ld refused (%ld free by "
                "the oracle, %.2f%%); %ld dense poses\n",
                f.polygon_m.size(), free, overlaps, refused, false_refusals, 100.0 * false_refusals / std::max(1L, refused),
                oracle.poses());
    EXPECT_EQ(overlaps, 0);
    EXPECT_GT(free, count / 20);
    EXPECT_GT(refused, count / 20);
    EXPECT_LE(false_refusals, 0.05 * refused) << "the motion rule refuses too much that is free";
  }
}

// The polygon, not a rectangle of its bounding box, is what is checked and drawn: heading up (+y),
// the car's nose passes under the wall's corner at (8.9, 9) where its box's corner would not.
TEST(PolygonFootprint, TheTaperedNoseClearsWhereItsBoxCollides) {
  const auto map = model_test::make_map(20, 20, 0.1, {{0, 9, 8.9, 10}, {11.1, 9, 20, 10}});
  Footprint box;  // the tapered car's bounding box as a polygon
  box.polygon_m = {{-1.0, -0.85}, {3.4, -0.85}, {3.4, 0.85}, {-1.0, 0.85}};
  // At x 9.5 the wall's edge x = 8.9 is v = 0.6 to the left, where the nose reaches u 3.09: its front
  // ends at y 8.84 there, the box's at 9.15, 0.15 m into the wall.
  const double x = 9.5, y = 5.75, theta = kPi / 2;
  EXPECT_TRUE(FastCollisionChecker(map, tapered_car()).is_free(x, y, theta));
  EXPECT_TRUE(ExactCollisionChecker(map, tapered_car()).is_free(x, y, theta));
  EXPECT_FALSE(FastCollisionChecker(map, box).is_free(x, y, theta));
  EXPECT_FALSE(ExactCollisionChecker(map, box).is_free(x, y, theta));
  // 0.2 m further up the nose's slanted edge enters the wall.
  EXPECT_FALSE(FastCollisionChecker(map, tapered_car()).is_free(x, y + 0.2, theta));
  EXPECT_FALSE(ExactCollisionChecker(map, tapered_car()).is_free(x, y + 0.2, theta));

  // Drawn: the slanted edge's midpoint is on the outline, the box's corner (0.38 m away) is not.
  RgbImage img = render_map(map->grid, 400);
  const Rgb red{255, 0, 0};
  draw_footprint(img, 10, 3, 0.0, tapered_car(), red);
  const MapToPixel& m = img.map_to_pixel();
  auto reddish = [&](double px_x, double px_y) {
    const Rgb c = img.get(static_cast<int>(px_x), static_cast<int>(px_y));
    return c.r > 200 && c.g < 120 && c.b < 120;
  };
  EXPECT_TRUE(reddish(m.x_px(10 + 3.05), m.y_px(3 + 0.625)));
  EXPECT_TRUE(reddish(m.x_px(10 + 3.4), m.y_px(3 + 0.0)));
  EXPECT_FALSE(reddish(m.x_px(10 + 3.4), m.y_px(3 + 0.85)));
  EXPECT_TRUE(reddish(m.x_px(10 + 1.5), m.y_px(3 + 0.0)));  // the heading tick
}

}  // namespace
}  // namespace bigha
