#pragma once
// Maps, random states and default problems for the vehicle models' tests (tests/unit/test_model*.cpp,
// test_<model>.cpp) and their micro-benchmarks (bench/model_bench.cpp). No test framework here.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/point2d.hpp"

namespace bigha::model_test {

inline constexpr double kDeg = kPi / 180.0;

struct Block {
  double x0, y0, x1, y1;  // metres
};

// A free map of width_m x height_m with obstacle blocks and an optional elevation function z(x, y).
inline MapSnapshotPtr make_map(double width_m, double height_m, double res, const std::vector<Block>& blocks,
                               const std::function<double(double, double)>& elevation = {}) {
  GridMap g;
  g.width = static_cast<int>(std::lround(width_m / res));
  g.height = static_cast<int>(std::lround(height_m / res));
  g.resolution_m = res;
  g.traversability.assign(static_cast<std::size_t>(g.width) * g.height, 255);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const double x = g.x_of(c), y = g.y_of(r);
      for (const Block& b : blocks) {
        if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1) g.traversability[g.index(c, r)] = 0;
      }
    }
  }
  if (elevation) {
    g.elevation_m.resize(g.traversability.size());
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width; ++c) g.elevation_m[g.index(c, r)] = static_cast<float>(elevation(g.x_of(c), g.y_of(r)));
    }
  }
  return MapSnapshot::build(std::move(g));
}

// 100 m x 100 m, 0.2 m cells, a few blocks.
inline const std::vector<Block> kBlocks = {{20, 20, 30, 45}, {55, 10, 60, 60}, {70, 70, 90, 75}, {10, 80, 40, 85}};

inline MapSnapshotPtr blocks_map() {
  static const MapSnapshotPtr map = make_map(100, 100, 0.2, kBlocks);
  return map;
}

// Rolling terrain: gentle hills (slopes up to ~8 degrees), blocks as obstacles.
inline MapSnapshotPtr hills_map() {
  static const MapSnapshotPtr map = make_map(100, 100, 0.2, kBlocks, [](double x, double y) {
    return 1.2 * std::sin(x / 9.0) * std::cos(y / 11.0) + 0.05 * x;
  });
  return map;
}

// A 0.2 m wall across x = 50 of a 100 m x 100 m map.
inline MapSnapshotPtr wall_map() { return make_map(100, 100, 0.2, {{50.0, 0.0, 50.2, 100.0}}); }

inline GoalTolerance tolerance(double along = 2.0, double cross = 1.0, double heading = 0.3, double speed = 1e9) {
  GoalTolerance t;
  t.along_track_m = along;
  t.cross_track_m = cross;
  t.heading_rad = heading;
  t.speed_mps = speed;
  return t;
}

// --- per-model random states (inside the 100 m maps, 3 m from their borders) ----------------------

template <class M>
typename M::State random_state(std::mt19937_64& rng);

template <>
inline Point2D::State random_state<Point2D>(std::mt19937_64& rng) {
  // On the lattice of the default step through the cell centres (exact binary fractions).
  std::uniform_int_distribution<int> cell(2, 97);
  return {cell(rng) + 0.5, cell(rng) + 0.5};
}
template <>
inline KinematicCar::State random_state<KinematicCar>(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(3, 97), ang(-kPi, kPi);
  return {pos(rng), pos(rng), ang(rng)};
}
template <>
inline KinodynamicCar::State random_state<KinodynamicCar>(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(3, 97), ang(-kPi, kPi), v(-9.9, 9.9);
  // A quarter of the states at small speeds, where edges change the speed's sign.
  const double speed = (rng() % 4 == 0) ? 0.1 * v(rng) : v(rng);
  return {pos(rng), pos(rng), ang(rng), speed};
}
template <>
inline Hovercraft::State random_state<Hovercraft>(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(3, 97), ang(-kPi, kPi), unit(-1, 1);
  const double sp = 5.0 * std::sqrt(std::abs(unit(rng))), dir = kPi * unit(rng);
  return {pos(rng), pos(rng), ang(rng), sp * std::cos(dir), sp * std::sin(dir), 1.5 * unit(rng)};
}

template <class M>
typename M::State random_valid_state(const M& m, std::mt19937_64& rng) {
  for (;;) {
    auto s = random_state<M>(rng);
    if (m.is_valid(s)) return s;
  }
}

// Largest per-dimension difference, angles compared on the circle.
template <class M>
double state_distance(const typename M::State& a, const typename M::State& b) {
  double d = 0;
  for (std::size_t i = 0; i < M::kDim; ++i) {
    d = std::max(d, M::kPeriodic[i] ? std::abs(angle_diff(a[i], b[i])) : std::abs(a[i] - b[i]));
  }
  return d;
}

template <class M>
bool angles_wrapped(const typename M::State& s) {
  for (std::size_t i = 0; i < M::kDim; ++i) {
    if (M::kPeriodic[i] && !(s[i] >= -kPi && s[i] < kPi)) return false;
  }
  return true;
}

// --- the default problem of each model (start near (10, 10), goal near (80, 50)) ------------------

inline Point2D make_point(MapSnapshotPtr map = blocks_map()) {
  return Point2D(map, Footprint{}, {10.5, 10.5}, {80.5, 50.5}, tolerance(1.5));
}
inline KinematicCar make_kinematic(MapSnapshotPtr map = blocks_map(), KinematicCarParams p = {}) {
  return KinematicCar(map, Footprint{}, {10, 10, 0.0}, {80, 50, 1.0}, tolerance(), std::move(p));
}
inline KinodynamicCar make_kinodynamic(MapSnapshotPtr map = hills_map(), KinodynamicCarParams p = {}) {
  return KinodynamicCar(map, Footprint{}, {10, 10, 0.0, 0.0}, {80, 50, 1.0, 0.0}, tolerance(2, 1, 0.3, 1.0),
                        std::move(p));
}
inline Hovercraft make_hovercraft(MapSnapshotPtr map = blocks_map(), HovercraftParams p = {}) {
  return Hovercraft(map, Footprint{1.5, 1.0}, {10, 10, 0.0, 0, 0, 0}, {80, 50, 1.0, 0, 0, 0}, tolerance(2, 1, 0.3, 0.5),
                    p);
}

}  // namespace bigha::model_test
