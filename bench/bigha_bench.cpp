// bigha_bench: Google Benchmark cases for the search's hot path, named after model and map.
// Items per second = expansions per second. Counters: bytes per vertex (all of a direction's
// structures: pool, queue, cell maps, near-meet index) and vertices.
//
// BM_Expand/<Model>/<map>: one forward IGHA* of 20k expansions. BM_Expand/Bi/<Model>/<map>[/paper]:
// Bi-IGHA* lockstep with 10k expansions per direction (20k in all), near-meet index and joins
// (connections, exact mode by default) included, so that its time per expansion compares with the
// forward one's. Counters: join attempts and successes, solutions.
//
//   build/release/bench/bigha_bench --benchmark_filter=BM_Expand
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "bigha/core/map_io.hpp"
#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/search/bi_igha.hpp"

namespace {

using namespace bigha;

std::string data_path(const std::string& rel) { return std::string(BIGHA_DATA_DIR) + "/" + rel; }

const MapSnapshotPtr& berlin() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(data_path("maps/street/Berlin_0_1024.map"), 0.1), "berlin");
  return m;
}
const MapSnapshotPtr& race2() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(data_path("maps/offroad/race-2.npy"), 0.1), "race-2");
  return m;
}

// One forward IGHA* run of `budget` expansions per benchmark iteration.
template <class M>
void expand_forward(benchmark::State& state, const M& model, uint64_t budget) {
  uint64_t expansions = 0;
  double bytes_per_vertex = 0, vertices = 0;
  for (auto _ : state) {
    Incumbent<int> inc;
    IghaConfig cfg;
    cfg.termination.max_expansions = budget;
    Igha<M> search(model, Direction::kForward, cfg, &inc.cost_atomic());
    // Keep searching after solutions: only expansions are measured here.
    search.set_target_hook([](uint32_t) { return false; });
    search.add_root(model.start());
    search.run();
    expansions += search.expansions();
    vertices = search.num_vertices();
    bytes_per_vertex = static_cast<double>(search.bytes()) / std::max(1u, search.num_vertices());
    benchmark::DoNotOptimize(search.open_size());
  }
  state.SetItemsProcessed(static_cast<int64_t>(expansions));
  state.counters["bytes_per_vertex"] = bytes_per_vertex;
  state.counters["vertices"] = vertices;
}

template <class M>
void bi_search(benchmark::State& state, const M& model, uint64_t budget, Schedule schedule,
               std::array<double, M::kDim> lcr, NearMeetMode mode = NearMeetMode::kExact) {
  uint64_t expansions = 0;
  double bytes_per_vertex = 0, first = 0, attempts = 0, successes = 0, solutions = 0;
  for (auto _ : state) {
    BiIghaConfig<M> cfg;
    cfg.schedule = schedule;
    cfg.max_expansions_per_direction = budget;
    cfg.lcr = lcr;
    cfg.near_meet = mode;
    BiIgha<M> bi(model, cfg);
    bool found = false;
    bi.set_solution_callback([&](const BiSolutionEvent<M>& e) {
      if (!found) first = static_cast<double>(e.expansions_forward + e.expansions_backward);
      found = true;
    });
    bi.run();
    expansions += bi.expansions_forward() + bi.expansions_backward();
    const uint64_t v = (bi.forward() ? bi.forward()->num_vertices() : 0) + (bi.backward() ? bi.backward()->num_vertices() : 0);
    bytes_per_vertex = static_cast<double>(bi.bytes()) / std::max<uint64_t>(1, v);
    attempts = static_cast<double>(bi.joins().attempts);
    successes = static_cast<double>(bi.joins().successes);
    solutions = bi.solutions();
  }
  state.SetItemsProcessed(static_cast<int64_t>(expansions));
  state.counters["bytes_per_vertex"] = bytes_per_vertex;
  state.counters["expansions_to_first"] = first;
  state.counters["join_attempts"] = attempts;
  state.counters["join_successes"] = successes;
  state.counters["solutions"] = solutions;
}

KinematicCar berlin_car() {
  return KinematicCar(berlin(), Footprint{}, {94.5, 82.9, -2.828}, {38.7, 20.8, -0.632}, GoalTolerance{});
}
KinodynamicCar race_car() {
  return KinodynamicCar(race2(), Footprint{}, {5.6, 42.3, -1.584, 4.94}, {21.1, 5.1, -0.608, 4.52}, GoalTolerance{});
}
Hovercraft berlin_hovercraft() {
  return Hovercraft(berlin(), Footprint{}, {94.5, 82.9, -2.828, 0, 0, 0}, {38.7, 20.8, -0.632, 0, 0, 0}, GoalTolerance{});
}

void BM_Expand_KinematicCar_Berlin(benchmark::State& s) { expand_forward(s, berlin_car(), 20000); }
void BM_Expand_KinodynamicCar_Race2(benchmark::State& s) { expand_forward(s, race_car(), 20000); }
void BM_Expand_Hovercraft_Berlin(benchmark::State& s) { expand_forward(s, berlin_hovercraft(), 20000); }
void BM_BiIgha_KinematicCar_Berlin_Lockstep(benchmark::State& s) {
  bi_search(s, berlin_car(), 20000, Schedule::kLockstep, {1.0, 1.0, kPi / 2});
}
void BM_BiIgha_KinematicCar_Berlin_Threads(benchmark::State& s) {
  bi_search(s, berlin_car(), 20000, Schedule::kThreads, {1.0, 1.0, kPi / 2});
}
void BM_BiIgha_KinodynamicCar_Race2_Lockstep(benchmark::State& s) {
  bi_search(s, race_car(), 20000, Schedule::kLockstep, {1.0, 1.0, kPi / 2, 2.5});
}
// Per expansion against BM_Expand: 10k per direction, lockstep, exact joins (or the paper's bridges).
constexpr std::array<double, 3> kLcr3{1.0, 1.0, kPi / 2};
constexpr std::array<double, 4> kLcr4{1.0, 1.0, kPi / 2, 2.5};
constexpr std::array<double, 6> kLcr6{1.0, 1.0, kPi / 2, 2.5, 2.5, kPi / 2};
void BM_ExpandBi_KinematicCar_Berlin(benchmark::State& s) { bi_search(s, berlin_car(), 10000, Schedule::kLockstep, kLcr3); }
void BM_ExpandBi_KinodynamicCar_Race2(benchmark::State& s) { bi_search(s, race_car(), 10000, Schedule::kLockstep, kLcr4); }
void BM_ExpandBi_Hovercraft_Berlin(benchmark::State& s) { bi_search(s, berlin_hovercraft(), 10000, Schedule::kLockstep, kLcr6); }
void BM_ExpandBi_KinematicCar_Berlin_Paper(benchmark::State& s) {
  bi_search(s, berlin_car(), 10000, Schedule::kLockstep, kLcr3, NearMeetMode::kPaper);
}
void BM_ExpandBi_KinodynamicCar_Race2_Paper(benchmark::State& s) {
  bi_search(s, race_car(), 10000, Schedule::kLockstep, kLcr4, NearMeetMode::kPaper);
}
void BM_ExpandBi_Hovercraft_Berlin_Paper(benchmark::State& s) {
  bi_search(s, berlin_hovercraft(), 10000, Schedule::kLockstep, kLcr6, NearMeetMode::kPaper);
}

// Queries per second of a collision checker on 4096 seeded random Berlin poses.
template <class Checker>
void collision_queries(benchmark::State& state, const Checker& checker) {
  std::mt19937_64 rng(1);
  std::vector<std::array<double, 3>> poses(4096);
  for (auto& p : poses) p = {(rng() % 100000) * 1e-3 + 1, (rng() % 100000) * 1e-3 + 1, (rng() % 6283) * 1e-3 - kPi};
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const auto& p = poses[i++ & 4095];
    free += checker.is_free(p[0], p[1], p[2]);
  }
  benchmark::DoNotOptimize(free);
  state.SetItemsProcessed(state.iterations());
}
void BM_FastCollision_Berlin(benchmark::State& s) { collision_queries(s, FastCollisionChecker(berlin(), Footprint{})); }
void BM_ExactCollision_Berlin(benchmark::State& s) { collision_queries(s, ExactCollisionChecker(berlin(), Footprint{})); }

}  // namespace

// Registered with '/' names so filters read like the issue: BM_Expand/KinematicCar/Berlin.
BENCHMARK(BM_Expand_KinematicCar_Berlin)->Name("BM_Expand/KinematicCar/Berlin")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Expand_KinodynamicCar_Race2)->Name("BM_Expand/KinodynamicCar/race-2")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Expand_Hovercraft_Berlin)->Name("BM_Expand/Hovercraft/Berlin")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpandBi_KinematicCar_Berlin)->Name("BM_Expand/Bi/KinematicCar/Berlin")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpandBi_KinodynamicCar_Race2)->Name("BM_Expand/Bi/KinodynamicCar/race-2")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpandBi_Hovercraft_Berlin)->Name("BM_Expand/Bi/Hovercraft/Berlin")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpandBi_KinematicCar_Berlin_Paper)->Name("BM_Expand/Bi/KinematicCar/Berlin/paper")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpandBi_KinodynamicCar_Race2_Paper)->Name("BM_Expand/Bi/KinodynamicCar/race-2/paper")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpandBi_Hovercraft_Berlin_Paper)->Name("BM_Expand/Bi/Hovercraft/Berlin/paper")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BiIgha_KinematicCar_Berlin_Lockstep)->Name("BM_BiIgha/KinematicCar/Berlin/lockstep")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BiIgha_KinematicCar_Berlin_Threads)->Name("BM_BiIgha/KinematicCar/Berlin/threads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BiIgha_KinodynamicCar_Race2_Lockstep)->Name("BM_BiIgha/KinodynamicCar/race-2/lockstep")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastCollision_Berlin)->Name("BM_Collision/Fast/Berlin");
BENCHMARK(BM_ExactCollision_Berlin)->Name("BM_Collision/ExactFCL/Berlin");

BENCHMARK_MAIN();
