#pragma once
// A 2-D grid map: a traversability layer, an optional unknown-cell layer and an optional elevation
// layer, placed in the one world frame of bigha.
//
// World frame: REP 103. x points east (right on the picture), y north (up on the picture), angles
// are counter-clockwise from +x; metres and radians.
//
// Cells: (origin_x_m, origin_y_m) is the lower-left (south-west) corner of the map, as map.yaml's
// `origin` in ROS. Grid rows count from the SOUTH: cell (col c, row r) covers
//   x in [origin_x_m + c*res, origin_x_m + (c+1)*res),  y in [origin_y_m + r*res, origin_y_m + (r+1)*res),
// and the layers are row-major from the southern row (index = row * width + col), like
// nav_msgs/OccupancyGrid's data. A picture's rows run the other way (its row 0 is the top, the
// northern edge): the loaders flip image rows once when they read a file and the renderer flips once
// when it draws (image_row_of / row_of_image_row), and nothing else converts. Because grid rows grow
// with y, a model's `x += v cos(theta), y += v sin(theta)` and the collision code read the grid
// without any frame conversion.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace bigha {

// Cell sizes GridMap::validate accepts, metres. Far below it cell indices of points within a vehicle's
// length of the map overflow int (undefined behaviour at 1e-300 m; found with fuzz/fuzz_request), and
// one footprint check costs (footprint / resolution)^2: 3 s for a car on 1 um cells, 40 ms for a
// 100 m footprint (the largest a request may give) on 1 mm cells.
inline constexpr double kMinResolutionM = 1e-3;
inline constexpr double kMaxResolutionM = 1e6;

// The traversability an unknown cell gets when its map allows driving through unknown cells: the
// least traversable free value, so that a model that weighs traversability (none does yet) avoids
// unknown space where it can, as Nav2 Smac's allow_unknown does with its unknown cost.
inline constexpr uint8_t kUnknownDrivableTraversability = 1;

struct GridMap {
  int width = 0;                 // cells along x (columns, west to east)
  int height = 0;                // cells along y (rows, south to north)
  double resolution_m = 0.1;     // edge length of one square cell, metres
  double origin_x_m = 0.0;       // x of the map's lower-left (south-west) corner, metres
  double origin_y_m = 0.0;       // y of the map's lower-left (south-west) corner, metres
  // Traversability per cell, row-major from the southern row: 0 = obstacle, 1..255 = free, where 255
  // is fully traversable (cost maps may use intermediate values; the models treat every non-zero
  // value as drivable).
  std::vector<uint8_t> traversability;
  // Optional, same order: 1 where the map does not know the cell (nav_msgs/OccupancyGrid's -1, an
  // image pixel between map.yaml's thresholds), 0 where it does; empty = every cell is known. An
  // unknown cell's traversability is decided by allow_unknown (apply_unknown_policy), not stored.
  std::vector<uint8_t> unknown;
  // Whether a path may cross unknown cells. Default false: bigha promises that every state of a path
  // it emits is collision free, which it cannot check in unmapped space (Nav2 Smac defaults to true).
  bool allow_unknown = false;
  // Optional elevation per cell in metres, same order; empty when the map has none.
  std::vector<float> elevation_m;

  bool empty() const { return width <= 0 || height <= 0; }
  bool has_elevation() const { return !elevation_m.empty(); }
  bool has_unknown() const { return !unknown.empty(); }
  std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * width + col; }
  bool in_bounds(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  bool is_unknown_cell(int col, int row) const { return has_unknown() && in_bounds(col, row) && unknown[index(col, row)] != 0; }
  double width_m() const { return width * resolution_m; }
  double height_m() const { return height * resolution_m; }

  // Column/row of the cell holding the point (x, y) in metres (may lie outside the map).
  int col_of(double x_m) const { return static_cast<int>(std::floor((x_m - origin_x_m) / resolution_m)); }
  int row_of(double y_m) const { return static_cast<int>(std::floor((y_m - origin_y_m) / resolution_m)); }
  // Centre of a cell in metres.
  double x_of(int col) const { return origin_x_m + (col + 0.5) * resolution_m; }
  double y_of(int row) const { return origin_y_m + (row + 0.5) * resolution_m; }
  // A picture of the map has its row 0 at the top (north): grid row r is picture row height-1-r.
  int image_row_of(int row) const { return height - 1 - row; }
  int row_of_image_row(int image_row) const { return height - 1 - image_row; }

  bool contains(double x_m, double y_m) const {
    return std::isfinite(x_m) && std::isfinite(y_m) && x_m >= origin_x_m && y_m >= origin_y_m &&
           x_m < origin_x_m + width_m() && y_m < origin_y_m + height_m();
  }
  // Outside the map counts as obstacle.
  bool is_free_cell(int col, int row) const { return in_bounds(col, row) && traversability[index(col, row)] != 0; }
  bool is_free_point(double x_m, double y_m) const { return is_free_cell(col_of(x_m), row_of(y_m)); }

  // Bilinear elevation at a point (metres), clamped at the map border. Requires has_elevation().
  double elevation_at(double x_m, double y_m) const;

  // Throws std::invalid_argument naming what is wrong (sizes, a resolution that is not finite or not in
  // [kMinResolutionM, kMaxResolutionM], an origin or far edge (origin + size * resolution) that is
  // not finite, a layer of the wrong size, non-finite elevation).
  void validate() const;
};

// Gives every unknown cell the traversability its map's allow_unknown decides: 0 (an obstacle) when
// false, kUnknownDrivableTraversability when true. MapSnapshot::build calls it, so the collision
// checks, the distance field and the models see unknown cells as the policy says and need no test
// of their own. Idempotent.
void apply_unknown_policy(GridMap& map);

// Writes patch's cells over map's, with the patch's lower-left (south-west) cell at (col, row): its
// traversability, its elevation when it has some (else the map's stays), and its unknown cells (a
// patch without an unknown layer makes its cells known). The caller has checked that the patch fits
// (inside the map, layer sizes, elevation only onto a map with elevation).
void write_patch(GridMap& map, int col, int row, const GridMap& patch);

}  // namespace bigha
