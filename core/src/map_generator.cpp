#include "bigha/core/map_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace bigha {
namespace {

constexpr int kMaxSideCells = 20000;

// Uniform draws from the standard-fixed mt19937_64 stream with our own formulas, so a seed gives the
// same map with every standard library.
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int below(int n) { return static_cast<int>(engine_() % static_cast<uint64_t>(n)); }  // [0, n)
  bool chance(double p) { return unit() < p; }

 private:
  std::mt19937_64 engine_;
};

void check_size(const char* what, int width, int height, double resolution_m, double min_side_m) {
  const std::string name(what);
  if (!std::isfinite(resolution_m) || resolution_m <= 0 || resolution_m > 0.5) {
    throw std::invalid_argument(name + ": resolution must be in (0, 0.5] metres per cell, got " +
                                std::to_string(resolution_m));
  }
  if (width > kMaxSideCells || height > kMaxSideCells) {
    throw std::invalid_argument(name + ": at most " + std::to_string(kMaxSideCells) + " cells a side, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  if (width * resolution_m < min_side_m || height * resolution_m < min_side_m) {
    throw std::invalid_argument(name + ": the map must be at least " + std::to_string(min_side_m) +
                                " m on each side, got " + std::to_string(width * resolution_m) + " x " +
                                std::to_string(height * resolution_m) + " m");
  }
}

// --- City ---------------------------------------------------------------------------------------

constexpr double kStreetMin = 6.0, kStreetMax = 10.0;  // metres, like Moving AI street maps at 0.1 m/cell
constexpr double kBlockMin = 8.0, kBlockNominalMin = 10.0, kBlockNominalMax = 18.0;
constexpr double kCentralStreet = 12.0;  // the wall's street: 5.5 m lanes either side of a 1 m wall

// Splits the axis interval [lo_m, hi_m) into alternating streets and blocks and returns the street
// spans in cells. The interval starts (ends) with a street when street_first (street_last), else
// with a block. Street widths are drawn in [6, 10] m; blocks share the rest in proportion to nominal
// sizes drawn in [10, 18] m, and are at least 8 m long.
std::vector<CellSpan> lay_out_axis(Rng& rng, double lo_m, double hi_m, bool street_first, bool street_last,
                                   double resolution_m) {
  const double length = hi_m - lo_m;
  const double mean_pair = 0.5 * (kStreetMin + kStreetMax) + 0.5 * (kBlockNominalMin + kBlockNominalMax);
  int blocks = std::max(1, static_cast<int>(std::lround(length / mean_pair)));
  auto streets_for = [&](int k) { return k - 1 + (street_first ? 1 : 0) + (street_last ? 1 : 0); };
  while (blocks > 1 && length - streets_for(blocks) * kStreetMax < blocks * kBlockMin) --blocks;

  const int streets = streets_for(blocks);
  std::vector<double> street_w(streets), block_w(blocks);
  double street_total = 0;
  for (double& w : street_w) street_total += (w = rng.uniform(kStreetMin, kStreetMax));
  double nominal_total = 0;
  for (double& b : block_w) nominal_total += (b = rng.uniform(kBlockNominalMin, kBlockNominalMax));
  const double block_scale = (length - street_total) / nominal_total;
  for (double& b : block_w) b *= block_scale;

  std::vector<CellSpan> spans;
  double pos = lo_m;
  auto to_cell = [&](double m) { return static_cast<int>(std::lround(m / resolution_m)); };
  int s = 0;
  auto add_street = [&] {
    spans.push_back({to_cell(pos), to_cell(pos + street_w[s])});
    pos += street_w[s++];
  };
  if (street_first) add_street();
  for (int b = 0; b < blocks; ++b) {
    pos += block_w[b];
    if (b + 1 < blocks || street_last) add_street();
  }
  if (street_last) spans.back().end = to_cell(hi_m);  // absorb rounding so the edge street is exact
  return spans;
}

// Complement of the street spans inside [0, n): the blocks.
std::vector<CellSpan> blocks_between(const std::vector<CellSpan>& streets, int n) {
  std::vector<CellSpan> blocks;
  int pos = 0;
  for (const CellSpan& s : streets) {
    if (s.begin > pos) blocks.push_back({pos, s.begin});
    pos = std::max(pos, s.end);
  }
  if (pos < n) blocks.push_back({pos, n});
  return blocks;
}

// Splits [lo, hi) into n buildings with alleys 1 to 2.5 m wide between them: building i spans
// cells [edges[2i], edges[2i + 1]).
std::vector<int> split_with_alleys(Rng& rng, int lo, int hi, int n, double resolution_m) {
  std::vector<int> alleys(n - 1);
  int alley_total = 0;
  for (int& a : alleys) alley_total += (a = std::max(1, static_cast<int>(std::lround(rng.uniform(1.0, 2.5) / resolution_m))));
  std::vector<double> weights(n);
  double weight_total = 0;
  for (double& w : weights) weight_total += (w = rng.uniform(0.7, 1.3));
  const double room = hi - lo - alley_total;
  std::vector<int> edges;
  double pos = lo;
  for (int i = 0; i < n; ++i) {
    const double len = room * weights[i] / weight_total;
    edges.push_back(static_cast<int>(std::lround(pos)));
    edges.push_back(i + 1 < n ? static_cast<int>(std::lround(pos + len)) : hi);
    pos += len + (i + 1 < n ? alleys[i] : 0);
  }
  return edges;
}

// A block holds a grid of up to 3 x 3 buildings separated by alleys 1 to 2.5 m wide (often narrower
// than a car: dead ends for the planner), set back up to 1 m from the street; a few blocks are
// squares and a few buildings are missing (yards).
void add_buildings(Rng& rng, const CellSpan& xs, const CellSpan& ys, double resolution_m,
                   std::vector<CellRect>& out) {
  if (rng.chance(0.1)) return;
  const int setback = static_cast<int>(std::lround(rng.uniform(0.0, 1.0) / resolution_m));
  const int c0 = xs.begin + setback, c1 = xs.end - setback;
  const int r0 = ys.begin + setback, r1 = ys.end - setback;
  if (c1 - c0 < 2 || r1 - r0 < 2) return;
  constexpr double kMinBuilding = 4.5;  // metres
  auto pieces = [&](int cells) {
    const int most = std::clamp(static_cast<int>(cells * resolution_m / (kMinBuilding + 2.5)), 1, 3);
    return 1 + rng.below(most);
  };
  const int nx = pieces(c1 - c0), ny = pieces(r1 - r0);
  const std::vector<int> cols = split_with_alleys(rng, c0, c1, nx, resolution_m);
  const std::vector<int> rows = split_with_alleys(rng, r0, r1, ny, resolution_m);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      if (nx * ny > 1 && rng.chance(0.1)) continue;
      if (cols[2 * i + 1] > cols[2 * i] && rows[2 * j + 1] > rows[2 * j]) {
        out.push_back({cols[2 * i], rows[2 * j], cols[2 * i + 1], rows[2 * j + 1]});
      }
    }
  }
}

double span_centre_m(const CellSpan& s, double resolution_m) { return 0.5 * (s.begin + s.end) * resolution_m; }

// --- Terrain ------------------------------------------------------------------------------------

struct Hill {
  double x, y, amplitude, sigma;
};
struct Swell {
  double amplitude, kx, ky, phase;
};

}  // namespace

CityLayout city_layout(uint64_t seed, int width, int height, double resolution_m) {
  check_size("city map", width, height, resolution_m, kCityMinSide);
  Rng rng(seed);
  CityLayout city;
  city.width = width;
  city.height = height;
  city.resolution_m = resolution_m;
  const double width_m = width * resolution_m;
  const double height_m = height * resolution_m;

  // The central street holding the wall, near the middle, then the streets of each half.
  const double centre = 0.5 * width_m + rng.uniform(-0.05, 0.05) * width_m;
  const double central_lo = centre - 0.5 * kCentralStreet;
  const double central_hi = centre + 0.5 * kCentralStreet;
  auto cell = [&](double m) { return static_cast<int>(std::lround(m / resolution_m)); };
  city.street_cols = lay_out_axis(rng, 0.0, central_lo, true, false, resolution_m);
  city.street_cols.push_back({cell(central_lo), cell(central_hi)});
  for (const CellSpan& s : lay_out_axis(rng, central_hi, width_m, false, true, resolution_m)) city.street_cols.push_back(s);
  city.street_rows = lay_out_axis(rng, 0.0, height_m, true, true, resolution_m);

  for (const CellSpan& xs : blocks_between(city.street_cols, width)) {
    for (const CellSpan& ys : blocks_between(city.street_rows, height)) add_buildings(rng, xs, ys, resolution_m, city.buildings);
  }

  const int wall = std::max(1, cell(kCityWallThickness));
  const int wall_begin = cell(centre) - wall / 2;
  city.wall_cols = {wall_begin, wall_begin + wall};
  // The gap opens onto an inner horizontal street, so a car can drive straight through it.
  const int inner_streets = static_cast<int>(city.street_rows.size()) - 2;
  const CellSpan& gap_street = city.street_rows[1 + (inner_streets > 0 ? rng.below(inner_streets) : 0)];
  const int gap = cell(kCityGapWidth);
  const int gap_begin = (gap_street.begin + gap_street.end - gap) / 2;
  city.gap_rows = {gap_begin, gap_begin + gap};

  // South-west corner (the first street row, at small y) to north-east corner: both are street crossings.
  const CellSpan& west = city.street_cols.front();
  const CellSpan& east = city.street_cols.back();
  const CellSpan& south = city.street_rows.front();
  const CellSpan& north = city.street_rows.back();
  city.demo.start = {span_centre_m(west, resolution_m), span_centre_m(south, resolution_m), 0.0};
  city.demo.goal = {span_centre_m(east, resolution_m), span_centre_m(north, resolution_m), 0.0};
  return city;
}

GridMap generate_city_map(uint64_t seed, int width, int height, double resolution_m) {
  const CityLayout city = city_layout(seed, width, height, resolution_m);
  GridMap map;
  map.width = width;
  map.height = height;
  map.resolution_m = resolution_m;
  map.traversability.assign(static_cast<std::size_t>(width) * height, 255);
  auto block_out = [&](int c0, int r0, int c1, int r1) {
    for (int r = std::max(0, r0); r < std::min(height, r1); ++r) {
      for (int c = std::max(0, c0); c < std::min(width, c1); ++c) map.traversability[map.index(c, r)] = 0;
    }
  };
  for (const CellRect& b : city.buildings) block_out(b.col0, b.row0, b.col1, b.row1);
  block_out(city.wall_cols.begin, 0, city.wall_cols.end, city.gap_rows.begin);
  block_out(city.wall_cols.begin, city.gap_rows.end, city.wall_cols.end, height);
  return map;
}

DemoProblem city_demo_problem(uint64_t seed, int width, int height, double resolution_m) {
  return city_layout(seed, width, height, resolution_m).demo;
}

DemoProblem terrain_demo_problem(int width, int height, double resolution_m) {
  const double w = width * resolution_m;
  const double h = height * resolution_m;
  const double margin = 5.0;
  const double heading = std::atan2(h - 2 * margin, w - 2 * margin);
  return DemoProblem{{margin, margin, heading, 3.0}, {w - margin, h - margin, heading, 3.0}};
}

GridMap generate_terrain_map(uint64_t seed, int width, int height, double resolution_m) {
  check_size("terrain map", width, height, resolution_m, kTerrainMinSide);
  Rng rng(seed);
  const double width_m = width * resolution_m;
  const double height_m = height * resolution_m;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;

  std::vector<Hill> hills(6 + rng.below(5));
  for (Hill& hill : hills) {
    hill.x = rng.uniform(-0.1, 1.1) * width_m;
    hill.y = rng.uniform(-0.1, 1.1) * height_m;
    hill.amplitude = rng.uniform(0.8, 2.5) * (rng.chance(0.7) ? 1.0 : -1.0);  // mostly hills, some hollows
    hill.sigma = rng.uniform(4.0, 9.0);
  }
  Swell swells[2];
  for (Swell& swell : swells) {
    const double wavelength = rng.uniform(15.0, 35.0);
    const double direction = rng.uniform(0.0, kTwoPi);
    swell.amplitude = rng.uniform(0.3, 0.8);
    swell.kx = kTwoPi / wavelength * std::cos(direction);
    swell.ky = kTwoPi / wavelength * std::sin(direction);
    swell.phase = rng.uniform(0.0, kTwoPi);
  }

  GridMap map;
  map.width = width;
  map.height = height;
  map.resolution_m = resolution_m;
  map.traversability.assign(static_cast<std::size_t>(width) * height, 255);
  map.elevation_m.resize(map.traversability.size());
  std::vector<double> relief(map.traversability.size());
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const double x = map.x_of(c), y = map.y_of(r);
      double e = 0;
      for (const Hill& hill : hills) {
        const double dx = x - hill.x, dy = y - hill.y;
        e += hill.amplitude * std::exp(-(dx * dx + dy * dy) / (2 * hill.sigma * hill.sigma));
      }
      for (const Swell& swell : swells) e += swell.amplitude * std::sin(swell.kx * x + swell.ky * y + swell.phase);
      relief[map.index(c, r)] = e;
    }
  }
  // Flatten the whole relief if its steepest cell-to-cell slope exceeds the design limit.
  double max_slope = 0;
  for (int r = 0; r + 1 < height; ++r) {
    for (int c = 0; c + 1 < width; ++c) {
      const double e = relief[map.index(c, r)];
      const double gx = (relief[map.index(c + 1, r)] - e) / resolution_m;
      const double gy = (relief[map.index(c, r + 1)] - e) / resolution_m;
      max_slope = std::max(max_slope, std::hypot(gx, gy));
    }
  }
  const double slope_limit = std::tan(kTerrainMaxSlopeDeg * std::numbers::pi / 180.0);
  const double scale = max_slope > slope_limit ? slope_limit / max_slope : 1.0;
  constexpr double kBaseElevation = 10.0;  // metres; keeps elevations positive
  for (std::size_t i = 0; i < relief.size(); ++i) map.elevation_m[i] = static_cast<float>(kBaseElevation + scale * relief[i]);

  // Clusters of trees and rocks, none within kTerrainClearRadius of the demo start and goal.
  const DemoProblem demo = terrain_demo_problem(width, height, resolution_m);
  const int clusters = std::max(1, static_cast<int>(std::lround(width_m * height_m / 80.0)));
  for (int k = 0; k < clusters; ++k) {
    const double cx = rng.uniform(0.0, width_m), cy = rng.uniform(0.0, height_m);
    const int items = 2 + rng.below(5);
    for (int i = 0; i < items; ++i) {
      const double rho = 2.5 * std::sqrt(rng.unit()), phi = rng.uniform(0.0, kTwoPi);
      const double ox = cx + rho * std::cos(phi), oy = cy + rho * std::sin(phi);
      const double radius = rng.uniform(0.3, 0.8);
      bool near_demo = false;
      for (const auto* pose : {&demo.start, &demo.goal}) {
        near_demo |= std::hypot(ox - (*pose)[0], oy - (*pose)[1]) < kTerrainClearRadius + radius;
      }
      if (near_demo) continue;
      const int c0 = std::max(0, map.col_of(ox - radius)), c1 = std::min(width - 1, map.col_of(ox + radius));
      const int r0 = std::max(0, map.row_of(oy - radius)), r1 = std::min(height - 1, map.row_of(oy + radius));
      for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
          if (std::hypot(map.x_of(c) - ox, map.y_of(r) - oy) <= radius) map.traversability[map.index(c, r)] = 0;
        }
      }
    }
  }
  return map;
}

}  // namespace bigha
