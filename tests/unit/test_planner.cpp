// The planner facade on the real maps: valid, collision-free (by the exact FCL check), dynamically
// consistent anytime solutions; deterministic lockstep; prompt stop; clear rejections of bad input;
// and Bi-IGHA* reaching a first solution in fewer expansions than forward IGHA* on most problems.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "../../bench/problem_sampler.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/planner.hpp"
#include "collect_solutions.hpp"
#include "real_maps.hpp"

namespace bigha {
namespace {

using testing::berlin;
using testing::data;
using testing::race2;

PlanProblem berlin_case(int i) {
  PlanProblem p;
  p.model = "kinematic_car";
  if (i == 0) {
    p.start = {94.5, 82.9, -2.828};
    p.goal = {38.7, 20.8, -0.632};
  } else {
    p.start = {17.6, 30.4, -0.940};
    p.goal = {40.3, 85.5, -1.091};
  }
  return p;
}

using testing::Collected;
using testing::solve;

// Every state collision free by FCL; consecutive integration samples no farther apart than the
// model's speed allows; starts at the start; costs fall; times increase.
void expect_valid(const MapSnapshotPtr& map, const PlanProblem& p, const Collected& c, double max_step_m) {
  ASSERT_EQ(c.result.status, PlanStatus::kSolved) << c.result.message;
  ASSERT_FALSE(c.events.empty());
  for (std::size_t i = 1; i < c.events.size(); ++i) {
    EXPECT_LT(c.events[i].cost, c.events[i - 1].cost);
    EXPECT_EQ(c.events[i].sequence, c.events[i - 1].sequence + 1);
  }
  const ExactCollisionChecker exact(map, p.footprint);
  for (const PlanSolutionEvent& e : c.events) {
    ASSERT_GE(e.path.size(), 2u);
    EXPECT_NEAR(e.path.front()[0], p.start[0], 1e-4);
    EXPECT_NEAR(e.path.front()[1], p.start[1], 1e-4);
    for (std::size_t i = 0; i < e.path.size(); ++i) {
      const auto& s = e.path[i];
      ASSERT_TRUE(exact.is_free(s[0], s[1], s[2])) << "state " << i << " of solution " << e.sequence << " collides";
      if (i > 0) {
        const double step = std::hypot(s[0] - e.path[i - 1][0], s[1] - e.path[i - 1][1]);
        EXPECT_LE(step, max_step_m) << "state " << i;
        EXPECT_GE(e.times_s[i], e.times_s[i - 1]);
      }
    }
  }
}

TEST(Planner, BerlinKinematicCarSolutionsAreValid) {
  for (int i = 0; i < 2; ++i) {
    const PlanProblem p = berlin_case(i);
    PlanOptions o;
    o.max_expansions_per_direction = 15000;
    const Collected c = solve(berlin(), p, o);
    // 5 m/s x 0.05 s per integration step; bridges are shorter than the 1 m LCR box diagonal.
    expect_valid(berlin(), p, c, 1.5);
    // Cost = path length: the chords of the arcs add up to the reported length within 0.5%.
    const auto& best = c.events.back();
    double length = 0;
    for (std::size_t k = 1; k < best.path.size(); ++k)
      length += std::hypot(best.path[k][0] - best.path[k - 1][0], best.path[k][1] - best.path[k - 1][1]);
    EXPECT_NEAR(length, best.cost, 0.005 * best.cost);
    EXPECT_GT(best.cost, std::hypot(p.goal[0] - p.start[0], p.goal[1] - p.start[1]) - 2.0);
  }
}

TEST(Planner, Race2KinodynamicCarSolutionsAreValid) {
  PlanProblem p;
  p.model = "kinodynamic_car";
  p.start = {5.6, 42.3, -1.584, 4.94};
  p.goal = {21.1, 5.1, -0.608, 4.52};
  PlanOptions o;
  o.max_expansions_per_direction = 10000;
  const Collected c = solve(race2(), p, o);
  expect_valid(race2(), p, c, 10.0 * 0.05 + 1.0);
  for (const auto& s : c.events.back().path) {
    EXPECT_GT(s[3], -10.0);
    EXPECT_LT(s[3], 10.0);
  }
}

TEST(Planner, LockstepIsBitReproducibleAndThreadsAreValid) {
  const PlanProblem p = berlin_case(1);
  PlanOptions o;
  o.max_expansions_per_direction = 5000;
  const Collected a = solve(berlin(), p, o), b = solve(berlin(), p, o);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].cost, b.events[i].cost);
    EXPECT_EQ(a.events[i].path, b.events[i].path);
    EXPECT_EQ(a.events[i].expansions_forward, b.events[i].expansions_forward);
  }
  o.schedule = Schedule::kThreads;
  expect_valid(berlin(), p, solve(berlin(), p, o), 1.5);
}

// The verdict on the stop is a count of work (StopEndsTheSearchAtOnceInWork); the time bound only
// catches a stop that waits for something slow. A prompt stop returns within milliseconds; these
// limits leave a loaded 2-core machine (and the sanitizers' 5-20x) a wide margin.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kStopLatencyLimitMs = 2000.0;
#else
constexpr double kStopLatencyLimitMs = 250.0;
#endif
// The timed runs' budget, per direction: only so that a search that ignores the stop ends at all.
// At tens of thousands of instructions per expansion (docs/RESULTS.md) it takes seconds, far past
// either limit, so that search still fails the time bound.
constexpr uint64_t kTimedRunBudget = 500000;

double stop_latency_ms() {
  const PlanProblem p = berlin_case(0);
  PlanOptions o;
  o.max_expansions_per_direction = kTimedRunBudget;  // in practice only the stop ends it
  o.schedule = Schedule::kThreads;
  std::atomic<bool> stop{false}, searching{false};
  std::chrono::steady_clock::time_point stopped_at;
  // Stop 20 ms after the search is known to run (its first solution), not during set-up.
  std::thread stopper([&] {
    while (!searching) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stopped_at = std::chrono::steady_clock::now();
    stop = true;
  });
  const PlanResult r = plan(berlin(), p, o, [&](const PlanSolutionEvent&) { searching = true; }, &stop);
  searching = true;  // never hang the stopper, even if no solution came
  const auto returned = std::chrono::steady_clock::now();
  stopper.join();
  EXPECT_TRUE(r.status == PlanStatus::kStopped || r.status == PlanStatus::kSolved);
  return std::chrono::duration<double, std::milli>(returned - stopped_at).count();
}

TEST(Planner, StopEndsTheSearchWithinMilliseconds) {
  // The median of five stops, so one descheduling on a busy machine does not decide.
  std::vector<double> latencies;
  for (int i = 0; i < 5; ++i) latencies.push_back(stop_latency_ms());
  std::sort(latencies.begin(), latencies.end());
  std::printf("FIGURE stop latency (threads schedule): median %.2f ms, max %.2f ms\n", latencies[2], latencies[4]);
  EXPECT_LT(latencies[2], kStopLatencyLimitMs);
}

TEST(Planner, StopEndsTheSearchAtOnceInWork) {
  // The lockstep schedule runs both directions on this thread, so what happens after the stop does
  // not depend on the machine's speed or its scheduler. The stop is set from the first solution's
  // callback, inside the expansion that found it, whose counts already include that expansion.
  const PlanProblem p = berlin_case(0);
  PlanOptions o;
  o.schedule = Schedule::kLockstep;
  // Only so that a search that ignores the stop ends: the first solution takes fewer than 15,000
  // expansions per direction (BerlinKinematicCarSolutionsAreValid), so this is never reached.
  o.max_expansions_per_direction = 100000;
  std::atomic<bool> stop{false};
  uint64_t at_stop = 0;
  const PlanResult r = plan(berlin(), p, o, [&](const PlanSolutionEvent& e) {
    if (stop) return;
    at_stop = e.expansions_forward + e.expansions_backward;
    stop = true;
  }, &stop);
  ASSERT_TRUE(stop.load()) << "no solution came to stop at: " << r.message;
  EXPECT_EQ(r.status, PlanStatus::kSolved) << r.message;
  const uint64_t after = r.expansions_forward + r.expansions_backward - at_stop;
  std::printf("FIGURE expansions after the stop (lockstep): %llu of %llu\n", static_cast<unsigned long long>(after),
              static_cast<unsigned long long>(r.expansions_forward + r.expansions_backward));
  // Termination is asked before every expansion (SearchTermination::reason), so none follows the
  // stop here; one per direction of slack. A search that ignores the stop goes on refining (the
  // first solution is rarely the last) up to the budget above.
  EXPECT_LE(after, 2u);
}

TEST(Planner, RejectsBadInputWithActionableMessages) {
  PlanOptions o;
  auto message = [&](PlanProblem p) { return validate_problem(*berlin(), p, o).message; };
  auto code = [&](PlanProblem p) { return validate_problem(*berlin(), p, o).code; };
  PlanProblem p = berlin_case(0);
  EXPECT_EQ(message(p), "");
  p.start[0] = std::nan("");
  EXPECT_NE(message(p).find("non-finite"), std::string::npos);
  EXPECT_EQ(code(p), PlanErrorCode::kInvalidState);
  // Angles within +-1e3 rad (kMaxStateAngleRad): 1e300 rad is accepted by no one.
  p = berlin_case(0);
  p.start[2] = 1e300;
  EXPECT_NE(message(p).find("start theta = 1e+300 rad is outside -1000..1000 rad"), std::string::npos) << message(p);
  EXPECT_EQ(code(p), PlanErrorCode::kInvalidState);
  p = berlin_case(0);
  p.goal[2] = -1000.5;
  EXPECT_NE(message(p).find("goal theta"), std::string::npos) << message(p);
  p = berlin_case(0);
  p.start[2] += 6 * kTwoPi;  // a few turns: still a heading
  EXPECT_EQ(message(p), "");
  p = berlin_case(0);
  p.goal = {500.0, 10.0, 0.0};
  EXPECT_NE(message(p).find("outside the map"), std::string::npos);
  EXPECT_EQ(code(p), PlanErrorCode::kGoalOutsideMap);
  p = berlin_case(0);
  p.start = {1.0, 1.0};
  EXPECT_NE(message(p).find("needs 3 values"), std::string::npos);
  p = berlin_case(0);
  p.model = "submarine";
  EXPECT_NE(message(p).find("unknown model"), std::string::npos);
  EXPECT_EQ(code(p), PlanErrorCode::kUnknownModel);
  // A pose on a building of Berlin (the map's top-left block is blocked at (1.5, 0.5)?) found by search.
  p = berlin_case(0);
  const GridMap& g = berlin()->grid;
  for (int r = 0; r < g.height && p.start[0] == 94.5; ++r)
    for (int c = 0; c < g.width; ++c)
      if (!g.is_free_cell(c, r)) {
        p.start = {g.x_of(c), g.y_of(r), 0.0};
        break;
      }
  EXPECT_NE(message(p).find("in collision"), std::string::npos);
  EXPECT_EQ(code(p), PlanErrorCode::kStartInCollision);
  p = berlin_case(0);
  p.tolerance.heading_rad = -1;
  EXPECT_NE(message(p).find("tolerances"), std::string::npos);
  EXPECT_EQ(code(p), PlanErrorCode::kInvalidTolerance);
  p = berlin_case(0);
  p.tolerance.along_track_m = 1.49e308;  // fuzz_request finding: overflowed the Reeds-Shepp region bound
  EXPECT_NE(message(p).find("at most 10000 m"), std::string::npos);
  p = berlin_case(0);
  p.footprint = {2.7e-7, 2.2e-16};  // fuzz_request finding: a billion collision pieces per check
  EXPECT_NE(message(p).find("footprint"), std::string::npos);
  EXPECT_EQ(code(p), PlanErrorCode::kInvalidFootprint);
  PlanOptions bad;
  bad.lcr = {1.0, 1.0};
  EXPECT_NE(validate_problem(*berlin(), berlin_case(0), bad).message.find("lcr needs 3"), std::string::npos);
  bad = PlanOptions{};
  bad.variant = SearchVariant::kHybridAStar;
  EXPECT_NE(validate_problem(*berlin(), berlin_case(0), bad).message.find("one direction"), std::string::npos);
  // plan() refuses without planning.
  p = berlin_case(0);
  p.goal[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(plan(berlin(), p, o).status, PlanStatus::kInvalidInput);
  EXPECT_EQ(plan(berlin(), p, o).error, PlanErrorCode::kInvalidState);
  bad = PlanOptions{};
  bad.num_levels = kMaxLevels + 1;  // one bound for the planner and the search (search/levels.hpp)
  EXPECT_EQ(validate_problem(*berlin(), berlin_case(0), bad).code, PlanErrorCode::kInvalidOption);
  bad.num_levels = kMaxLevels;
  EXPECT_TRUE(validate_problem(*berlin(), berlin_case(0), bad).ok());
  EXPECT_EQ(validate_problem(*berlin(), berlin_case(0), PlanOptions{}).code, PlanErrorCode::kNone);
}

// Issue 3: on the bottleneck maps and Berlin, Bi-IGHA* reaches a first solution in fewer expansions
// than forward IGHA* on most of a fixed seeded problem set.
TEST(Planner, BidirectionalFindsFirstSolutionsSoonerOnMostProblems) {
  struct MapCase {
    std::string file;
    double resolution_m;  // the bottleneck maps' gaps are 3 px: 2.1 m at 0.7 m/px, room for a 1.6 m car
    int problems;
  };
  const MapCase cases[] = {{"bottleneck/single_17_512.png", 0.7, 8}, {"bottleneck/multi_17_512.png", 0.7, 8},
                           {"street/Berlin_0_1024.map", 0.1, 8}};
  int better = 0, compared = 0;
  for (const MapCase& mc : cases) {
    const MapSnapshotPtr map = mc.file.find("Berlin") != std::string::npos
                                   ? berlin()
                                   : MapSnapshot::build(load_map(data(mc.file), mc.resolution_m), mc.file);
    const auto problems = bench::sample_problems(map, "kinematic_car", mc.problems, 2024);
    int map_better = 0, map_compared = 0;
    double ratio_sum = 0;
    for (const auto& sp : problems) {
      PlanProblem p;
      p.start = sp.start;
      p.goal = sp.goal;
      PlanOptions o;
      o.max_expansions_per_direction = 8000;
      uint64_t first[2] = {0, 0};
      bool solved[2] = {false, false};
      for (int k = 0; k < 2; ++k) {
        o.planner = k == 0 ? PlannerKind::kForward : PlannerKind::kBidirectional;
        plan(map, p, o, [&](const PlanSolutionEvent& e) {
          if (!solved[k]) first[k] = e.expansions_forward + e.expansions_backward;
          solved[k] = true;
        });
      }
      if (!solved[0] && !solved[1]) continue;
      ++map_compared;
      const double f = solved[0] ? static_cast<double>(first[0]) : 2.0 * o.max_expansions_per_direction;
      const double b = solved[1] ? static_cast<double>(first[1]) : 2.0 * o.max_expansions_per_direction;
      ratio_sum += f / b;
      map_better += b < f;
    }
    std::cout << mc.file << ": bi first solution sooner on " << map_better << "/" << map_compared
              << " problems, mean ratio forward/bi " << (map_compared ? ratio_sum / map_compared : 0) << "\n";
    better += map_better;
    compared += map_compared;
  }
  ASSERT_GE(compared, 12);
  EXPECT_GT(2 * better, compared) << better << " of " << compared;
}

}  // namespace
}  // namespace bigha
