// Google Benchmark cases for the vehicle models' hot calls (part of bigha_bench): propagate and the
// heuristic per model on a 1024 x 1024 map of 0.2 m cells with 60 scattered blocks (flat, and with
// hills for the kinodynamic car), the kinematic car's heuristic near its goal (where the
// Reeds-Shepp length cannot stop early) and its construction (the region bound D). Items per second
// = calls per second; random valid states as in the model tests (tests/unit/model_fixtures.hpp).
//
//   build/release/bench/bigha_bench --benchmark_filter='BM_Model'
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "model_fixtures.hpp"

namespace {

using namespace bigha;
using namespace bigha::model_test;

std::vector<Block> scattered_blocks() {
  std::vector<Block> blocks;
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> where(0, 200), size(2, 12);
  for (int i = 0; i < 60; ++i) {
    const double x = where(rng), y = where(rng);
    blocks.push_back({x, y, x + size(rng), y + size(rng)});
  }
  return blocks;
}
const MapSnapshotPtr& big() {
  static const MapSnapshotPtr m = make_map(204.8, 204.8, 0.2, scattered_blocks());
  return m;
}
const MapSnapshotPtr& big_hills() {
  static const MapSnapshotPtr m = make_map(204.8, 204.8, 0.2, scattered_blocks(), [](double x, double y) {
    return 1.2 * std::sin(x / 9.0) * std::cos(y / 11.0);
  });
  return m;
}

template <class M>
std::vector<typename M::State> states_of(const M& m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<typename M::State> states(2000);
  for (auto& s : states) s = random_valid_state(m, rng);
  return states;
}

// Every control from each of 2000 random valid states, Forward.
template <class M>
void propagate_all(benchmark::State& state, const M& m, uint64_t seed) {
  const auto states = states_of(m, seed);
  typename M::State out{};
  int64_t calls = 0;
  for (auto _ : state) {
    for (const auto& s : states) {
      for (int u = 0; u < m.num_controls(); ++u) {
        benchmark::DoNotOptimize(m.propagate(s, u, Direction::kForward, out));
        benchmark::DoNotOptimize(out);
        ++calls;
      }
    }
  }
  state.SetItemsProcessed(calls);
}

template <class M>
void heuristic_all(benchmark::State& state, const M& m, const std::vector<typename M::State>& states) {
  int64_t calls = 0;
  for (auto _ : state) {
    for (const auto& s : states) benchmark::DoNotOptimize(m.heuristic(s, Direction::kForward));
    calls += static_cast<int64_t>(states.size());
  }
  state.SetItemsProcessed(calls);
}

Point2D point() { return Point2D(big(), Footprint{}, {10.5, 10.5}, {180.5, 150.5}, tolerance(1.5)); }
KinematicCar kinematic() { return KinematicCar(big(), Footprint{}, {10, 10, 0}, {180, 150, 1.0}, tolerance()); }
KinodynamicCar kinodynamic(const MapSnapshotPtr& map) {
  return KinodynamicCar(map, Footprint{}, {10, 10, 0, 0}, {180, 150, 1.0, 0}, tolerance());
}
Hovercraft hovercraft() {
  return Hovercraft(big(), Footprint{1.5, 1.0}, {10, 10, 0, 0, 0, 0}, {180, 150, 1.0, 0, 0, 0}, tolerance());
}

void BM_Propagate_Point2D(benchmark::State& st) { propagate_all(st, point(), 1); }
void BM_Propagate_KinematicCar(benchmark::State& st) { propagate_all(st, kinematic(), 2); }
void BM_Propagate_KinodynamicCar_Flat(benchmark::State& st) { propagate_all(st, kinodynamic(big()), 3); }
void BM_Propagate_KinodynamicCar_Hills(benchmark::State& st) { propagate_all(st, kinodynamic(big_hills()), 4); }
void BM_Propagate_Hovercraft(benchmark::State& st) { propagate_all(st, hovercraft(), 5); }

void BM_Heuristic_Point2D(benchmark::State& st) { heuristic_all(st, point(), states_of(point(), 1)); }
void BM_Heuristic_KinematicCar(benchmark::State& st) { heuristic_all(st, kinematic(), states_of(kinematic(), 2)); }
void BM_Heuristic_KinodynamicCar(benchmark::State& st) {
  heuristic_all(st, kinodynamic(big_hills()), states_of(kinodynamic(big_hills()), 4));
}
void BM_Heuristic_Hovercraft(benchmark::State& st) { heuristic_all(st, hovercraft(), states_of(hovercraft(), 5)); }

// Within 15 m of the goal, where the RS term decides.
void BM_Heuristic_KinematicCar_NearGoal(benchmark::State& st) {
  const KinematicCar near(big(), Footprint{}, {10, 10, 0}, {50, 50, 1.0}, tolerance());
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> around(35, 65), ang(-kPi, kPi);
  std::vector<KinematicCar::State> states(4000);
  for (auto& s : states) s = {around(rng), around(rng), ang(rng)};
  heuristic_all(st, near, states);
}

// The region bound D is cached process-wide per tolerance and radius, so this is the construction
// of a replanning vehicle's model (the first one pays ~25 ms of Reeds-Shepp evaluations).
void BM_Construct_KinematicCar(benchmark::State& st) {
  for (auto _ : st) {
    const KinematicCar kc(big(), Footprint{}, {10, 10, 0}, {180, 150, 1.0}, tolerance());
    benchmark::DoNotOptimize(kc.region_bound_m());  // by value: the by-reference form garbled this double (Benchmark 1.7.1, GCC)
  }
  st.counters["region_bound_m"] = KinematicCar(big(), Footprint{}, {10, 10, 0}, {180, 150, 1.0}, tolerance()).region_bound_m();
}

}  // namespace

BENCHMARK(BM_Propagate_Point2D)->Name("BM_Model/propagate/Point2D/blocks");
BENCHMARK(BM_Propagate_KinematicCar)->Name("BM_Model/propagate/KinematicCar/blocks");
BENCHMARK(BM_Propagate_KinodynamicCar_Flat)->Name("BM_Model/propagate/KinodynamicCar/blocks");
BENCHMARK(BM_Propagate_KinodynamicCar_Hills)->Name("BM_Model/propagate/KinodynamicCar/blocks-hills");
BENCHMARK(BM_Propagate_Hovercraft)->Name("BM_Model/propagate/Hovercraft/blocks");
BENCHMARK(BM_Heuristic_Point2D)->Name("BM_Model/heuristic/Point2D/blocks");
BENCHMARK(BM_Heuristic_KinematicCar)->Name("BM_Model/heuristic/KinematicCar/blocks");
BENCHMARK(BM_Heuristic_KinodynamicCar)->Name("BM_Model/heuristic/KinodynamicCar/blocks-hills");
BENCHMARK(BM_Heuristic_Hovercraft)->Name("BM_Model/heuristic/Hovercraft/blocks");
BENCHMARK(BM_Heuristic_KinematicCar_NearGoal)->Name("BM_Model/heuristic/KinematicCar/near-goal");
BENCHMARK(BM_Construct_KinematicCar)->Name("BM_Model/construct/KinematicCar")->Unit(benchmark::kMicrosecond);
