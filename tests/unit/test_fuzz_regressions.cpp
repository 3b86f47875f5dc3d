// Regression tests for what the libFuzzer targets in fuzz/ found in the core's loaders (scripts/fuzz.sh).
// Each test names the target that found the problem and says what was wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "bigha/core/collision.hpp"
#include "bigha/core/grid_map.hpp"
#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"

// The largest single allocation (operator new) made while g_track_allocations is set: loaders must
// not allocate far more than the file they read holds. The replacements pair malloc with free, which
// GCC cannot see once it inlines them into the standard allocator.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<bool> g_track_allocations{false};
std::atomic<std::size_t> g_largest_allocation{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_track_allocations.load(std::memory_order_relaxed)) {
    std::size_t seen = g_largest_allocation.load(std::memory_order_relaxed);
    while (size > seen && !g_largest_allocation.compare_exchange_weak(seen, size)) {
    }
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace bigha {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

class FuzzRegressionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bigha_fuzz_regressions_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  // The MapLoadError message f throws and the largest allocation made meanwhile.
  static std::string load_error(const std::function<void()>& f, std::size_t* largest) {
    g_largest_allocation = 0;
    g_track_allocations = true;
    std::string message = "<no MapLoadError thrown>";
    try {
      f();
    } catch (const MapLoadError& e) {
      message = e.what();
    }
    g_track_allocations = false;
    *largest = g_largest_allocation;
    return message;
  }

  fs::path dir_;
};

// fuzz_movingai: a header claiming the largest allowed map (20000 x 20000) over a file of a few bytes
// allocated all 400 MB of cells before reading the first row (about 10^7 times the input). The cells
// now grow with the rows that check out.
TEST_F(FuzzRegressionTest, MovingAiHugeHeaderOverShortFileAllocatesLittle) {
  const std::string path = write("huge.map", "type octile\nheight 20000\nwidth 20000\nmap\n....\n");
  std::size_t largest = 0;
  EXPECT_THAT(load_error([&] { load_movingai_map(path); }, &largest),
              AllOf(HasSubstr(path), HasSubstr("line 5: row 1 has 4 characters, expected 20000")));
  EXPECT_LT(largest, std::size_t{1} << 20);

  const std::string tall = write("tall.map", "type octile\nheight 20000\nwidth 2\nmap\n..\n@@\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(tall); }, &largest),
              AllOf(HasSubstr(tall), HasSubstr("truncated: found 2 rows, expected 20000")));
  EXPECT_LT(largest, std::size_t{1} << 20);
}

// The fix keeps complete maps exact: every cell in place (the file's last row is grid row 0, the south).
TEST_F(FuzzRegressionTest, MovingAiRowByRowFillKeepsCells) {
  const std::string path = write("ok.map", "type octile\nwidth 3\nheight 2\nmap\n.@T\nGS.\n");
  const GridMap map = load_movingai_map(path, 0.5);
  ASSERT_EQ(map.width, 3);
  ASSERT_EQ(map.height, 2);
  EXPECT_EQ(map.resolution_m, 0.5);
  EXPECT_EQ(map.traversability, (std::vector<uint8_t>{255, 255, 255, 255, 0, 0}));
  EXPECT_NO_THROW(map.validate());
}


GridMap free_map(int side, double resolution, double origin) {
  GridMap g;
  g.width = side;
  g.height = side;
  g.resolution_m = resolution;
  g.origin_x_m = origin;
  g.origin_y_m = origin;
  g.traversability.assign(static_cast<std::size_t>(side) * side, 255);
  return g;
}

// Found while writing fuzz/fuzz_request and fuzz/fuzz_map_update (a MapUpdate may carry any double):
// GridMap::validate took any positive finite resolution and any finite origin. With a resolution of
// 1e-300 m a car footprint spans about 1e300 cells and FastCollisionChecker's cell index overflowed
// int (UBSan: "-1.47835e+300 is outside the range of representable values of type 'int'",
// collision.cpp); with origin -1.7e308 and 1e308 m cells the far edge is infinite, contains() held for
// x = 1.7e308 and GridMap::col_of overflowed (grid_map.hpp). Both maps are now refused, so
// MapSnapshot::build (the daemon's map store, the planner) never sees them.
TEST(FuzzRegression, GridMapValidateRefusesAbsurdCellSizesAndInfiniteExtents) {
  EXPECT_THROW(free_map(4, 1e-300, 0.0).validate(), std::invalid_argument);
  EXPECT_THROW(free_map(4, 0.5 * kMinResolutionM, 0.0).validate(), std::invalid_argument);
  EXPECT_THROW(free_map(4, 2 * kMaxResolutionM, 0.0).validate(), std::invalid_argument);
  EXPECT_THROW(free_map(4, 1e308, -1.7e308).validate(), std::invalid_argument);
  EXPECT_THROW(MapSnapshot::build(free_map(4, 1e-300, 0.0)), std::invalid_argument);
  try {
    free_map(4, 1e308, -1.7e308).validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("resolution"));
  }
  // The ends of the range and large but finite frames stay valid.
  EXPECT_NO_THROW(free_map(4, kMinResolutionM, 0.0).validate());
  EXPECT_NO_THROW(free_map(4, kMaxResolutionM, -1e12).validate());
  EXPECT_NO_THROW(free_map(4, 0.1, 1e300).validate());
  // A footprint check at the smallest cell size stays within int cell indices (and takes well under a
  // second: 3 s on 1 um cells).
  const FastCollisionChecker checker(MapSnapshot::build(free_map(4, kMinResolutionM, 0.0)), Footprint{});
  EXPECT_FALSE(checker.is_free(2e-3, 2e-3, 0.3));  // the 2.6 m car sticks out of a 4 mm map
}

// The loaders refuse the same: a resolution argument out of range, and a ROS map.yaml whose
// resolution or origin makes a map validate() refuses, with MapLoadError naming the yaml.
TEST_F(FuzzRegressionTest, LoadersRefuseResolutionsGridMapRefuses) {
  const std::string map = write("ok.map", "type octile\nheight 1\nwidth 1\nmap\n.\n");
  std::size_t largest = 0;
  EXPECT_THAT(load_error([&] { load_movingai_map(map, 1e-300); }, &largest), HasSubstr("resolution must be"));
  EXPECT_THAT(load_error([&] { load_movingai_map(map, 1e7); }, &largest), HasSubstr("resolution must be"));
  write("map.pgm", std::string("P5\n2 1\n255\n") + '\xff' + '\x00');
  const std::string yaml_tiny = write("tiny.yaml",
      "image: map.pgm\nresolution: 1e-300\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 0\n");
  EXPECT_THAT(load_error([&] { load_ros_map(yaml_tiny); }, &largest), AllOf(HasSubstr(yaml_tiny), HasSubstr("resolution")));
  const std::string yaml_far = write("far.yaml",
      "image: map.pgm\nresolution: 1e308\norigin: [-1.7e308, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 0\n");
  EXPECT_THAT(load_error([&] { load_ros_map(yaml_far); }, &largest), AllOf(HasSubstr(yaml_far), HasSubstr("resolution")));
  const std::string yaml_ok = write("ok.yaml",
      "image: map.pgm\nresolution: 0.05\norigin: [-3, 1e6, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 0\n");
  EXPECT_NO_THROW(load_ros_map(yaml_ok));
}

// fuzz_png: a PNG of a few dozen bytes whose header announces 20000 x 20000 RGBA made the decoder
// malloc 1.6 GB of rows before finding the data missing (and ran the fuzzer at a few hundred inputs a
// second). A file too short to hold the rows even at deflate's best ratio is refused up front.
TEST_F(FuzzRegressionTest, PngHeaderAnnouncingHugeImageOverShortFileIsRefusedEarly) {
  auto be32 = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& body) {
    // CRC-32 of type + body (the polynomial of PNG, bit by bit).
    uint32_t crc = 0xffffffffu;
    for (unsigned char c : type + body) {
      crc ^= c;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return be32(static_cast<uint32_t>(body.size())) + type + body + be32(~crc);
  };
  const std::string signature = "\x89PNG\r\n\x1a\n";
  const std::string ihdr = be32(20000) + be32(20000) + std::string{8, 6, 0, 0, 0};  // 8-bit RGBA
  const std::string empty_zlib = "\x78\x9c\x03\x00\x00\x00\x00\x01";  // libpng reads the header up to IDAT
  const std::string path =
      write("huge.png", signature + chunk("IHDR", ihdr) + chunk("IDAT", empty_zlib) + chunk("IEND", ""));
  std::size_t largest = 0;
  EXPECT_THAT(load_error([&] { load_png_map(path); }, &largest),
              AllOf(HasSubstr(path), HasSubstr("too short for the image size in its header")));
}

}  // namespace
}  // namespace bigha
