// RgbImage: our pixel buffer with a cairo image surface over it, so pixels can be read and set
// directly (render_map fills cells) and everything else is drawn by cairo.
#include "bigha/core/image.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

namespace bigha {
namespace {

constexpr const char* kFontFamily = "DejaVu Sans";  // Debian fonts-dejavu-core

uint32_t pack(Rgb c) { return (uint32_t{c.r} << 16) | (uint32_t{c.g} << 8) | uint32_t{c.b}; }
Rgb unpack(uint32_t p) { return {static_cast<uint8_t>(p >> 16), static_cast<uint8_t>(p >> 8), static_cast<uint8_t>(p)}; }
uint8_t to_byte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

void set_source(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, std::clamp(alpha, 0.0, 1.0));
}

void select_font(cairo_t* cr, double size_px) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

}  // namespace

// Cairo wants a flush before its memory is touched directly and a mark-dirty before it draws over
// direct changes; the flags keep both to one call per switch between the two kinds of access.
struct RgbImage::Cairo {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  bool drawn = false;   // cairo drew since the last flush
  bool touched = false; // pixels were set directly since the last mark-dirty
  void before_direct_access() {
    if (drawn) cairo_surface_flush(surface);
    drawn = false;
  }
  cairo_t* before_drawing() {
    if (touched) cairo_surface_mark_dirty(surface);
    touched = false;
    drawn = true;
    return cr;
  }
  ~Cairo() {
    if (cr != nullptr) cairo_destroy(cr);
    if (surface != nullptr) cairo_surface_destroy(surface);
  }
};

RgbImage::RgbImage() = default;

RgbImage::RgbImage(int width, int height, Rgb fill) : width_(std::max(0, width)), height_(std::max(0, height)) {
  pixels_.assign(static_cast<std::size_t>(width_) * height_, pack(fill));
  attach();
}

RgbImage::~RgbImage() = default;

RgbImage::RgbImage(const RgbImage& other) : width_(other.width_), height_(other.height_), map_to_pixel_(other.map_to_pixel_) {
  if (other.cairo_) other.cairo_->before_direct_access();
  pixels_ = other.pixels_;
  attach();
}

RgbImage& RgbImage::operator=(const RgbImage& other) {
  if (this != &other) {
    if (other.cairo_) other.cairo_->before_direct_access();
    width_ = other.width_;
    height_ = other.height_;
    pixels_ = other.pixels_;
    map_to_pixel_ = other.map_to_pixel_;
    attach();
  }
  return *this;
}

// A moved vector keeps its buffer, so the surface over it stays valid.
RgbImage::RgbImage(RgbImage&& other) noexcept = default;
RgbImage& RgbImage::operator=(RgbImage&& other) noexcept = default;

void RgbImage::attach() {
  cairo_.reset();
  if (width_ == 0 || height_ == 0) return;
  auto c = std::make_unique<Cairo>();
  const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, width_);
  if (stride != width_ * 4) throw std::runtime_error("cairo: unexpected stride for a " + std::to_string(width_) + " px wide picture");
  c->surface = cairo_image_surface_create_for_data(reinterpret_cast<unsigned char*>(pixels_.data()), CAIRO_FORMAT_RGB24,
                                                   width_, height_, stride);
  c->cr = cairo_create(c->surface);
  if (cairo_status(c->cr) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo: cannot draw on a ") + std::to_string(width_) + " x " +
                             std::to_string(height_) + " picture: " + cairo_status_to_string(cairo_status(c->cr)));
  }
  cairo_set_line_cap(c->cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(c->cr, CAIRO_LINE_JOIN_ROUND);
  cairo_ = std::move(c);
}

Rgb RgbImage::get(int x, int y) const {
  if (!contains(x, y)) return {};
  cairo_->before_direct_access();
  return unpack(pixels_[static_cast<std::size_t>(y) * width_ + x]);
}

void RgbImage::set(int x, int y, Rgb colour) {
  if (!contains(x, y)) return;
  cairo_->before_direct_access();
  pixels_[static_cast<std::size_t>(y) * width_ + x] = pack(colour);
  cairo_->touched = true;
}

void RgbImage::blend(int x, int y, Rgb colour, double alpha) {
  if (!contains(x, y)) return;
  const double a = std::clamp(alpha, 0.0, 1.0);
  const Rgb old = get(x, y);
  set(x, y, {to_byte(old.r + a * (colour.r - old.r)), to_byte(old.g + a * (colour.g - old.g)),
             to_byte(old.b + a * (colour.b - old.b))});
}

void RgbImage::draw_line(double x0, double y0, double x1, double y1, Rgb colour, double width_px, double alpha) {
  if (!cairo_) return;
  cairo_t* cr = cairo_->before_drawing();
  set_source(cr, colour, alpha);
  cairo_set_line_width(cr, std::max(0.1, width_px));
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
}

void RgbImage::draw_segments(const std::vector<double>& segments, Rgb colour, double width_px) {
  if (!cairo_ || segments.size() < 4) return;
  cairo_t* cr = cairo_->before_drawing();
  set_source(cr, colour, 1.0);
  cairo_set_line_width(cr, std::max(0.1, width_px));
  // Strokes of kChunk segments: one stroke per segment pays cairo's set-up each time, one stroke of
  // all of them makes its tessellator intersect every overlapping pair (20x slower on a Berlin tree).
  constexpr std::size_t kChunk = 32;
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);  // 1 px tree edges: anti-aliasing tripled the picture's cost
  for (std::size_t i = 0; i + 3 < segments.size();) {
    cairo_new_path(cr);
    for (std::size_t k = 0; k < kChunk && i + 3 < segments.size(); ++k, i += 4) {
      cairo_move_to(cr, segments[i], segments[i + 1]);
      cairo_line_to(cr, segments[i + 2], segments[i + 3]);
    }
    cairo_stroke(cr);
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
}

void RgbImage::paste(const RgbImage& other, int x, int y) {
  if (!cairo_ || !other.cairo_) return;
  other.cairo_->before_direct_access();
  cairo_->before_direct_access();
  const int x0 = std::max(0, x), x1 = std::min(width_, x + other.width_);
  if (x0 >= x1) return;
  for (int row = std::max(0, y); row < std::min(height_, y + other.height_); ++row) {
    const uint32_t* src = other.pixels_.data() + static_cast<std::size_t>(row - y) * other.width_ + (x0 - x);
    std::copy(src, src + (x1 - x0), pixels_.data() + static_cast<std::size_t>(row) * width_ + x0);
  }
  cairo_->touched = true;
}

void RgbImage::draw_polygon(const std::vector<double>& xy, Rgb colour, double width_px, double fill_alpha, bool dashed) {
  if (!cairo_ || xy.size() < 4) return;
  cairo_t* cr = cairo_->before_drawing();
  cairo_new_path(cr);
  cairo_move_to(cr, xy[0], xy[1]);
  for (std::size_t i = 2; i + 1 < xy.size(); i += 2) cairo_line_to(cr, xy[i], xy[i + 1]);
  cairo_close_path(cr);
  if (fill_alpha > 0) {
    set_source(cr, colour, fill_alpha);
    cairo_fill_preserve(cr);
  }
  set_source(cr, colour, 1.0);
  cairo_set_line_width(cr, std::max(0.1, width_px));
  const double dash[2] = {4.0 * width_px, 3.0 * width_px};
  if (dashed) cairo_set_dash(cr, dash, 2, 0.0);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

void RgbImage::fill_circle(double cx, double cy, double radius, Rgb colour, double alpha) {
  if (!cairo_) return;
  cairo_t* cr = cairo_->before_drawing();
  set_source(cr, colour, alpha);
  cairo_new_path(cr);
  cairo_arc(cr, cx, cy, std::max(0.5, radius), 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
}

void RgbImage::fill_rect(double x, double y, double w, double h, Rgb colour, double alpha) {
  if (!cairo_ || !(w > 0) || !(h > 0)) return;
  cairo_t* cr = cairo_->before_drawing();
  set_source(cr, colour, alpha);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill(cr);
}

void RgbImage::draw_text(double x, double y_top, std::string_view text, Rgb colour, double size_px) {
  if (!cairo_ || text.empty()) return;
  cairo_t* cr = cairo_->before_drawing();
  select_font(cr, size_px);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  set_source(cr, colour, 1.0);
  cairo_move_to(cr, x, y_top + font.ascent);
  const std::string s(text);  // cairo wants UTF-8 with a terminating NUL
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
}

TextSize RgbImage::measure_text(std::string_view text, double size_px) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t* cr = cairo_create(surface);
  select_font(cr, size_px);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  cairo_text_extents_t extents{};
  const std::string s(text);
  cairo_text_extents(cr, s.c_str(), &extents);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return {extents.x_advance, font.height};
}

void RgbImage::write_png(const std::string& path) const {
  if (!cairo_) throw std::runtime_error(path + ": cannot write PNG: the picture is empty (0 x 0 pixels)");
  cairo_->before_drawing();  // cairo reads the pixels set directly
  const cairo_status_t status = cairo_surface_write_to_png(cairo_->surface, path.c_str());
  if (status != CAIRO_STATUS_SUCCESS) {
    std::remove(path.c_str());  // no half-written picture left behind
    throw std::runtime_error(path + ": cannot write PNG: " + cairo_status_to_string(status));
  }
}

}  // namespace bigha
