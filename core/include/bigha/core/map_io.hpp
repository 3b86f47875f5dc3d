#pragma once
// Loaders that turn map files into a GridMap: Moving AI `.map`, PNG, NumPy `.npy` and ROS map_server
// `map.yaml` (+ PGM or PNG image).
//
// Every loader reads the whole file, checks it and throws MapLoadError whose message starts with the
// file's path and says what is wrong and where (line, column, key), e.g.
//   "maps/Berlin.map: line 7: row 3 has 1023 characters, expected 1024".
//
// Frame of the result (see grid_map.hpp): REP 103, x east along the image's columns, y north up the
// image. Every format stores its rows top (north) first, as pictures do; the loaders flip them once,
// so grid row 0 is the image's LAST row. The origin is the lower-left corner of the lower-left pixel:
// map.yaml's `origin`, and (0, 0) for Moving AI, PNG, PGM and .npy files. Maps larger than
// kMaxMapSide cells on a side are rejected as absurd.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bigha/core/grid_map.hpp"

namespace bigha {

class MapLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kMaxMapSide = 20000;  // cells

// --- Moving AI ------------------------------------------------------------------------------------
// Header `type octile`, `height H`, `width W`, `map`, then H rows of W characters; LF or CRLF.
// `.`, `G`, `S` are free (traversability 255); `@`, `O`, `T`, `W` are blocked (0); anything else is
// an error naming its line and column.
GridMap load_movingai_map(const std::string& path, double resolution_m = 0.1);

// --- Grey images ----------------------------------------------------------------------------------
// An 8-bit grey picture as stored, row-major, image row 0 at the top (not yet a grid: see GridMap).
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;
  std::vector<uint8_t> alpha;  // same order, 255 = opaque; empty when the file has no alpha channel
  uint8_t at(int x, int image_row) const { return pixels[static_cast<std::size_t>(image_row) * width + x]; }
};

// Decodes any PNG libpng reads (grey, grey+alpha, RGB, RGBA, palette, tRNS transparency; 1 to 16 bits
// per sample) to 8-bit grey: colour becomes luminance (Rec. 601 weights 0.299 R + 0.587 G + 0.114 B,
// rounded, as GraphicsMagick's grayscale conversion that map_server uses), 16-bit samples keep their
// high byte; alpha is kept in GreyImage::alpha.
GreyImage read_png_grey(const std::string& path);
// Reads a binary (P5) PGM with maxval <= 255; `#` comments in the header are allowed. Values are
// scaled to 0..255 when maxval < 255.
GreyImage read_pgm_grey(const std::string& path);

// PNG map: a cell is free (255) where its grey value is >= free_threshold (0..256), else obstacle (0);
// alpha is ignored (use a map.yaml for transparency as unknown).
GridMap load_png_map(const std::string& path, double resolution_m = 0.1, int free_threshold = 128);

// --- NumPy .npy -----------------------------------------------------------------------------------
enum class NpyDtype : uint8_t { kUint8, kBool, kFloat32, kFloat64 };

// A C-order array read from an .npy file, values in native byte order.
struct NpyArray {
  NpyDtype dtype = NpyDtype::kUint8;
  std::vector<std::size_t> shape;  // NumPy's shape, slowest axis first (rows, cols for 2-D)
  std::vector<uint8_t> bytes;      // element i lives at bytes[i * item_size()]

  std::size_t size() const;        // number of elements
  std::size_t item_size() const;   // bytes per element
  // Element i (flat, C order) as a double, whatever the dtype.
  double value(std::size_t i) const;
};

// Reads format versions 1.0, 2.0 and 3.0 with dtype `|u1`, `|b1`, `<f4`, `<f8` (also `>f4`/`>f8`,
// byte-swapped); Fortran order is rejected. Any number of dimensions.
NpyArray load_npy(const std::string& path);

// Traversability from a 2-D array (rows, cols), array row 0 the northern row as in an image: uint8 values are kept as they are (0 obstacle, >0
// free with that traversability); bool true is free (255); float cells above half the array's maximum
// are free (255), the others obstacles. Elevation (optional, "" for none) is a 2-D float array in
// metres of the same shape; every value must be finite.
GridMap load_npy_map(const std::string& traversability_npy, const std::string& elevation_npy = "",
                     double resolution_m = 0.1);

// --- ROS map_server -------------------------------------------------------------------------------
// map.yaml as nav2_map_server reads it (Jazzy and later), parsed with yaml-cpp (flow or block style):
//   image            required; PGM (P5) or PNG, relative to the yaml's folder
//   resolution       required, metres per pixel
//   origin           required [x, y, yaw]: the pose of the lower-left pixel's lower-left corner;
//                    a yaw other than 0 is refused (the grid is axis-aligned)
//   occupied_thresh, free_thresh   required, 0..1, free_thresh <= occupied_thresh
//   negate           required, 0/1/true/false
//   mode             trinary (default), scale or raw
// A pixel's occupancy is occ = 1 - grey/255 (grey/255 with negate), in single precision as
// map_server computes it. trinary: occ >= occupied_thresh is occupied (100), occ <= free_thresh free
// (0), the rest unknown (-1). scale: as trinary, but between the thresholds the value is
// round(100 (occ - free_thresh) / (occupied_thresh - free_thresh)). Both: a pixel with alpha < 255 is
// unknown. raw: the grey value itself when 0..100, else unknown (negate and alpha ignored). Colour is
// turned into grey by luminance. (Humble's map_server differs at the edges: strict thresholds, colour
// as the mean of R, G, B and, in trinary mode, alpha.)
enum class RosMapMode : uint8_t { kTrinary, kScale, kRaw };
struct RosMapParameters {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
  RosMapMode mode = RosMapMode::kTrinary;
};
inline constexpr int8_t kOccupancyUnknown = -1;

// nav_msgs/OccupancyGrid: data row-major from the southern row, 0..100 occupancy, -1 unknown.
struct OccupancyGrid {
  int width = 0, height = 0;
  double resolution_m = 0.05;
  double origin_x_m = 0, origin_y_m = 0;  // the lower-left corner
  RosMapParameters parameters;            // what the yaml said
  std::vector<int8_t> data;
};

// One pixel as map_server turns it into an OccupancyGrid value.
int8_t ros_occupancy_of_pixel(const RosMapParameters& p, uint8_t grey, uint8_t alpha = 255);
// The map.yaml and its image as the OccupancyGrid map_server would publish.
OccupancyGrid load_ros_occupancy(const std::string& yaml_path);
// OccupancyGrid values as bigha's layers: 100 is an obstacle (0); 0..99 is drivable, as Nav2's
// static costmap layer has it by default (trinary_costmap, lethal_cost_threshold 100), with
// traversability 255 - round(2.54 * value) (so 255 at 0, 4 at 99); -1 (or anything outside 0..100)
// is unknown: GridMap::unknown set, allow_unknown left false.
GridMap grid_from_occupancy(const OccupancyGrid& occupancy);
// load_ros_occupancy, then grid_from_occupancy.
GridMap load_ros_map(const std::string& yaml_path);

// --- Dispatch -------------------------------------------------------------------------------------
// By extension (case-insensitive): .map (Moving AI), .png (threshold 128), .pgm (threshold 128),
// .npy (with `<stem>_height.npy` next to it, if present, as elevation) and .yaml/.yml (ROS; the
// yaml's resolution wins over resolution_m). Any other extension is an error.
GridMap load_map(const std::string& path, double resolution_m = 0.1);

}  // namespace bigha
