// NumPy .npy reader and the .npy map loader.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "bigha/core/map_io.hpp"
#include "map_io_internal.hpp"

namespace bigha {
using namespace map_io_detail;

// ---------------------------------------------------------------------------------------------
// NumPy .npy

namespace {

// The subset of Python literals an .npy header holds: strings, True/False and tuples of integers.
using PyValue = std::variant<std::string, bool, std::vector<std::size_t>>;

class NpyHeaderParser {
 public:
  NpyHeaderParser(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  // Returns the dict's entries in order.
  std::vector<std::pair<std::string, PyValue>> parse_dict() {
    std::vector<std::pair<std::string, PyValue>> entries;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      std::string key = parse_string();
      expect(':');
      entries.emplace_back(std::move(key), parse_value());
      skip_space();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != '}') error("expected ',' or '}'");
    }
    ++pos_;
    skip_space();
    if (pos_ != text_.size()) error("unexpected text after the dict");
    return entries;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    fail(path_, "bad .npy header: " + what + " at offset " + std::to_string(pos_) + " in " + excerpt(text_, 120));
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) error(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string parse_string() {
    skip_space();
    const char quote = peek();
    if (quote != '\'' && quote != '"') error("expected a quoted string");
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) error("unterminated string");
    std::string s(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return s;
  }
  PyValue parse_value() {
    skip_space();
    const char c = peek();
    if (c == '\'' || c == '"') return parse_string();
    if (c == '(') return parse_tuple();
    for (const auto& [word, value] : {std::pair{"True", true}, std::pair{"False", false}}) {
      if (text_.substr(pos_, std::strlen(word)) == word) {
        pos_ += std::strlen(word);
        return value;
      }
    }
    error("expected a string, True, False or a tuple");
  }
  std::vector<std::size_t> parse_tuple() {
    std::vector<std::size_t> values;
    expect('(');
    while (true) {
      skip_space();
      if (peek() == ')') break;
      const std::size_t start = pos_;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      const auto v = parse_number<std::size_t>(text_.substr(start, pos_ - start));
      if (!v) error("expected a non-negative integer");
      values.push_back(*v);
      if (peek() == 'L') ++pos_;  // Python 2 long literal
      skip_space();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != ')') error("expected ',' or ')'");
    }
    ++pos_;
    return values;
  }

  const std::string& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

std::string dtype_text(NpyDtype d) {
  switch (d) {
    case NpyDtype::kUint8: return "|u1";
    case NpyDtype::kBool: return "|b1";
    case NpyDtype::kFloat32: return "<f4";
    case NpyDtype::kFloat64: return "<f8";
  }
  return "?";
}

uint32_t read_le(const unsigned char* p, int bytes) {
  uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

std::size_t NpyArray::size() const {
  std::size_t n = 1;
  for (std::size_t s : shape) n *= s;
  return n;
}

std::size_t NpyArray::item_size() const {
  switch (dtype) {
    case NpyDtype::kUint8:
    case NpyDtype::kBool: return 1;
    case NpyDtype::kFloat32: return 4;
    case NpyDtype::kFloat64: return 8;
  }
  return 1;
}

double NpyArray::value(std::size_t i) const {
  const uint8_t* p = bytes.data() + i * item_size();
  switch (dtype) {
    case NpyDtype::kUint8: return *p;
    case NpyDtype::kBool: return *p != 0 ? 1.0 : 0.0;
    case NpyDtype::kFloat32: {
      float f;
      std::memcpy(&f, p, sizeof f);
      return f;
    }
    case NpyDtype::kFloat64: {
      double d;
      std::memcpy(&d, p, sizeof d);
      return d;
    }
  }
  return 0;
}

NpyArray load_npy(const std::string& path) {
  const std::string data = read_file(path);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  static constexpr std::string_view kMagic("\x93NUMPY", 6);
  if (std::string_view(data).substr(0, 6) != kMagic) fail(path, "not a NumPy .npy file (bad magic)");
  if (data.size() < 10) fail(path, "truncated header (" + std::to_string(data.size()) + " bytes)");
  const int major = bytes[6];
  const int minor = bytes[7];
  if (major < 1 || major > 3) {
    fail(path, "unsupported .npy format version " + std::to_string(major) + "." + std::to_string(minor));
  }
  const int length_bytes = major == 1 ? 2 : 4;
  const std::size_t header_start = 8 + length_bytes;
  if (data.size() < header_start) fail(path, "truncated header (" + std::to_string(data.size()) + " bytes)");
  const std::size_t header_len = read_le(bytes + 8, length_bytes);
  if (data.size() - header_start < header_len) {
    fail(path, "truncated header: it says " + std::to_string(header_len) + " bytes, the file holds " +
                   std::to_string(data.size() - header_start));
  }
  const auto header = std::string_view(data).substr(header_start, header_len);
  const auto entries = NpyHeaderParser(path, header).parse_dict();

  const std::string* descr = nullptr;
  const bool* fortran_order = nullptr;
  const std::vector<std::size_t>* shape = nullptr;
  for (const auto& [key, value] : entries) {
    if (key == "descr") descr = std::get_if<std::string>(&value);
    if (key == "fortran_order") fortran_order = std::get_if<bool>(&value);
    if (key == "shape") shape = std::get_if<std::vector<std::size_t>>(&value);
  }
  if (!descr) fail(path, "bad .npy header: no 'descr' string in " + excerpt(header, 120));
  if (!fortran_order) fail(path, "bad .npy header: no 'fortran_order' True/False in " + excerpt(header, 120));
  if (!shape) fail(path, "bad .npy header: no 'shape' tuple in " + excerpt(header, 120));

  NpyArray array;
  std::string_view type = *descr;
  char order = '|';
  if (!type.empty() && std::string_view("<>|=").find(type.front()) != std::string_view::npos) {
    order = type.front();
    type.remove_prefix(1);
  }
  if (type == "u1") {
    array.dtype = NpyDtype::kUint8;
  } else if (type == "b1") {
    array.dtype = NpyDtype::kBool;
  } else if (type == "f4" && order != '|') {
    array.dtype = NpyDtype::kFloat32;
  } else if (type == "f8" && order != '|') {
    array.dtype = NpyDtype::kFloat64;
  } else {
    fail(path, "unsupported dtype " + excerpt(*descr) + " (supported: |u1, |b1, <f4, <f8)");
  }
  if (*fortran_order) fail(path, "fortran_order is True; only C-order arrays are supported (use np.ascontiguousarray)");
  array.shape = *shape;

  constexpr std::size_t kMaxElements = static_cast<std::size_t>(kMaxMapSide) * kMaxMapSide;
  std::size_t count = 1;
  for (std::size_t s : array.shape) {
    if (s != 0 && count > kMaxElements / s) fail(path, "shape " + shape_text(array.shape) + " is too large");
    count *= s;
  }
  const std::size_t needed = count * array.item_size();
  const std::size_t data_start = header_start + header_len;
  const std::size_t available = data.size() - data_start;
  if (available < needed) {
    fail(path, "truncated data: shape " + shape_text(array.shape) + " of " + *descr + " needs " +
                   std::to_string(needed) + " bytes, the file holds " + std::to_string(available));
  }
  if (available > needed) {
    fail(path, std::to_string(available - needed) + " unexpected bytes after the data of shape " +
                   shape_text(array.shape));
  }
  array.bytes.assign(bytes + data_start, bytes + data_start + needed);
  const bool file_little = order != '>' && !(order == '=' && std::endian::native == std::endian::big);
  const bool native_little = std::endian::native == std::endian::little;
  if (array.item_size() > 1 && file_little != native_little) {
    for (std::size_t i = 0; i < count; ++i) {
      std::reverse(array.bytes.begin() + i * array.item_size(), array.bytes.begin() + (i + 1) * array.item_size());
    }
  }
  return array;
}

namespace {

void require_2d(const std::string& path, const NpyArray& a) {
  if (a.shape.size() != 2) fail(path, "expected a 2-D array, got shape " + shape_text(a.shape));
  for (const std::size_t side : a.shape) {
    if (side < 1 || side > static_cast<std::size_t>(kMaxMapSide)) {
      fail(path, "shape " + shape_text(a.shape) + " is out of range (1 to " + std::to_string(kMaxMapSide) +
                     " cells a side)");
    }
  }
}

std::string cell_text(std::size_t i, std::size_t cols) {
  return "row " + std::to_string(i / cols) + ", column " + std::to_string(i % cols);
}

}  // namespace

GridMap load_npy_map(const std::string& traversability_npy, const std::string& elevation_npy, double resolution_m) {
  check_resolution(traversability_npy, resolution_m);
  const NpyArray trav = load_npy(traversability_npy);
  require_2d(traversability_npy, trav);
  const std::size_t rows = trav.shape[0];
  const std::size_t cols = trav.shape[1];
  GridMap map = make_grid(static_cast<int>(cols), static_cast<int>(rows), resolution_m);
  const std::size_t count = rows * cols;
  switch (trav.dtype) {
    case NpyDtype::kUint8:
      std::copy(trav.bytes.begin(), trav.bytes.end(), map.traversability.begin());
      break;
    case NpyDtype::kBool:
      for (std::size_t i = 0; i < count; ++i) map.traversability[i] = trav.bytes[i] != 0 ? 255 : 0;
      break;
    case NpyDtype::kFloat32:
    case NpyDtype::kFloat64: {
      double max_value = -INFINITY;
      for (std::size_t i = 0; i < count; ++i) {
        const double v = trav.value(i);
        if (!std::isfinite(v)) fail(traversability_npy, "traversability at " + cell_text(i, cols) + " is not finite");
        max_value = std::max(max_value, v);
      }
      const double free_above = 0.5 * max_value;
      for (std::size_t i = 0; i < count; ++i) map.traversability[i] = trav.value(i) > free_above ? 255 : 0;
      break;
    }
  }

  if (!elevation_npy.empty()) {
    const NpyArray elev = load_npy(elevation_npy);
    if (elev.dtype != NpyDtype::kFloat32 && elev.dtype != NpyDtype::kFloat64) {
      fail(elevation_npy, "elevation must be float32 or float64 metres, got dtype " + dtype_text(elev.dtype));
    }
    if (elev.shape != trav.shape) {
      fail(elevation_npy, "elevation shape " + shape_text(elev.shape) + " does not match the traversability shape " +
                              shape_text(trav.shape) + " of " + traversability_npy);
    }
    map.elevation_m.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const float e = static_cast<float>(elev.value(i));
      if (!std::isfinite(e)) fail(elevation_npy, "elevation at " + cell_text(i, cols) + " is not finite");
      map.elevation_m[i] = e;
    }
  }
  // Array row 0 is the image's top row, the north (the IGHA* authors' convention for these maps).
  flip_rows_to_grid_order(map.traversability, map.width, map.height);
  if (map.has_elevation()) flip_rows_to_grid_order(map.elevation_m, map.width, map.height);
  return map;
}

}  // namespace bigha
