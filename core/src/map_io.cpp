// Helpers shared by the map loaders and the dispatch by file extension; the formats live in
// map_io_movingai.cpp, map_io_png.cpp (PNG and PGM), map_io_npy.cpp and map_io_ros.cpp.
#include "map_io_internal.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include "bigha/core/map_io.hpp"

namespace bigha {
namespace map_io_detail {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw MapLoadError(path + ": " + what); }

std::string read_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a map file");
  if (std::filesystem::is_fifo(path, ec)) fail(path, "is a pipe, not a map file");
  errno = 0;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) fail(path, std::string("cannot open file: ") + std::strerror(errno));
  std::string data;
  std::array<char, 1 << 16> buffer;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0) {
    if (data.size() + n > max_bytes) {
      fail(path, "holds more than " + std::to_string(max_bytes >> 20) + " MiB, more than any map this loader takes");
    }
    data.append(buffer.data(), n);
  }
  if (std::ferror(file.get())) fail(path, std::string("cannot read file: ") + std::strerror(errno));
  return data;
}

void check_resolution(const std::string& path, double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0) {
    fail(path, "resolution must be a positive number of metres per cell, got " + std::to_string(resolution_m));
  }
  // The range GridMap::validate accepts.
  if (!(resolution_m >= kMinResolutionM && resolution_m <= kMaxResolutionM)) {
    char text[128];
    std::snprintf(text, sizeof text, "resolution must be %g to %g metres per cell, got %g", kMinResolutionM,
                  kMaxResolutionM, resolution_m);
    fail(path, text);
  }
}

void check_side(const std::string& path, const char* what, long long cells) {
  if (cells < 1 || cells > kMaxMapSide) {
    fail(path, std::string(what) + " " + std::to_string(cells) + " is out of range (1 to " +
                   std::to_string(kMaxMapSide) + " cells)");
  }
}

// A short, printable excerpt of untrusted text for error messages.
std::string excerpt(std::string_view text, std::size_t max_chars) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isprint(c)) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (text.size() > max_chars) out += "...";
  return out + "'";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

GridMap make_grid(int width, int height, double resolution_m) {
  GridMap map;
  map.width = width;
  map.height = height;
  map.resolution_m = resolution_m;
  map.traversability.assign(static_cast<std::size_t>(width) * height, 0);
  return map;
}

GridMap grid_from_grey(const GreyImage& image, double resolution_m, int free_threshold) {
  GridMap map = make_grid(image.width, image.height, resolution_m);
  for (int image_row = 0; image_row < image.height; ++image_row) {
    const uint8_t* in = image.pixels.data() + static_cast<std::size_t>(image_row) * image.width;
    uint8_t* out = map.traversability.data() + map.index(0, map.row_of_image_row(image_row));
    for (int col = 0; col < image.width; ++col) out[col] = in[col] >= free_threshold ? 255 : 0;
  }
  return map;
}

}  // namespace map_io_detail

using namespace map_io_detail;

// ---------------------------------------------------------------------------------------------
// Dispatch

GridMap load_map(const std::string& path, double resolution_m) {
  const std::filesystem::path p(path);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".map") return load_movingai_map(path, resolution_m);
  if (ext == ".png") return load_png_map(path, resolution_m);
  if (ext == ".pgm") {
    check_resolution(path, resolution_m);
    return grid_from_grey(read_pgm_grey(path), resolution_m, 128);
  }
  if (ext == ".yaml" || ext == ".yml") return load_ros_map(path);
  if (ext == ".npy") {
    const std::filesystem::path height = p.parent_path() / (p.stem().string() + "_height.npy");
    std::error_code ec;
    const bool has_height = std::filesystem::is_regular_file(height, ec);
    return load_npy_map(path, has_height ? height.string() : std::string(), resolution_m);
  }
  fail(path, "unknown map file extension " + excerpt(ext) + " (expected .map, .png, .pgm, .npy, .yaml or .yml)");
}

}  // namespace bigha
