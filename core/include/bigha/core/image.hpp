#pragma once
// A picture for maps, trees and paths: an RGB raster drawn with cairo (anti-aliased lines, discs,
// rectangles and DejaVu Sans text) and written as PNG.
//
// Picture coordinates are cairo's: (0, 0) is the upper-left corner, x grows right and y DOWN; the
// pixel (i, j) covers [i, i + 1) x [j, j + 1). World metres (REP 103, y up) reach the picture only
// through MapToPixel, which flips y once: nothing else converts.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace bigha {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// Where world metres land on a picture with north up: x_px = (x - west_x_m) * px_per_m,
// y_px = (north_y_m - y) * px_per_m.
struct MapToPixel {
  double west_x_m = 0.0;   // world x drawn at picture x = 0
  double north_y_m = 0.0;  // world y drawn at picture y = 0 (the top edge)
  double px_per_m = 1.0;
  double x_px(double x_m) const { return (x_m - west_x_m) * px_per_m; }
  double y_px(double y_m) const { return (north_y_m - y_m) * px_per_m; }
  double length_px(double metres) const { return metres * px_per_m; }
};

struct TextSize {
  double width_px = 0, height_px = 0;  // advance width and the font's line height
};

class RgbImage {
 public:
  RgbImage();
  RgbImage(int width, int height, Rgb fill = {255, 255, 255});
  ~RgbImage();
  RgbImage(const RgbImage& other);
  RgbImage& operator=(const RgbImage& other);
  RgbImage(RgbImage&& other) noexcept;
  RgbImage& operator=(RgbImage&& other) noexcept;

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  // Single pixels (outside the picture: ignored, or black for get).
  Rgb get(int x, int y) const;
  void set(int x, int y, Rgb colour);
  // Mixes colour over the pixel with opacity alpha in [0, 1] (clamped).
  void blend(int x, int y, Rgb colour, double alpha);

  // Cairo drawing, in continuous picture coordinates, clipped to the picture; alpha is the opacity.
  void draw_line(double x0, double y0, double x1, double y1, Rgb colour, double width_px = 1.0, double alpha = 1.0);
  // Many segments (x0, y0, x1, y1, ...) of one colour, without anti-aliasing, a few per stroke: for
  // trees of 100k edges, where per-edge anti-aliased strokes took seconds.
  void draw_segments(const std::vector<double>& segments, Rgb colour, double width_px = 1.0);
  // A closed outline through the points (x0, y0, x1, y1, ...), optionally filled with fill_alpha.
  void draw_polygon(const std::vector<double>& xy, Rgb colour, double width_px, double fill_alpha = 0.0,
                    bool dashed = false);
  void fill_circle(double cx, double cy, double radius, Rgb colour, double alpha = 1.0);
  void fill_rect(double x, double y, double w, double h, Rgb colour, double alpha = 1.0);
  // A line of DejaVu Sans text whose top-left corner is (x, y_top); size_px is the font size.
  void draw_text(double x, double y_top, std::string_view text, Rgb colour, double size_px = 12.0);
  static TextSize measure_text(std::string_view text, double size_px = 12.0);

  // Copies `other` with its upper-left corner at (x, y), clipped.
  void paste(const RgbImage& other, int x, int y);

  // Throws std::runtime_error naming the path when the file cannot be written; leaves no file then.
  void write_png(const std::string& path) const;

  // Where world metres fall on this picture; render_map sets it, drawing code reads it.
  const MapToPixel& map_to_pixel() const { return map_to_pixel_; }
  void set_map_to_pixel(const MapToPixel& m) { map_to_pixel_ = m; }

 private:
  struct Cairo;
  void attach();  // (re)creates the cairo surface over pixels_
  int width_ = 0;
  int height_ = 0;
  std::vector<uint32_t> pixels_;  // cairo's RGB24: 0x00RRGGBB per pixel, row-major from the top
  std::unique_ptr<Cairo> cairo_;
  MapToPixel map_to_pixel_;
};

}  // namespace bigha
