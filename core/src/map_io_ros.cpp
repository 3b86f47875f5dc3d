// ROS map_server map.yaml loader: the yaml read with yaml-cpp (every YAML style), the image (binary
// PGM or PNG) turned into nav_msgs/OccupancyGrid values the way nav2_map_server does, then into a
// GridMap. The semantics are nav2_map_server's (Jazzy and later; see map_io.hpp); the code is ours.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bigha/core/map_io.hpp"
#include "map_io_internal.hpp"

namespace bigha {
using namespace map_io_detail;

namespace {

// A map.yaml is a handful of keys; anything this large is not one.
constexpr std::size_t kMaxYamlBytes = std::size_t{1} << 20;

// Reads keys of the parsed document, with errors that name the file, the line and the key.
class RosKeys {
 public:
  RosKeys(const std::string& path, const YAML::Node& doc) : path_(path), doc_(doc) {}

  [[noreturn]] void bad(const char* key, const std::string& what) const {
    const YAML::Node node = find(key);
    const std::string where = node ? "line " + std::to_string(node.Mark().line + 1) + ": " : std::string();
    fail(path_, where + "key '" + key + "': " + what);
  }
  YAML::Node find(const char* key) const { return doc_[key]; }
  YAML::Node required(const char* key) const {
    const YAML::Node node = find(key);
    if (!node) fail(path_, std::string("missing key '") + key + "' (map_server requires it)");
    if (node.IsNull()) bad(key, "has no value");
    return node;
  }
  double number(const char* key, const YAML::Node& node) const {
    double v = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
      bad(key, excerpt(node.IsScalar() ? node.Scalar() : std::string("a ") + kind(node)) + " is not a finite number");
    }
    return v;
  }
  double number(const char* key) const { return number(key, required(key)); }
  double fraction(const char* key) const {
    const double v = number(key);
    if (v < 0 || v > 1) bad(key, std::to_string(v) + " is not between 0 and 1");
    return v;
  }
  std::string text(const char* key, const YAML::Node& node) const {
    if (!node.IsScalar()) bad(key, std::string("expected text, got a ") + kind(node));
    return node.Scalar();
  }
  static const char* kind(const YAML::Node& node) {
    return node.IsSequence() ? "sequence" : node.IsMap() ? "mapping" : node.IsNull() ? "null" : "scalar";
  }

 private:
  const std::string& path_;
  const YAML::Node& doc_;
};

YAML::Node parse_yaml(const std::string& path) {
  const std::string text = read_file(path, kMaxYamlBytes);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {  // ParserException, DeepRecursion: a mark and a message
    fail(path, "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1) +
                   ": not valid YAML: " + e.msg);
  }
  if (!doc.IsMap()) fail(path, std::string("expected a YAML mapping of keys (image, resolution, ...), got a ") + RosKeys::kind(doc));
  return doc;
}

bool read_negate(const RosKeys& keys) {
  // map_server reads negate as an int, or failing that as a bool: 0, 1, true, false all work.
  const YAML::Node node = keys.required("negate");
  int as_int = 0;
  bool as_bool = false;
  if (node.IsScalar() && YAML::convert<int>::decode(node, as_int)) return as_int != 0;
  if (node.IsScalar() && YAML::convert<bool>::decode(node, as_bool)) return as_bool;
  keys.bad("negate", "expected 0, 1, true or false, got " + excerpt(node.IsScalar() ? node.Scalar() : RosKeys::kind(node)));
}

RosMapMode read_mode(const RosKeys& keys) {
  const YAML::Node node = keys.find("mode");
  if (!node) return RosMapMode::kTrinary;
  const std::string mode = keys.text("mode", node);
  if (mode == "trinary") return RosMapMode::kTrinary;
  if (mode == "scale") return RosMapMode::kScale;
  if (mode == "raw") return RosMapMode::kRaw;
  keys.bad("mode", "expected trinary, scale or raw, got " + excerpt(mode));
}

GreyImage read_ros_image(const std::string& yaml_path, const std::string& image_name) {
  std::filesystem::path image_path(image_name);
  if (image_path.is_relative()) image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  try {
    const std::string data = read_file(image_path.string());
    if (has_png_signature(data)) return decode_png_grey(image_path.string(), data);
    if (has_pgm_signature(data)) return decode_pgm_grey(image_path.string(), data);
    fail(image_path.string(), "unsupported image format (expected binary PGM or PNG)");
  } catch (const MapLoadError& e) {
    fail(yaml_path, std::string("key 'image': ") + e.what());
  }
}

}  // namespace

int8_t ros_occupancy_of_pixel(const RosMapParameters& p, uint8_t grey, uint8_t alpha) {
  if (p.mode == RosMapMode::kRaw) return grey <= 100 ? static_cast<int8_t>(grey) : kOccupancyUnknown;
  // Single precision, as map_server computes it, so that pixels at a threshold fall the same way.
  float occupancy = static_cast<float>(grey) / 255.0f;
  if (!p.negate) occupancy = 1.0f - occupancy;
  const float occupied_thresh = static_cast<float>(p.occupied_thresh);
  const float free_thresh = static_cast<float>(p.free_thresh);
  int8_t value = kOccupancyUnknown;
  if (occupancy >= occupied_thresh) value = 100;
  if (occupancy <= free_thresh) value = 0;  // map_server writes free after occupied: free wins a tie
  if (p.mode == RosMapMode::kScale && occupancy > free_thresh && occupancy < occupied_thresh) {
    value = static_cast<int8_t>(std::round((occupancy - free_thresh) / (occupied_thresh - free_thresh) * 100.0f));
  }
  if (alpha < 255) value = kOccupancyUnknown;  // any transparency: unknown, in trinary and scale mode
  return value;
}

OccupancyGrid load_ros_occupancy(const std::string& yaml_path) {
  const YAML::Node doc = parse_yaml(yaml_path);
  const RosKeys keys(yaml_path, doc);

  const std::string image_name = keys.text("image", keys.required("image"));
  if (image_name.empty()) keys.bad("image", "is empty");
  OccupancyGrid grid;
  grid.resolution_m = keys.number("resolution");
  if (!(grid.resolution_m >= kMinResolutionM && grid.resolution_m <= kMaxResolutionM)) {
    char range[96];
    std::snprintf(range, sizeof range, "resolution must be %g to %g metres per pixel, got %g", kMinResolutionM,
                  kMaxResolutionM, grid.resolution_m);
    keys.bad("resolution", range);
  }
  const YAML::Node origin = keys.required("origin");
  if (!origin.IsSequence() || origin.size() != 3) {
    keys.bad("origin", std::string("expected 3 numbers [x, y, yaw] (metres, metres, radians), got a ") +
                           (origin.IsSequence() ? std::to_string(origin.size()) + "-element sequence" : RosKeys::kind(origin)));
  }
  grid.origin_x_m = keys.number("origin", origin[0]);
  grid.origin_y_m = keys.number("origin", origin[1]);
  const double yaw = keys.number("origin", origin[2]);
  if (yaw != 0) {
    keys.bad("origin", "yaw " + std::to_string(yaw) +
                           " rad is not supported: bigha's grid is aligned with the world axes; rotate the image "
                           "and set the yaw to 0");
  }
  RosMapParameters& p = grid.parameters;
  p.occupied_thresh = keys.fraction("occupied_thresh");
  p.free_thresh = keys.fraction("free_thresh");
  if (p.free_thresh > p.occupied_thresh) {
    keys.bad("free_thresh", std::to_string(p.free_thresh) + " is above occupied_thresh " + std::to_string(p.occupied_thresh));
  }
  p.negate = read_negate(keys);
  p.mode = read_mode(keys);

  const GreyImage image = read_ros_image(yaml_path, image_name);
  grid.width = image.width;
  grid.height = image.height;
  grid.data.resize(image.pixels.size());
  const bool has_alpha = !image.alpha.empty() && p.mode != RosMapMode::kRaw;
  for (int image_row = 0; image_row < image.height; ++image_row) {
    // OccupancyGrid data starts with the southern row; the image with the northern one.
    int8_t* out = grid.data.data() + static_cast<std::size_t>(image.height - 1 - image_row) * image.width;
    for (int col = 0; col < image.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(image_row) * image.width + col;
      out[col] = ros_occupancy_of_pixel(p, image.pixels[i], has_alpha ? image.alpha[i] : 255);
    }
  }
  return grid;
}

GridMap grid_from_occupancy(const OccupancyGrid& occupancy) {
  GridMap map = make_grid(occupancy.width, occupancy.height, occupancy.resolution_m);
  map.origin_x_m = occupancy.origin_x_m;
  map.origin_y_m = occupancy.origin_y_m;
  bool any_unknown = false;
  for (const int8_t v : occupancy.data) any_unknown = any_unknown || v < 0 || v > 100;
  if (any_unknown) map.unknown.assign(occupancy.data.size(), 0);
  for (std::size_t i = 0; i < occupancy.data.size(); ++i) {
    const int v = occupancy.data[i];
    if (v < 0 || v > 100) {
      map.unknown[i] = 1;  // traversability 0 until apply_unknown_policy decides
    } else if (v < 100) {
      // Below lethal is drivable, as Nav2's static layer with its defaults (trinary_costmap,
      // lethal_cost_threshold 100) has it; the occupancy stays visible as lower traversability.
      map.traversability[i] = static_cast<uint8_t>(255 - std::lround(v * 254.0 / 100.0));
    }
  }
  return map;
}

GridMap load_ros_map(const std::string& yaml_path) {
  const OccupancyGrid occupancy = load_ros_occupancy(yaml_path);
  GridMap map = grid_from_occupancy(occupancy);
  // The yaml's resolution and origin must make a map GridMap::validate accepts (cell size range,
  // finite far edges); see tests/unit/test_fuzz_regressions.cpp.
  try {
    map.validate();
  } catch (const std::invalid_argument& e) {
    fail(yaml_path, e.what());
  }
  return map;
}

}  // namespace bigha
