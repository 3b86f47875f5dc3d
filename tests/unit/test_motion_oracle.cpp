// The motion rule against an independent oracle (issue 26; motion_oracle.hpp: poses at most 1 mm of
// footprint motion apart, exact rectangle-against-cell overlaps).
//   - Every emitted path of random problems on Berlin_0_1024 (0.1 m), Milan_0_256 read at 0.4 m, race-2
//     and the hovercraft on Berlin, Bi-IGHA* lockstep in exact and paper mode (every step of every
//     piece: edges, connections and the paper mode's bridges) and forward IGHA*: no overlap deeper
//     than 1e-6 m anywhere along the motion.
//   - Random edges from states near obstacles: every edge the models accept is free by the oracle;
//     the edges they refuse that the oracle calls free (false refusals) are counted and bounded.
//   - The case that overlapped by 1.67 mm before the motion rule (issue 26's report).
//   - The same for a polygon footprint (issue 27): paths of the kinematic and kinodynamic cars,
//     the kinematic car's edges.
#include <gtest/gtest.h>

#include <cstdio>
#include <mutex>
#include <random>

#include "../../bench/problem_sampler.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/planner.hpp"
#include "motion_oracle.hpp"
#include "real_maps.hpp"

namespace bigha {
namespace {

using testing::berlin;
using testing::MotionOracle;

constexpr double kDeepestAllowedM = 1e-6;

// States the edge study starts from. Under AddressSanitizer (some 15x slower here) fewer: that stage
// checks memory; the Release suite checks the geometry with all of them.
#if defined(__SANITIZE_ADDRESS__)
#define BIGHA_ORACLE_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BIGHA_ORACLE_UNDER_ASAN 1
#endif
#endif
#ifdef BIGHA_ORACLE_UNDER_ASAN
constexpr int kEdgeStates = 40;
#else
constexpr int kEdgeStates = 400;
#endif

const MapSnapshotPtr& milan_04() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(testing::data("street/Milan_0_256.map"), 0.4), "milan-0.4");
  return m;
}

MotionOracle::Pose pose_of(const std::vector<double>& s) { return {s[0], s[1], s[2]}; }

// The deepest overlap along the motion from path state a to b (dt seconds apart) of `kind`.
double step_depth(MotionOracle& oracle, const std::string& model, PieceKind kind, const std::vector<double>& a,
                  const std::vector<double>& b, double dt, int& unreproduced) {
  const MotionOracle::Pose pa = pose_of(a), pb = pose_of(b);
  const double dtheta = angle_diff(b[2], a[2]);
  if (kind == PieceKind::kBridge || model == "hovercraft") return oracle.drift_depth(pa, pb, dtheta);
  double k = 0, ds_out = 0, ds_back = 0;
  if (model == "kinodynamic_car") {
    const double ds = 0.5 * (a[3] + b[3]) * dt;
    k = std::abs(ds) > 1e-12 ? dtheta / ds : 0.0;
    ds_out = ds;
    if (a[3] * b[3] < 0) {  // on to v = 0 and back
      ds_out = 0.5 * a[3] * (dt * a[3] / (a[3] - b[3]));
      ds_back = ds - ds_out;
    }
  } else {  // the kinematic car: the arc whose chord points along the mid-step heading
    const double mid = a[2] + 0.5 * dtheta;
    const double along = std::cos(mid) * (b[0] - a[0]) + std::sin(mid) * (b[1] - a[1]);
    const double half = 0.5 * dtheta;
    ds_out = std::abs(half) > 1e-12 ? along * half / std::sin(half) : along;
    k = std::abs(ds_out) > 1e-12 ? dtheta / ds_out : 0.0;
  }
  const MotionOracle::Pose end = MotionOracle::arc_pose(pa, k, ds_out + ds_back);
  if (!(std::hypot(end.x - pb.x, end.y - pb.y) <= 1e-6 && std::abs(angle_diff(end.theta, pb.theta)) <= 1e-6)) ++unreproduced;
  return oracle.arc_depth(pa, k, ds_out, ds_back);
}

struct Tally {
  long paths = 0, steps = 0, overlaps = 0, unreproduced = 0;
  double deepest = -1;
};

// Every step of every solution of plan(map, p, o).
void check_paths(const MapSnapshotPtr& map, const PlanProblem& p, const PlanOptions& o, Tally& t, MotionOracle& oracle) {
  std::mutex mu;
  std::vector<PlanSolutionEvent> events;
  const PlanResult r = plan(map, p, o, [&](const PlanSolutionEvent& e) {
    std::lock_guard<std::mutex> lock(mu);
    events.push_back(e);
  });
  ASSERT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
  for (const PlanSolutionEvent& e : events) {
    ++t.paths;
    int unreproduced = 0;
    for (const PathPiece& piece : e.pieces) {
      for (uint32_t i = piece.first; i < piece.last; ++i) {
        const double d = step_depth(oracle, p.model, piece.kind, e.path[i], e.path[i + 1], e.times_s[i + 1] - e.times_s[i],
                                    unreproduced);
        ++t.steps;
        t.deepest = std::max(t.deepest, d);
        if (d > kDeepestAllowedM) {
          ++t.overlaps;
          ADD_FAILURE() << p.model << " " << to_string(o.near_meet) << " solution " << e.sequence << ": the step from state "
                        << i << " overlaps an obstacle by " << d << " m";
        }
      }
    }
    t.unreproduced += unreproduced;
  }
}

// Problems whose start and goal lie near obstacles (centre clearance below R + 1 m), where paths
// pass close to them.
std::vector<PlanProblem> problems(const MapSnapshotPtr& map, const std::string& model, int count, uint64_t seed,
                                  double min_m, double max_m, const Footprint& footprint) {
  std::mt19937_64 rng(seed);
  const FastCollisionChecker fast(map, footprint);
  const double near_m = footprint.circumscribed_radius_m() + 1.0;
  auto near = [&](const std::vector<double>& s) { return map->clearance.clearance_m(s[0], s[1]) <= near_m; };
  std::vector<PlanProblem> out;
  while (static_cast<int>(out.size()) < count) {
    PlanProblem p;
    p.model = model;
    p.footprint = footprint;
    p.start = bench::sample_free_state(rng, fast, model, near);
    p.goal = bench::sample_free_state(rng, fast, model, near);
    if (model == "kinodynamic_car") p.tolerance.speed_mps = 1.0;
    if (model == "hovercraft") p.tolerance.speed_mps = 2.0, p.tolerance.heading_rad = kPi;
    const double d = std::hypot(p.goal[0] - p.start[0], p.goal[1] - p.start[1]);
    if (d >= min_m && d <= max_m && validate_problem(*map, p, PlanOptions{}).ok()) out.push_back(p);
  }
  return out;
}

void paths_are_free(const char* name, const MapSnapshotPtr& map, const std::string& model, uint64_t seed, double min_m,
                    double max_m, uint64_t budget, const Footprint& footprint = {}) {
  MotionOracle oracle(map->grid, footprint);
  Tally t;
  for (const PlanProblem& p : problems(map, model, 4, seed, min_m, max_m, footprint)) {
    for (const auto& [planner, mode] : {std::pair{PlannerKind::kBidirectional, NearMeetMode::kExact},
                                        {PlannerKind::kBidirectional, NearMeetMode::kPaper},
                                        {PlannerKind::kForward, NearMeetMode::kExact}}) {
      PlanOptions o;
      o.planner = planner;
      o.near_meet = mode;
      o.max_expansions_per_direction = budget;
      check_paths(map, p, o, t, oracle);
    }
  }
  std::printf("%s %s: %ld paths, %ld steps, %ld dense poses, %ld overlaps deeper than 1e-6 m (deepest %.3g m)\n", name,
              model.c_str(), t.paths, t.steps, oracle.poses(), t.overlaps, t.deepest);
  EXPECT_GT(t.paths, 0);
  EXPECT_EQ(t.overlaps, 0);
  EXPECT_EQ(t.unreproduced, 0) << "steps the oracle's motion does not lead from one state to the next";
}

TEST(MotionOracle, BerlinKinematicCarPathsNeverOverlap) { paths_are_free("Berlin_0_1024", berlin(), "kinematic_car", 21, 15, 40, 5000); }
TEST(MotionOracle, Milan04KinematicCarPathsNeverOverlap) { paths_are_free("Milan_0_256@0.4m", milan_04(), "kinematic_car", 22, 15, 40, 5000); }
TEST(MotionOracle, Race2KinodynamicCarPathsNeverOverlap) { paths_are_free("race-2", testing::race2(), "kinodynamic_car", 23, 10, 25, 3000); }
TEST(MotionOracle, BerlinHovercraftPathsNeverOverlap) { paths_are_free("Berlin_0_1024", berlin(), "hovercraft", 24, 6, 12, 3000); }

// Issue 26's case: solution 0 overlapped an obstacle cell by 1.67 mm between t = 21.19 and 21.24 s.
TEST(MotionOracle, TheReportedNearMeetCaseIsFree) {
  PlanProblem p;
  p.start = {24.520, 63.485, 2.812};
  p.goal = {58.633, 41.240, 2.991};
  PlanOptions o;
  o.max_expansions_per_direction = 20000;
  MotionOracle oracle(berlin()->grid, Footprint{});
  Tally t;
  check_paths(berlin(), p, o, t, oracle);
  std::printf("reported case: %ld paths, %ld steps, deepest %.3g m\n", t.paths, t.steps, t.deepest);
  EXPECT_GT(t.paths, 0);
  EXPECT_EQ(t.overlaps, 0);
}

// Random edges from free states near obstacles: what the model accepts is free by the oracle, and
// the refusals the oracle calls free are counted. A refusal stands for an edge whose motion the
// oracle calls free (every step) with every state within the model's other limits.
template <class M, class Limits>
void edges_against_oracle(const char* name, const M& model, const MapSnapshotPtr& map, Limits&& within_limits,
                          double max_false_share, int states = kEdgeStates) {
  const Footprint& footprint = model.checker().footprint();
  MotionOracle oracle(map->grid, footprint);
  std::mt19937_64 rng(31);
  const FastCollisionChecker fast(map, footprint);
  const double near_m = footprint.circumscribed_radius_m() + 1.0;
  long accepted = 0, refused = 0, false_refusals = 0, overlaps = 0;
  int unreproduced = 0;
  std::vector<typename M::State> samples;
  const std::string model_name(M::kName);
  for (int n = 0; n < states;) {
    const std::vector<double> v = bench::sample_free_state(rng, fast, model_name);
    if (map->clearance.clearance_m(v[0], v[1]) > near_m) continue;
    ++n;
    typename M::State s{};
    std::copy(v.begin(), v.end(), s.begin());
    if constexpr (M::kDim == 6) {  // the hovercraft: a random velocity within its limits
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      s[3] = 3.0 * u(rng), s[4] = 3.0 * u(rng), s[5] = 1.0 * u(rng);
    }
    for (int c = 0; c < model.num_controls(); ++c) {
      for (Direction dir : {Direction::kForward, Direction::kBackward}) {
        typename M::State out;
        const bool ok = model.propagate(s, c, dir, out) < std::numeric_limits<double>::infinity();
        samples.assign(1, s);
        model.edge_samples(s, c, dir, samples);
        if (dir == Direction::kBackward) std::reverse(samples.begin(), samples.end());  // real-time order
        double deepest = -1;
        bool limits = true;
        for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
          const std::vector<double> a(samples[i].begin(), samples[i].end()), b(samples[i + 1].begin(), samples[i + 1].end());
          deepest = std::max(deepest, step_depth(oracle, model_name, PieceKind::kEdge, a, b, model.edge_step_duration_s(c),
                                                 unreproduced));
          limits = limits && within_limits(samples[i + 1]);
        }
        if (ok) {
          ++accepted;
          if (deepest > kDeepestAllowedM) {
            ++overlaps;
            ADD_FAILURE() << name << ": an accepted edge overlaps by " << deepest << " m (control " << c << ")";
          }
        } else {
          ++refused;
          false_refusals += limits && deepest <= 0;
        }
      }
    }
  }
  std::printf("%s: %ld edges accepted (%ld overlap), %ld refused, of which %ld free by the oracle (%.2f%%); %ld dense poses\n",
              name, accepted, overlaps, refused, false_refusals, 100.0 * false_refusals / std::max(1L, refused), oracle.poses());
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);
  EXPECT_EQ(overlaps, 0);
  EXPECT_EQ(unreproduced, 0);
  EXPECT_LE(false_refusals, max_false_share * refused) << "the motion rule refuses too much that is free";
}

// A model on `map` for its edges alone: start and goal are any free state.
std::vector<double> free_state(const MapSnapshotPtr& map, const std::string& model) {
  std::mt19937_64 rng(5);
  return bench::sample_free_state(rng, FastCollisionChecker(map, Footprint{}), model);
}
KinematicCar car_on(const MapSnapshotPtr& map, const Footprint& footprint = {}) {
  const std::vector<double> s = free_state(map, "kinematic_car");
  return KinematicCar(map, footprint, {s[0], s[1], s[2]}, {s[0], s[1], s[2]}, GoalTolerance{});
}

// Polygon footprints (issue 27): a car drawn from its rear axle with a tapered nose, so the
// footprint's box is off the state's origin and its edge normals are not the heading's axes.
Footprint tapered_car() {
  Footprint f;
  f.polygon_m = {{-1.0, -0.85}, {2.7, -0.85}, {3.4, -0.4}, {3.4, 0.4}, {2.7, 0.85}, {-1.0, 0.85}};
  return f;
}
TEST(MotionOracle, BerlinKinematicCarPolygonPathsNeverOverlap) {
  paths_are_free("Berlin_0_1024, tapered polygon", berlin(), "kinematic_car", 25, 15, 40, 2000, tapered_car());
}
TEST(MotionOracle, Race2KinodynamicCarPolygonPathsNeverOverlap) {
  paths_are_free("race-2, tapered polygon", testing::race2(), "kinodynamic_car", 26, 10, 25, 3000, tapered_car());
}
TEST(MotionOracle, KinematicCarPolygonEdgesNearObstacles) {
  auto any = [](const KinematicCar::State&) { return true; };
  edges_against_oracle("kinematic car, tapered polygon, Berlin_0_1024", car_on(berlin(), tapered_car()), berlin(), any, 0.05,
                       kEdgeStates / 4);
}

TEST(MotionOracle, KinematicCarEdgesNearObstacles) {
  auto any = [](const KinematicCar::State&) { return true; };
  edges_against_oracle("kinematic car, Berlin_0_1024", car_on(berlin()), berlin(), any, 0.05);
  edges_against_oracle("kinematic car, Milan_0_256@0.4m", car_on(milan_04()), milan_04(), any, 0.05);
}

TEST(MotionOracle, HovercraftEdgesNearObstacles) {
  const std::vector<double> s = free_state(berlin(), "hovercraft");
  const Hovercraft craft(berlin(), Footprint{}, {s[0], s[1], s[2], 0, 0, 0}, {s[0], s[1], s[2], 0, 0, 0}, GoalTolerance{});
  const HovercraftParams& p = craft.params();
  auto within = [&](const Hovercraft::State& x) {
    return x[3] * x[3] + x[4] * x[4] <= p.max_speed_mps * p.max_speed_mps && std::abs(x[5]) <= p.max_yaw_rate_radps;
  };
  edges_against_oracle("hovercraft, Berlin_0_1024", craft, berlin(), within, 0.05);
}

}  // namespace
}  // namespace bigha
