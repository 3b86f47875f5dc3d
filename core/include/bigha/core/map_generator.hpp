#pragma once
// Procedural maps, so demos and tests run without the real map files.
//
// Both generators are deterministic for a seed on every platform: they draw from std::mt19937_64
// (whose output the standard fixes) through their own uniform formulas, never through the standard
// library's distributions, whose results differ between implementations.
//
// Lengths are metres; the layout is designed in metres and rasterised at resolution_m, so a different
// resolution gives the same city at a different pixel size. Frame as in grid_map.hpp: REP 103, origin
// (0, 0) at the lower-left (south-west) corner, x east along columns, y north along grid rows.
#include <cstdint>
#include <vector>

#include "bigha/core/grid_map.hpp"

namespace bigha {

// A start/goal pair known to be collision free for the default 2.6 m x 1.6 m car and far apart.
// City: (x, y, theta) for the kinematic car. Terrain: (x, y, theta, v) for the kinodynamic car (drop
// v for the kinematic car). Metres, radians, metres per second.
struct DemoProblem {
  std::vector<double> start;
  std::vector<double> goal;
};

// A closed-open interval of cells [begin, end).
struct CellSpan {
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
};

// A rectangle of cells: columns [col0, col1) x rows [row0, row1).
struct CellRect {
  int col0 = 0, row0 = 0, col1 = 0, row1 = 0;
};

// The design of a city map, before rasterisation.
//
// Streets run along both axes; between them lie blocks holding one or two rectangular buildings
// (or none: a square). A wall (kCityWallThickness thick) runs the full height of the map down the
// middle of the central, extra-wide vertical street, splitting the map into a west and an east half.
// Its only opening is the gap rows [gap_rows), kCityGapWidth wide, centred on a horizontal street, so
// a car must thread it to cross. The demo starts in the south-west corner (small x and y) and ends in
// the north-east.
struct CityLayout {
  int width = 0, height = 0;         // cells
  double resolution_m = 0.1;
  std::vector<CellSpan> street_cols;  // vertical streets (column spans), west to east
  std::vector<CellSpan> street_rows;  // horizontal streets (row spans), south to north
  std::vector<CellRect> buildings;
  CellSpan wall_cols;                 // columns of the wall
  CellSpan gap_rows;                  // rows of the wall's single opening
  DemoProblem demo;
};

inline constexpr double kCityWallThickness = 1.0;  // metres
inline constexpr double kCityGapWidth = 3.5;       // metres: a 1.6 m wide car has 0.95 m each side
inline constexpr double kCityMinSide = 40.0;       // metres: smaller cities do not fit the design

// Throws std::invalid_argument when the map is smaller than kCityMinSide metres on a side or larger
// than 20000 cells, or the resolution is not in (0, 0.5] metres per cell.
CityLayout city_layout(uint64_t seed, int width = 600, int height = 600, double resolution_m = 0.1);
// Traversability 255 on streets and squares, 0 on buildings and the wall; no elevation.
GridMap generate_city_map(uint64_t seed, int width = 600, int height = 600, double resolution_m = 0.1);
DemoProblem city_demo_problem(uint64_t seed, int width = 600, int height = 600, double resolution_m = 0.1);

// Rolling terrain: a few seeded Gaussian hills and hollows plus two long sinusoidal swells, a few
// metres of relief, scaled down if needed so no slope between neighbouring cells exceeds
// kTerrainMaxSlopeDeg. Traversability: scattered clusters of round obstacles (trees, rocks, 0.3 to
// 0.8 m radius), kept kTerrainClearRadius away from the demo start and goal.
inline constexpr double kTerrainMaxSlopeDeg = 18.0;
inline constexpr double kTerrainClearRadius = 4.0;  // metres
inline constexpr double kTerrainMinSide = 20.0;     // metres

// Throws std::invalid_argument like the city generator, with kTerrainMinSide as the least side.
GridMap generate_terrain_map(uint64_t seed, int width = 400, int height = 400, double resolution_m = 0.1);
// Start near the south-west corner heading north-east, goal near the north-east corner, both at 3 m/s.
// Depends only on the map's size, not the seed.
DemoProblem terrain_demo_problem(int width = 400, int height = 400, double resolution_m = 0.1);

}  // namespace bigha
