#pragma once
// Helpers shared by the map loaders (map_io.cpp and map_io_<format>.cpp). Internal to bigha_core:
// not installed, not part of the public API (bigha/core/map_io.hpp).
#include <algorithm>
#include <charconv>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "bigha/core/map_io.hpp"

namespace bigha::map_io_detail {

// Throws MapLoadError("<path>: <what>").
[[noreturn]] void fail(const std::string& path, const std::string& what);
// No map file is larger (a 2048 x 2048 float64 .npy is 32 MiB); the bound stops a path such as
// /dev/zero or a runaway file from exhausting memory.
inline constexpr std::size_t kMaxMapFileBytes = std::size_t{1} << 28;  // 256 MiB
// The whole file; MapLoadError naming the OS error when it cannot be opened or read, or when it is
// not a regular file or character device, or holds more than max_bytes.
std::string read_file(const std::string& path, std::size_t max_bytes = kMaxMapFileBytes);
void check_resolution(const std::string& path, double resolution_m);
void check_side(const std::string& path, const char* what, long long cells);
// A short, printable excerpt of untrusted text for error messages.
std::string excerpt(std::string_view text, std::size_t max_chars = 40);
std::string_view trim(std::string_view s);

template <typename T>
std::optional<T> parse_number(std::string_view s) {
  T value{};
  const char* end = s.data() + s.size();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars does not take a leading '+'
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  if (s.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

// Splits text into lines at LF, dropping a trailing CR; a final line without LF still counts.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t lf = text_.find('\n', pos_);
    const std::size_t end = lf == std::string_view::npos ? text_.size() : lf;
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }  // 1-based number of the last line returned

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

// An all-obstacle map of the given size.
GridMap make_grid(int width, int height, double resolution_m);
// A cell is free (255) where the grey value is >= free_threshold, else obstacle (0); image rows are
// flipped into grid rows (the image's top row is the grid's northern row).
GridMap grid_from_grey(const GreyImage& image, double resolution_m, int free_threshold);

// Layers read in file order (top row first) into grid order (southern row first), in place.
template <typename T>
void flip_rows_to_grid_order(std::vector<T>& cells, int width, int height) {
  const auto w = static_cast<std::ptrdiff_t>(width);
  for (std::ptrdiff_t top = 0, bottom = height - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(cells.begin() + top * w, cells.begin() + (top + 1) * w, cells.begin() + bottom * w);
  }
}

// Image decoding (map_io_png.cpp), also used by the ROS loader for its PGM or PNG image.
bool has_png_signature(std::string_view data);
GreyImage decode_png_grey(const std::string& path, const std::string& data);
bool has_pgm_signature(std::string_view data);
GreyImage decode_pgm_grey(const std::string& path, const std::string& data);

}  // namespace bigha::map_io_detail
