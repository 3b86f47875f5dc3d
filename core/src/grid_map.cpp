#include "bigha/core/grid_map.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace bigha {

double GridMap::elevation_at(double x_m, double y_m) const {
  // Cell centres are the sample points of the elevation layer.
  const double fx = std::clamp((x_m - origin_x_m) / resolution_m - 0.5, 0.0, static_cast<double>(width - 1));
  const double fy = std::clamp((y_m - origin_y_m) / resolution_m - 0.5, 0.0, static_cast<double>(height - 1));
  const int c0 = static_cast<int>(fx);
  const int r0 = static_cast<int>(fy);
  const int c1 = std::min(c0 + 1, width - 1);
  const int r1 = std::min(r0 + 1, height - 1);
  const double tx = fx - c0;
  const double ty = fy - r0;
  const double e00 = elevation_m[index(c0, r0)];
  const double e10 = elevation_m[index(c1, r0)];
  const double e01 = elevation_m[index(c0, r1)];
  const double e11 = elevation_m[index(c1, r1)];
  return (1 - ty) * ((1 - tx) * e00 + tx * e10) + ty * ((1 - tx) * e01 + tx * e11);
}

void GridMap::validate() const {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("map size must be positive, got " + std::to_string(width) + " x " +
                                std::to_string(height) + " cells");
  }
  if (!std::isfinite(resolution_m) || resolution_m <= 0) {
    throw std::invalid_argument("map resolution must be a positive number of metres per cell, got " +
                                std::to_string(resolution_m));
  }
  if (!(resolution_m >= kMinResolutionM && resolution_m <= kMaxResolutionM)) {
    std::ostringstream out;
    out << "map resolution must be " << kMinResolutionM << " to " << kMaxResolutionM << " metres per cell, got "
        << resolution_m;
    throw std::invalid_argument(out.str());
  }
  if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m)) {
    throw std::invalid_argument("map origin must be finite");
  }
  // The far edges too: with them infinite, contains() holds for points whose cell index overflows int.
  if (!std::isfinite(origin_x_m + width_m()) || !std::isfinite(origin_y_m + height_m())) {
    std::ostringstream out;
    out << "map extent is not finite: origin (" << origin_x_m << ", " << origin_y_m << ") plus " << width << " x "
        << height << " cells of " << resolution_m << " m";
    throw std::invalid_argument(out.str());
  }
  const std::size_t cells = static_cast<std::size_t>(width) * height;
  if (traversability.size() != cells) {
    throw std::invalid_argument("traversability layer holds " + std::to_string(traversability.size()) +
                                " cells, expected " + std::to_string(cells));
  }
  if (!unknown.empty() && unknown.size() != cells) {
    throw std::invalid_argument("unknown-cell layer holds " + std::to_string(unknown.size()) + " cells, expected " +
                                std::to_string(cells) + " (or none)");
  }
  if (!elevation_m.empty()) {
    if (elevation_m.size() != cells) {
      throw std::invalid_argument("elevation layer holds " + std::to_string(elevation_m.size()) +
                                  " cells, expected " + std::to_string(cells));
    }
    for (std::size_t i = 0; i < cells; ++i) {
      if (!std::isfinite(elevation_m[i])) {
        throw std::invalid_argument("elevation at cell (" + std::to_string(i % width) + ", " +
                                    std::to_string(i / width) + ") is not finite");
      }
    }
  }
}

void apply_unknown_policy(GridMap& map) {
  const uint8_t value = map.allow_unknown ? kUnknownDrivableTraversability : 0;
  for (std::size_t i = 0; i < map.unknown.size() && i < map.traversability.size(); ++i) {
    if (map.unknown[i] != 0) map.traversability[i] = value;
  }
}

void write_patch(GridMap& map, int col, int row, const GridMap& patch) {
  if (patch.has_unknown() && !map.has_unknown()) map.unknown.assign(map.traversability.size(), 0);
  for (int r = 0; r < patch.height; ++r) {
    const auto src = static_cast<std::ptrdiff_t>(patch.index(0, r));
    const auto dst = static_cast<std::ptrdiff_t>(map.index(col, row + r));
    std::copy_n(patch.traversability.begin() + src, patch.width, map.traversability.begin() + dst);
    if (patch.has_elevation()) std::copy_n(patch.elevation_m.begin() + src, patch.width, map.elevation_m.begin() + dst);
    if (patch.has_unknown()) {
      std::copy_n(patch.unknown.begin() + src, patch.width, map.unknown.begin() + dst);
    } else if (map.has_unknown()) {
      std::fill_n(map.unknown.begin() + dst, patch.width, uint8_t{0});
    }
  }
}

}  // namespace bigha
