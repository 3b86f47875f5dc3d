// Moving AI .map loader.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "bigha/core/map_io.hpp"
#include "map_io_internal.hpp"

namespace bigha {
using namespace map_io_detail;

// ---------------------------------------------------------------------------------------------
// Moving AI

namespace {

// 255 free, 0 blocked, 1 not a map character.
constexpr std::array<uint8_t, 256> movingai_cell_table() {
  std::array<uint8_t, 256> table{};
  for (auto& v : table) v = 1;
  for (unsigned char c : {'.', 'G', 'S'}) table[c] = 255;
  for (unsigned char c : {'@', 'O', 'T', 'W'}) table[c] = 0;
  return table;
}
constexpr std::array<uint8_t, 256> kMovingAiCells = movingai_cell_table();

// Reads "<key> <integer>" from one header line.
std::optional<std::pair<std::string_view, long long>> header_key_value(std::string_view line) {
  line = trim(line);
  const std::size_t space = line.find_first_of(" \t");
  if (space == std::string_view::npos) return std::nullopt;
  const auto value = parse_number<long long>(trim(line.substr(space)));
  if (!value) return std::nullopt;
  return std::make_pair(line.substr(0, space), *value);
}

}  // namespace

GridMap load_movingai_map(const std::string& path, double resolution_m) {
  check_resolution(path, resolution_m);
  const std::string text = read_file(path);
  LineReader lines(text);
  std::string_view line;
  auto header_line = [&](const char* expected) {
    if (!lines.next(line)) fail(path, std::string("truncated header: missing line '") + expected + "'");
    return trim(line);
  };

  if (std::string_view type = header_line("type octile"); type != "type octile") {
    fail(path, "line 1: expected 'type octile', got " + excerpt(type));
  }
  long long height = -1;
  long long width = -1;
  for (int i = 0; i < 2; ++i) {  // Moving AI writes height first; accept either order
    const std::string_view text_line = header_line(i == 0 ? "height H" : "width W");
    const auto kv = header_key_value(text_line);
    long long* target = nullptr;
    if (kv && kv->first == "height" && height < 0) target = &height;
    if (kv && kv->first == "width" && width < 0) target = &width;
    if (!target) {
      fail(path, "line " + std::to_string(lines.number()) + ": expected 'height H' or 'width W', got " +
                     excerpt(text_line));
    }
    *target = kv->second;
    check_side(path, kv->first == "height" ? "height" : "width", kv->second);
  }
  if (std::string_view map_line = header_line("map"); map_line != "map") {
    fail(path, "line " + std::to_string(lines.number()) + ": expected 'map', got " + excerpt(map_line));
  }

  // The cells grow row by row as the rows check out: a header claiming a huge map over a short file
  // never allocates more than the file's size (found by fuzz/fuzz_movingai).
  GridMap map = make_grid(0, 0, resolution_m);
  map.traversability.reserve(std::min(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), text.size()));
  for (int row = 0; row < height; ++row) {
    if (!lines.next(line)) {
      fail(path, "truncated: found " + std::to_string(row) + " rows, expected " + std::to_string(height));
    }
    const std::string at_line = "line " + std::to_string(lines.number()) + ": ";
    if (static_cast<long long>(line.size()) != width) {
      fail(path, at_line + "row " + std::to_string(row + 1) + " has " + std::to_string(line.size()) +
                     " characters, expected " + std::to_string(width));
    }
    map.traversability.resize(map.traversability.size() + static_cast<std::size_t>(width));
    uint8_t* out = map.traversability.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width);
    for (int col = 0; col < width; ++col) {
      const uint8_t cell = kMovingAiCells[static_cast<unsigned char>(line[col])];
      if (cell == 1) {
        fail(path, "line " + std::to_string(lines.number()) + ", column " + std::to_string(col + 1) +
                       ": unknown character " + excerpt(line.substr(col, 1)) +
                       " (expected one of . G S @ O T W)");
      }
      out[col] = cell;
    }
  }
  map.width = static_cast<int>(width);
  map.height = static_cast<int>(height);
  flip_rows_to_grid_order(map.traversability, map.width, map.height);  // the file's first row is the north
  while (lines.next(line)) {
    if (!trim(line).empty()) {
      fail(path, "line " + std::to_string(lines.number()) + ": unexpected text after the " +
                     std::to_string(height) + " map rows: " + excerpt(line));
    }
  }
  return map;
}

}  // namespace bigha
