// Bi-IGHA* on the exact lattice: the shared incumbent under contention, optimality, path
// continuity, determinism of the lockstep schedule and validity of the threads schedule; and the
// threads schedule joining real connections across threads (CI runs this binary under TSan).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <queue>
#include <thread>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/search/bi_igha.hpp"
#include "bigha/core/search/path_validator.hpp"
#include "lattice_model.hpp"

namespace bigha {
namespace {

using testing::LatticeModel;
using State = LatticeModel::State;

TEST(Incumbent, ConcurrentOffersKeepTheMinimumAndItsOwnPath) {
  for (int round = 0; round < 20; ++round) {
    Incumbent<std::vector<double>> inc;
    std::vector<std::thread> threads;
    std::atomic<int> accepted{0};
    double last_seen[8] = {};
    for (int t = 0; t < 8; ++t) {
      threads.emplace_back([&, t] {
        std::mt19937_64 rng(round * 100 + t);
        double previous = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 2000; ++i) {
          const double c = 1.0 + static_cast<double>(rng() % 1000000) / 1000.0;
          // The path carries its own cost so a mismatch would show.
          if (inc.offer(c, std::vector<double>{c, c * 2}, [&](double cost, const std::vector<double>& p) {
                EXPECT_EQ(p[0], cost);
                ++accepted;
              })) {
            EXPECT_LE(inc.cost(), c);
          }
          const double now = inc.cost();
          EXPECT_LE(now, previous);  // never increases as seen by any thread
          previous = now;
        }
        last_seen[t] = previous;
      });
    }
    for (auto& th : threads) th.join();
    const auto [cost, path] = inc.snapshot();
    for (double s : last_seen) EXPECT_GE(s, cost);
    ASSERT_EQ(path.size(), 2u);
    EXPECT_EQ(path[0], cost);
    EXPECT_EQ(path[1], cost * 2);
    EXPECT_EQ(static_cast<int>(inc.count()), accepted.load());
  }
}

using Problem = testing::LatticeProblem;
Problem random_problem(uint64_t seed, int w = 50, int h = 40, int blocked_percent = 25) {
  return testing::random_lattice_problem(seed, w, h, blocked_percent);
}
double dijkstra(const LatticeModel& m) { return testing::lattice_dijkstra(m); }

template <class M = LatticeModel>
BiIghaConfig<M> config(PlannerKind planner, Schedule schedule) {
  BiIghaConfig<M> cfg;
  cfg.planner = planner;
  cfg.schedule = schedule;
  cfg.lcr = {0.5, 0.5};  // only coinciding lattice points meet: the motion graph is unchanged
  return cfg;
}

struct Outcome {
  std::vector<double> costs;
  std::vector<SolutionSource> sources;
  BiPath<LatticeModel> best;
  uint64_t ef = 0, eb = 0;
};

Outcome solve(const LatticeModel& m, const BiIghaConfig<LatticeModel>& cfg) {
  BiIgha<LatticeModel> bi(m, cfg);
  Outcome o;
  std::mutex mu;
  bi.set_solution_callback([&](const BiSolutionEvent<LatticeModel>& e) {
    std::lock_guard<std::mutex> lock(mu);
    EXPECT_EQ(e.sequence, o.costs.size());
    o.costs.push_back(e.path->cost);
    o.sources.push_back(e.path->source);
  });
  bi.run();
  o.best = bi.best().second;
  o.ef = bi.expansions_forward();
  o.eb = bi.expansions_backward();
  return o;
}

// Every piece is an edge of the lattice that its control reproduces (the lattice model has no
// connect: exact joins happen only where both trees hold the same state), the pieces cover the
// states, and the cost is their sum.
void expect_valid_path(const LatticeModel& m, const BiPath<LatticeModel>& p) {
  ASSERT_GE(p.states.size(), 1u);
  EXPECT_EQ(p.states.front(), m.start());
  EXPECT_TRUE(m.in_target(p.states.back(), Direction::kForward));
  EXPECT_TRUE(p.executable);
  double cost = 0;
  uint32_t next = 0;
  for (const PathPiece& piece : p.pieces) {
    ASSERT_EQ(piece.kind, PieceKind::kEdge);
    ASSERT_EQ(piece.first, next);
    ASSERT_EQ(piece.last, piece.first + 1);
    State out;
    const double c = m.propagate(p.states[piece.first], piece.control, Direction::kForward, out);
    ASSERT_LT(c, 1e18) << "state " << piece.first;
    EXPECT_EQ(out, p.states[piece.last]);
    EXPECT_EQ(c, piece.cost);
    cost += c;
    next = piece.last;
  }
  EXPECT_EQ(next + 1, p.states.size());
  EXPECT_NEAR(cost, p.cost, 1e-9);
}

TEST(BiIgha, EveryPlannerReachesTheLatticeOptimum) {
  int solved = 0;
  for (uint64_t seed = 1; seed <= 25; ++seed) {
    const Problem pr = random_problem(seed);
    const LatticeModel m(pr.w, pr.h, pr.blocked, pr.start, pr.goal);
    const double optimum = dijkstra(m);
    for (PlannerKind planner : {PlannerKind::kForward, PlannerKind::kBackward, PlannerKind::kBidirectional}) {
      for (Schedule schedule : {Schedule::kLockstep, Schedule::kThreads}) {
        const Outcome o = solve(m, config(planner, schedule));
        if (!std::isfinite(optimum)) {
          EXPECT_TRUE(o.costs.empty());
          continue;
        }
        ASSERT_FALSE(o.costs.empty()) << "seed " << seed;
        for (std::size_t i = 1; i < o.costs.size(); ++i) EXPECT_LT(o.costs[i], o.costs[i - 1]);
        EXPECT_NEAR(o.costs.back(), optimum, 1e-9) << "seed " << seed << " planner " << int(planner);
        expect_valid_path(m, o.best);
      }
    }
    solved += std::isfinite(optimum);
  }
  EXPECT_GE(solved, 12);
}

TEST(BiIgha, LockstepIsDeterministic) {
  for (uint64_t seed = 40; seed < 50; ++seed) {
    const Problem pr = random_problem(seed, 80, 80, 22);
    const LatticeModel m(pr.w, pr.h, pr.blocked, pr.start, pr.goal);
    auto cfg = config(PlannerKind::kBidirectional, Schedule::kLockstep);
    cfg.lcr = {1.5, 1.5};  // real bridges between neighbours
    cfg.search.hysteresis = 5;
    const Outcome a = solve(m, cfg), b = solve(m, cfg);
    EXPECT_EQ(a.costs, b.costs);
    EXPECT_EQ(a.ef, b.ef);
    EXPECT_EQ(a.eb, b.eb);
    EXPECT_EQ(a.best.states, b.best.states);
  }
}

TEST(BiIgha, ExactNearMeetsJoinOnlyWhatTheModelCanDrive) {
  int near_meets = 0;
  for (uint64_t seed = 60; seed < 80; ++seed) {
    const Problem pr = random_problem(seed, 80, 80, 20);
    const LatticeModel m(pr.w, pr.h, pr.blocked, pr.start, pr.goal);
    auto cfg = config(PlannerKind::kBidirectional, Schedule::kLockstep);
    cfg.lcr = {1.5, 1.5};  // neighbours are candidates, but only coinciding states can be joined
    const Outcome o = solve(m, cfg);
    for (SolutionSource s : o.sources) near_meets += s == SolutionSource::kNearMeet;
    if (o.costs.empty()) continue;
    expect_valid_path(m, o.best);
    EXPECT_NEAR(o.costs.back(), dijkstra(m), 1e-9) << "seed " << seed;
  }
  EXPECT_GT(near_meets, 10);
}

TEST(BiIgha, PaperModeBridgesNeighboursAndSaysSo) {
  int bridged = 0;
  for (uint64_t seed = 60; seed < 80; ++seed) {
    const Problem pr = random_problem(seed, 80, 80, 20);
    const LatticeModel m(pr.w, pr.h, pr.blocked, pr.start, pr.goal);
    auto cfg = config(PlannerKind::kBidirectional, Schedule::kLockstep);
    cfg.lcr = {1.5, 1.5};
    cfg.near_meet = NearMeetMode::kPaper;
    const Outcome o = solve(m, cfg);
    if (o.costs.empty()) continue;
    bool has_bridge = false;
    for (const PathPiece& piece : o.best.pieces) {
      if (piece.kind != PieceKind::kBridge) continue;
      has_bridge = true;
      const State& a = o.best.states[piece.first];
      const State& b = o.best.states[piece.last];
      EXPECT_LT(std::abs(a[0] - b[0]), 1.5);
      EXPECT_LT(std::abs(a[1] - b[1]), 1.5);
      EXPECT_TRUE(m.is_valid(a) && m.is_valid(b));
      EXPECT_DOUBLE_EQ(piece.cost, m.cost_lower_bound(a, b));
    }
    EXPECT_EQ(o.best.executable, !has_bridge);
    bridged += has_bridge;
  }
  EXPECT_GT(bridged, 3);
}

// A lattice model that sets the caller's stop itself, inside an expansion of whichever search thread
// first sees `after` expansions made: where the stop lands is set by work, not by a sleep that a
// loaded machine (or TSan) may stretch past the search's end.
class StoppingLattice : public LatticeModel {
 public:
  StoppingLattice(const Problem& pr, uint64_t after)
      : LatticeModel(pr.w, pr.h, pr.blocked, pr.start, pr.goal), after_(after) {}
  double propagate(const State& s, int control, Direction d, State& out) const {
    if (expansions && !issued_.load() && expansions() >= after_ && !issued_.exchange(true)) {
      stop.store(true);
      at_stop = expansions();  // read after the store: what is counted beyond it came after the stop
      stopped_at = std::chrono::steady_clock::now();
    }
    return LatticeModel::propagate(s, control, d, out);
  }
  std::function<uint64_t()> expansions;  // both directions' counts; set once the search exists
  mutable std::atomic<bool> stop{false};
  // Written only by the thread that set the stop, read after run() (which joined it).
  mutable uint64_t at_stop = 0;
  mutable std::chrono::steady_clock::time_point stopped_at;

 private:
  const uint64_t after_;
  mutable std::atomic<bool> issued_{false};
};
static_assert(SearchModel<StoppingLattice>);

TEST(BiIgha, TotalBudgetAndStopAreHonoured) {
  const Problem pr = random_problem(5, 200, 200, 20);
  const LatticeModel m(pr.w, pr.h, pr.blocked, pr.start, pr.goal);
  auto cfg = config(PlannerKind::kBidirectional, Schedule::kLockstep);
  cfg.max_expansions_total = 101;
  const Outcome o = solve(m, cfg);
  EXPECT_LE(o.ef + o.eb, 102u);
  EXPECT_GE(o.ef + o.eb, 101u);
  auto per = config(PlannerKind::kBidirectional, Schedule::kThreads);
  per.max_expansions_per_direction = 30;
  const Outcome q = solve(m, per);
  EXPECT_EQ(q.ef, 30u);
  EXPECT_EQ(q.eb, 30u);

  // The stop, in the threads schedule, counted in work: a stop 2 ms in (a sleep) may land after
  // the search has ended on a slow machine, and a time bound passes a search that ignores the stop
  // but happens to end soon. Here both directions search their half of a walled lattice to the end
  // (about 20,000 expansions each) unless stopped, and the stop is set from inside an expansion.
  Problem halves{200, 200, std::vector<bool>(200 * 200, false), State{0.5, 0.5}, State{199.5, 199.5}};
  for (int r = 0; r < 200; ++r) halves.blocked[static_cast<std::size_t>(r) * 200 + 100] = true;
  constexpr uint64_t kStopAfter = 2000;
  StoppingLattice sm(halves, kStopAfter);
  auto st = config<StoppingLattice>(PlannerKind::kBidirectional, Schedule::kThreads);
  st.search.termination.caller_stop = &sm.stop;
  BiIgha<StoppingLattice> bi(sm, st);
  sm.expansions = [&bi] { return bi.expansions_forward() + bi.expansions_backward(); };
  bi.run();
  const auto returned = std::chrono::steady_clock::now();
  ASSERT_TRUE(sm.stop.load()) << "the search ended before " << kStopAfter << " expansions";
  EXPECT_EQ(bi.forward()->end_reason(), IghaEnd::kStopped);
  const uint64_t after = bi.expansions_forward() + bi.expansions_backward() - sm.at_stop;
  const double ms = std::chrono::duration<double, std::milli>(returned - sm.stopped_at).count();
  std::printf("FIGURE stop (threads): %llu expansions and %.3f ms after it\n", static_cast<unsigned long long>(after),
              ms);
  // Termination is asked before every expansion: the thread that set the stop makes no more, the
  // other at most the one it had begun, plus the few it may start before the store reaches its core.
  // A search that ignores the stop makes over 15,000 more here (each side to its end).
  EXPECT_LE(after, 64u);
  // Only a stop that waits for something slow (a lock, a join) fails this: microseconds idle.
  EXPECT_LT(ms, 2000.0);
}

// Each direction's thread joins through the other's vertex pool and Backward branch (replayed from
// the connection's end) while that thread keeps growing it: under TSan this is the race check.
TEST(BiIgha, ThreadsJoinRealConnectionsAcrossThreads) {
  const MapSnapshotPtr city = MapSnapshot::build(generate_city_map(7), "city");
  const DemoProblem demo = city_demo_problem(7);
  const KinematicCar car(city, Footprint{}, {demo.start[0], demo.start[1], demo.start[2]},
                         {demo.goal[0], demo.goal[1], demo.goal[2]}, GoalTolerance{});
  int joined = 0;
  for (NearMeetMode mode : {NearMeetMode::kExact, NearMeetMode::kPaper}) {
    for (int round = 0; round < 3; ++round) {
      BiIghaConfig<KinematicCar> cfg;
      cfg.schedule = Schedule::kThreads;
      cfg.near_meet = mode;
      cfg.lcr = {1.0, 1.0, kPi / 2};
      cfg.max_expansions_per_direction = 1500;
      BiIgha<KinematicCar> bi(car, cfg);
      std::mutex mu;
      std::vector<BiPath<KinematicCar>> paths;
      bi.set_solution_callback([&](const BiSolutionEvent<KinematicCar>& e) {
        std::lock_guard<std::mutex> lock(mu);
        paths.push_back(*e.path);
        EXPECT_GE(e.vertices_forward + e.vertices_backward, e.path->depth.forward + e.path->depth.backward);
      });
      bi.run();
      ASSERT_FALSE(paths.empty());
      PathValidationOptions o;
      o.allow_bridges = mode == NearMeetMode::kPaper;
      for (const auto& p : paths) {
        const PathValidation v = validate_path(car, city, p, o);
        EXPECT_TRUE(v.ok) << v.message;
        joined += p.source != SolutionSource::kForwardGoal;
      }
      EXPECT_GT(bi.joins().attempts, 0u);
    }
  }
  EXPECT_GT(joined, 0);
}

}  // namespace
}  // namespace bigha
