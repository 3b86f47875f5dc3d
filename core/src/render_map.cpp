// The map picture: cells north up (the one place besides the loaders where grid rows meet picture
// rows), elevation shading, and the world axes' origin.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <stdexcept>

#include "bigha/core/render.hpp"

namespace bigha {
namespace {

uint8_t to_byte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

constexpr Rgb kAxisX{200, 30, 30};
constexpr Rgb kAxisY{20, 140, 40};
constexpr Rgb kHalo{255, 255, 255};

// Elevation tint and hill shade of the cell (c, r) (grid rows, r grows north).
class GroundShader {
 public:
  explicit GroundShader(const GridMap& map) : map_(map) {
    const auto [lo, hi] = std::minmax_element(map.elevation_m.begin(), map.elevation_m.end());
    e_min_ = *lo;
    e_max_ = std::max(*hi, *lo + 1e-3f);
  }
  Rgb at(int c, int r) const {
    const double gx = (elevation(c + 1, r) - elevation(c - 1, r)) / (2 * map_.resolution_m);
    const double gy = (elevation(c, r + 1) - elevation(c, r - 1)) / (2 * map_.resolution_m);  // northwards
    const double n = std::sqrt(gx * gx + gy * gy + 1);
    // normal (-gx, -gy, 1) . light from the north-west (-0.5, 0.5, 0.707)
    const double lit = (gx * 0.5 - gy * 0.5 + 0.7071) / n;
    const double shade = std::clamp(0.55 + 0.45 * lit / 0.7071, 0.35, 1.2);
    const double t = (elevation(c, r) - e_min_) / (e_max_ - e_min_);
    return {to_byte((150 + 60 * t) * shade), to_byte((195 - 5 * t) * shade), to_byte((125 + 25 * t) * shade)};
  }

 private:
  float elevation(int c, int r) const {
    return map_.elevation_m[map_.index(std::clamp(c, 0, map_.width - 1), std::clamp(r, 0, map_.height - 1))];
  }
  const GridMap& map_;
  float e_min_ = 0, e_max_ = 1;
};

// "(x, y)" in metres; snprintf, as GCC 12 warns falsely (-Wrestrict) about string concatenation here.
std::string point_text(double x, double y) {
  auto tidy = [](double v) { return std::abs(v) < 5e-10 ? 0.0 : v; };
  char text[64];
  std::snprintf(text, sizeof text, "(%g, %g)", tidy(x), tidy(y));
  return text;
}

// x and y arrows from the world origin, or from the map's lower-left corner when the origin lies
// outside the map, labelled with the point's world coordinates.
void draw_axes_origin(RgbImage& img, const GridMap& map) {
  const MapToPixel& m = img.map_to_pixel();
  const bool origin_inside = 0.0 >= map.origin_x_m && 0.0 <= map.origin_x_m + map.width_m() && 0.0 >= map.origin_y_m &&
                             0.0 <= map.origin_y_m + map.height_m();
  const double wx = origin_inside ? 0.0 : map.origin_x_m, wy = origin_inside ? 0.0 : map.origin_y_m;
  const double size = std::clamp(std::min(img.width(), img.height()) / 25.0, 6.0, 16.0);  // small on small pictures
  const double arm = 3.0 * size;
  // Kept a little inside the picture so that a marker on the map's corner stays visible.
  const double inset = 0.5 * size;
  const double px = std::clamp(m.x_px(wx), inset, std::max(inset, img.width() - arm - inset));
  const double py = std::clamp(m.y_px(wy), arm + inset, std::max(arm + inset, img.height() - inset));
  for (const auto& [colour, width] : {std::pair{kHalo, 5.0}, std::pair{Rgb{}, 2.0}}) {
    const bool halo = width > 3;
    img.draw_line(px, py, px + arm, py, halo ? colour : kAxisX, width);
    img.draw_line(px + arm, py, px + arm - 0.3 * size, py - 0.25 * size, halo ? colour : kAxisX, width);
    img.draw_line(px + arm, py, px + arm - 0.3 * size, py + 0.25 * size, halo ? colour : kAxisX, width);
    img.draw_line(px, py, px, py - arm, halo ? colour : kAxisY, width);
    img.draw_line(px, py - arm, px - 0.25 * size, py - arm + 0.3 * size, halo ? colour : kAxisY, width);
    img.draw_line(px, py - arm, px + 0.25 * size, py - arm + 0.3 * size, halo ? colour : kAxisY, width);
  }
  img.fill_circle(px, py, 0.25 * size, Rgb{});
  const std::string label = point_text(wx, wy);
  const TextSize ts = RgbImage::measure_text(label, size);
  const double lx = px + 0.4 * size, ly = py - 1.2 * size - ts.height_px * 0.5;
  img.fill_rect(lx - 2, ly, ts.width_px + 4, ts.height_px, kHalo, 0.75);
  img.draw_text(lx, ly, label, Rgb{}, size);
  img.draw_text(px + arm + 0.2 * size, py - 0.6 * size, "x", kAxisX, size);
  img.draw_text(px + 0.35 * size, py - arm - 0.5 * size, "y", kAxisY, size);
}

}  // namespace

RgbImage render_map(const GridMap& map, int max_side_px) {
  if (map.empty() || map.traversability.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw std::invalid_argument("render_map: the map is empty or its traversability layer has the wrong size");
  }
  const int longest = std::max(map.width, map.height);
  const int max_side = std::max(1, max_side_px);
  // Pixels per cell: a whole number when enlarging (crisp cells), a fraction when shrinking.
  const double px_per_cell = longest <= max_side ? static_cast<double>(max_side / longest)
                                                 : static_cast<double>(max_side) / longest;
  const int out_w = std::max(1, static_cast<int>(std::floor(map.width * px_per_cell)));
  const int out_h = std::max(1, static_cast<int>(std::floor(map.height * px_per_cell)));
  RgbImage image(out_w, out_h);
  image.set_map_to_pixel({map.origin_x_m, map.origin_y_m + map.height_m(), px_per_cell / map.resolution_m});

  std::optional<GroundShader> ground;
  if (map.has_elevation()) ground.emplace(map);
  for (int py = 0; py < out_h; ++py) {
    // Picture rows run from the north: picture row py shows image rows ir0..ir1 of the map.
    const int ir0 = std::min(map.height - 1, static_cast<int>(py / px_per_cell));
    const int ir1 = std::clamp(static_cast<int>(std::ceil((py + 1) / px_per_cell)) - 1, ir0, map.height - 1);
    const int r_north = map.row_of_image_row(ir0), r_south = map.row_of_image_row(ir1);
    for (int px = 0; px < out_w; ++px) {
      const int c0 = std::min(map.width - 1, static_cast<int>(px / px_per_cell));
      const int c1 = std::clamp(static_cast<int>(std::ceil((px + 1) / px_per_cell)) - 1, c0, map.width - 1);
      uint8_t t = 255;
      bool obstacle = false, unknown = false;
      for (int r = r_south; r <= r_north; ++r) {
        for (int c = c0; c <= c1; ++c) {
          if (map.is_unknown_cell(c, r)) {
            unknown = true;
          } else {
            t = std::min(t, map.traversability[map.index(c, r)]);
            obstacle = obstacle || t == 0;
          }
        }
      }
      Rgb colour;
      if (obstacle) {
        colour = kMapObstacleColour;
      } else if (unknown) {
        colour = kMapUnknownColour;
      } else if (ground) {
        const Rgb g = ground->at((c0 + c1) / 2, (r_south + r_north) / 2);
        const double k = 0.55 + 0.45 * t / 255.0;  // costlier ground is darker
        colour = {to_byte(g.r * k), to_byte(g.g * k), to_byte(g.b * k)};
      } else {
        const uint8_t grey = to_byte(70 + 170 * t / 255.0);
        colour = {grey, grey, grey};
      }
      image.set(px, py, colour);
    }
  }
  draw_axes_origin(image, map);
  return image;
}

}  // namespace bigha
