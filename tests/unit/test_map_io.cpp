// Map loaders on the real shipped maps and on malformed files written here, one per failure class.
#include "bigha/core/map_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "map_test_files.hpp"

namespace bigha {
namespace {

using namespace bigha::test;
using ::testing::AllOf;
using ::testing::HasSubstr;

double blocked_fraction(const GridMap& map) {
  return static_cast<double>(std::count(map.traversability.begin(), map.traversability.end(), 0)) /
         static_cast<double>(map.traversability.size());
}

using MapIoTest = test::MapFileTest;


// --- Moving AI: real maps -------------------------------------------------------------------------

// Counts blocked characters of a Moving AI file directly from its text, as an independent oracle.
long count_blocked_chars(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  for (int i = 0; i < 4; ++i) std::getline(in, line);
  long blocked = 0;
  while (std::getline(in, line)) {
    for (char c : line) blocked += (c == '@' || c == 'O' || c == 'T' || c == 'W');
  }
  return blocked;
}

TEST(MovingAiReal, Berlin1024SizeAndBlockedFraction) {
  const std::string path = data_path("street/Berlin_0_1024.map");
  const GridMap map = load_movingai_map(path);
  EXPECT_EQ(map.width, 1024);
  EXPECT_EQ(map.height, 1024);
  EXPECT_DOUBLE_EQ(map.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(map.width_m(), 102.4);
  EXPECT_FALSE(map.has_elevation());
  EXPECT_NEAR(blocked_fraction(map), 0.242, 0.001);
  EXPECT_EQ(std::count(map.traversability.begin(), map.traversability.end(), 0), count_blocked_chars(read_bytes(path)));
  // Every cell is either blocked or fully free.
  EXPECT_EQ(std::count(map.traversability.begin(), map.traversability.end(), 0) +
                std::count(map.traversability.begin(), map.traversability.end(), 255),
            static_cast<long>(map.traversability.size()));
}

TEST(MovingAiReal, AllStreetMaps256) {
  for (const char* name : {"Berlin_1_256", "Boston_0_256", "Milan_0_256", "Paris_1_256", "Shanghai_0_256"}) {
    SCOPED_TRACE(name);
    const std::string path = data_path(std::string("street/") + name + ".map");
    const GridMap map = load_movingai_map(path, 0.25);
    EXPECT_EQ(map.width, 256);
    EXPECT_EQ(map.height, 256);
    EXPECT_DOUBLE_EQ(map.resolution_m, 0.25);
    EXPECT_GT(blocked_fraction(map), 0.15);
    EXPECT_LT(blocked_fraction(map), 0.40);
    EXPECT_EQ(std::count(map.traversability.begin(), map.traversability.end(), 0), count_blocked_chars(read_bytes(path)));
  }
}

TEST(MovingAiReal, TreeCellsAreBlocked) {
  for (const char* name : {"street/Milan_0_256.map", "street/Shanghai_0_256.map"}) {
    SCOPED_TRACE(name);
    const std::string path = data_path(name);
    const std::string text = read_bytes(path);
    const GridMap map = load_movingai_map(path);
    std::istringstream in(text);
    std::string line;
    for (int i = 0; i < 4; ++i) std::getline(in, line);
    int trees = 0;
    for (int row = 0; std::getline(in, line); ++row) {
      for (int col = 0; col < static_cast<int>(line.size()); ++col) {
        if (line[col] != 'T') continue;
        ++trees;
        EXPECT_EQ(map.traversability[map.index(col, map.row_of_image_row(row))], 0) << "T at col " << col << ", line row " << row;
      }
    }
    EXPECT_GT(trees, 0);
  }
}

TEST(MovingAiReal, Den520dIs256WideAnd257High) {
  const GridMap map = load_movingai_map(data_path("game/den520d.map"));
  EXPECT_EQ(map.width, 256);   // header: width 256
  EXPECT_EQ(map.height, 257);  // header: height 257
  EXPECT_GT(blocked_fraction(map), 0.3);
}

// --- Moving AI: small files -----------------------------------------------------------------------

TEST_F(MapIoTest, MovingAiCellsAndCrlf) {
  const std::string body = "type octile\nheight 3\nwidth 4\nmap\n.G@S\nOTW.\n....\n";
  std::string crlf;
  for (char c : body) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  for (const std::string& text : {body, crlf}) {
    const GridMap map = load_movingai_map(write("small.map", text), 0.5);
    ASSERT_EQ(map.width, 4);
    ASSERT_EQ(map.height, 3);
    // Grid rows from the south: the file's last line first.
    const std::vector<uint8_t> expected = {255, 255, 255, 255, 0, 0, 0, 255, 255, 255, 0, 255};
    EXPECT_EQ(map.traversability, expected);
    EXPECT_DOUBLE_EQ(map.resolution_m, 0.5);
  }
}

TEST_F(MapIoTest, MovingAiLastRowWithoutNewline) {
  const GridMap map = load_movingai_map(write("nonl.map", "type octile\nheight 2\nwidth 2\nmap\n..\n.@"));
  EXPECT_EQ(map.traversability[1], 0);  // the last line is the southern row, grid row 0
}

TEST_F(MapIoTest, MovingAiMissingFile) {
  const std::string path = (dir_ / "nope.map").string();
  EXPECT_THAT(load_error([&] { load_movingai_map(path); }), AllOf(HasSubstr(path), HasSubstr("cannot open file")));
}

TEST_F(MapIoTest, MovingAiWrongHeader) {
  const std::string path = write("hdr.map", "type octagonal\nheight 2\nwidth 2\nmap\n..\n..\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(path); }),
              AllOf(HasSubstr(path), HasSubstr("line 1"), HasSubstr("type octile")));
  const std::string path2 = write("hdr2.map", "type octile\nhieght 2\nwidth 2\nmap\n..\n..\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(path2); }), AllOf(HasSubstr("line 2"), HasSubstr("height")));
  const std::string path3 = write("hdr3.map", "type octile\nheight 2\nwidth 2\nmapp\n..\n..\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(path3); }), AllOf(HasSubstr("line 4"), HasSubstr("expected 'map'")));
  EXPECT_THAT(load_error([&] { load_movingai_map(write("empty.map", "")); }), HasSubstr("truncated header"));
}

TEST_F(MapIoTest, MovingAiTruncated) {
  const std::string path = write("short.map", "type octile\nheight 3\nwidth 2\nmap\n..\n..\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(path); }),
              AllOf(HasSubstr(path), HasSubstr("truncated"), HasSubstr("found 2 rows, expected 3")));
}

TEST_F(MapIoTest, MovingAiWrongRowLength) {
  const std::string path = write("row.map", "type octile\nheight 3\nwidth 4\nmap\n....\n...\n....\n");
  EXPECT_EQ(load_error([&] { load_movingai_map(path); }), path + ": line 6: row 2 has 3 characters, expected 4");
}

TEST_F(MapIoTest, MovingAiUnknownCharacter) {
  const std::string path = write("char.map", "type octile\nheight 2\nwidth 4\nmap\n....\n..x.\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(path); }),
              AllOf(HasSubstr(path), HasSubstr("line 6, column 3"), HasSubstr("unknown character 'x'")));
}

TEST_F(MapIoTest, MovingAiAbsurdSizeAndTrailingText) {
  const std::string big = write("big.map", "type octile\nheight 30000\nwidth 4\nmap\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(big); }), AllOf(HasSubstr("height 30000"), HasSubstr("out of range")));
  const std::string zero = write("zero.map", "type octile\nheight 0\nwidth 4\nmap\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(zero); }), HasSubstr("out of range"));
  const std::string extra = write("extra.map", "type octile\nheight 1\nwidth 2\nmap\n..\n..\n");
  EXPECT_THAT(load_error([&] { load_movingai_map(extra); }), AllOf(HasSubstr("line 6"), HasSubstr("unexpected text")));
  EXPECT_THAT(load_error([&] { load_movingai_map(extra, -1.0); }), HasSubstr("resolution"));
}

// --- PNG ------------------------------------------------------------------------------------------

TEST(PngReal, BerlinRgba1073) {
  const std::string path = data_path("street/Berlin_0_1024.png");
  const GreyImage grey = read_png_grey(path);
  EXPECT_EQ(grey.width, 1073);
  EXPECT_EQ(grey.height, 1073);
  const GridMap map = load_png_map(path);
  EXPECT_EQ(map.width, 1073);
  EXPECT_EQ(map.height, 1073);
  // Same street network as the .map file, resampled: about a quarter blocked.
  EXPECT_NEAR(blocked_fraction(map), 0.259, 0.01);
}

TEST(PngReal, Bottlenecks512) {
  for (const char* name : {"bottleneck/single_17_512.png", "bottleneck/multi_17_512.png"}) {
    SCOPED_TRACE(name);
    const GridMap map = load_png_map(data_path(name));
    EXPECT_EQ(map.width, 512);
    EXPECT_EQ(map.height, 512);
    EXPECT_GT(blocked_fraction(map), 0.1);
    EXPECT_LT(blocked_fraction(map), 0.4);
  }
}

TEST_F(MapIoTest, PngColourTypesToGrey) {
  // 8-bit grey, 2 x 2.
  const auto grey8 = read_png_grey(write("g8.png", PngBuilder::encode(2, 2, 8, 0, PngBuilder::rows({B({0x00, 0x80}), B({0xff, 0x7f})}))));
  EXPECT_EQ(grey8.pixels, (std::vector<uint8_t>{0, 128, 255, 127}));
  // 16-bit grey keeps the high byte.
  const auto grey16 = read_png_grey(write("g16.png", PngBuilder::encode(2, 1, 16, 0, PngBuilder::rows({B({0x12, 0x34, 0xab, 0xcd})}))));
  EXPECT_EQ(grey16.pixels, (std::vector<uint8_t>{0x12, 0xab}));
  // Grey + alpha: alpha ignored.
  const auto ga = read_png_grey(write("ga.png", PngBuilder::encode(2, 1, 8, 4, PngBuilder::rows({B({0x40, 0x00, 0xc0, 0xff})}))));
  EXPECT_EQ(ga.pixels, (std::vector<uint8_t>{0x40, 0xc0}));
  // RGB: luminance 0.299 R + 0.587 G + 0.114 B.
  const auto rgb = read_png_grey(write("rgb.png", PngBuilder::encode(3, 1, 8, 2, PngBuilder::rows({B({0xff, 0, 0, 0, 0xff, 0, 0, 0, 0xff})}))));
  EXPECT_EQ(rgb.pixels, (std::vector<uint8_t>{76, 150, 29}));
  // RGBA.
  const auto rgba = read_png_grey(write("rgba.png", PngBuilder::encode(1, 1, 8, 6, PngBuilder::rows({B({0xff, 0xff, 0xff, 0x00})}))));
  EXPECT_EQ(rgba.pixels, (std::vector<uint8_t>{255}));
  // Palette, 8-bit indices.
  const auto pal = read_png_grey(write("pal.png", PngBuilder::encode(2, 1, 8, 3, PngBuilder::rows({B({1, 0})}),
                                                                     B({0, 0, 0, 0xff, 0xff, 0xff}))));
  EXPECT_EQ(pal.pixels, (std::vector<uint8_t>{255, 0}));
  // 1-bit grey expands to 0/255.
  const auto bits = read_png_grey(write("g1.png", PngBuilder::encode(8, 1, 1, 0, PngBuilder::rows({B({0xa5})}))));
  EXPECT_EQ(bits.pixels, (std::vector<uint8_t>{255, 0, 255, 0, 0, 255, 0, 255}));
}

TEST_F(MapIoTest, PngThreshold) {
  const std::string path = write("t.png", PngBuilder::encode(4, 1, 8, 0, PngBuilder::rows({B({0x00, 0x7f, 0x80, 0xff})})));
  EXPECT_EQ(load_png_map(path).traversability, (std::vector<uint8_t>{0, 0, 255, 255}));
  EXPECT_EQ(load_png_map(path, 0.1, 200).traversability, (std::vector<uint8_t>{0, 0, 0, 255}));
  EXPECT_THAT(load_error([&] { load_png_map(path, 0.1, 300); }), HasSubstr("threshold"));
}

TEST_F(MapIoTest, PngBadFiles) {
  const std::string text = write("text.png", "this is not a picture");
  EXPECT_THAT(load_error([&] { load_png_map(text); }), AllOf(HasSubstr(text), HasSubstr("not a PNG")));

  const std::string real = read_bytes(data_path("bottleneck/single_17_512.png"));
  const std::string cut = write("cut.png", real.substr(0, real.size() / 2));
  EXPECT_THAT(load_error([&] { load_png_map(cut); }), AllOf(HasSubstr(cut), HasSubstr("invalid PNG")));

  std::string corrupt = PngBuilder::encode(2, 2, 8, 0, PngBuilder::rows({B({0x00, 0x80}), B({0xff, 0x7f})}));
  corrupt[45] ^= 0x55;  // inside IDAT: the CRC no longer matches
  const std::string bad_crc = write("crc.png", corrupt);
  EXPECT_THAT(load_error([&] { load_png_map(bad_crc); }), HasSubstr("invalid PNG"));

  const std::string missing = (dir_ / "missing.png").string();
  EXPECT_THAT(load_error([&] { load_png_map(missing); }), AllOf(HasSubstr(missing), HasSubstr("cannot open")));
}

// --- NumPy ----------------------------------------------------------------------------------------

TEST(NpyReal, Race2TraversabilityAndHeight) {
  const NpyArray trav = load_npy(data_path("offroad/race-2.npy"));
  EXPECT_EQ(trav.dtype, NpyDtype::kUint8);
  EXPECT_EQ(trav.shape, (std::vector<std::size_t>{512, 512}));
  const GridMap map = load_npy_map(data_path("offroad/race-2.npy"));
  EXPECT_EQ(map.width, 512);
  EXPECT_EQ(map.height, 512);
  EXPECT_NEAR(blocked_fraction(map), 0.031, 0.001);
  EXPECT_FALSE(map.has_elevation());

  const NpyArray height = load_npy(data_path("offroad/race-2_height.npy"));
  EXPECT_EQ(height.dtype, NpyDtype::kFloat32);
  EXPECT_EQ(height.shape, (std::vector<std::size_t>{512, 512}));
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < height.size(); ++i) {
    lo = std::min(lo, height.value(i));
    hi = std::max(hi, height.value(i));
  }
  EXPECT_NEAR(lo, 43.3, 0.05);
  EXPECT_NEAR(hi, 61.2, 0.05);
}

TEST(NpyReal, LoadMapFindsTheHeightSibling) {
  const GridMap map = load_map(data_path("offroad/race-2.npy"));
  ASSERT_TRUE(map.has_elevation());
  const auto [lo, hi] = std::minmax_element(map.elevation_m.begin(), map.elevation_m.end());
  EXPECT_NEAR(*lo, 43.3, 0.05);
  EXPECT_NEAR(*hi, 61.2, 0.05);
  EXPECT_NO_THROW(map.validate());
}

TEST_F(MapIoTest, NpyUint8AndFloatAndVersion2) {
  const std::string u8 = write("u8.npy", npy_bytes("|u1", false, "(2, 3)", raw<uint8_t>({0, 7, 255, 1, 0, 200})));
  const GridMap map = load_npy_map(u8);
  EXPECT_EQ(map.width, 3);
  EXPECT_EQ(map.height, 2);
  EXPECT_EQ(map.traversability, (std::vector<uint8_t>{1, 0, 200, 0, 7, 255}));  // values kept, array row 0 north

  const std::string f4 = write("f4.npy", npy_bytes("<f4", false, "(1, 4)", raw<float>({0.0f, 0.4f, 0.6f, 1.0f})));
  EXPECT_EQ(load_npy_map(f4).traversability, (std::vector<uint8_t>{0, 0, 255, 255}));

  const std::string f8v2 = write("f8.npy", npy_bytes("<f8", false, "(2, 1)", raw<double>({3.0, -1.0}), 2));
  const NpyArray a = load_npy(f8v2);
  EXPECT_EQ(a.dtype, NpyDtype::kFloat64);
  EXPECT_DOUBLE_EQ(a.value(0), 3.0);
  EXPECT_DOUBLE_EQ(a.value(1), -1.0);

  const std::string b1 = write("b1.npy", npy_bytes("|b1", false, "(1, 2)", raw<uint8_t>({1, 0})));
  EXPECT_EQ(load_npy_map(b1).traversability, (std::vector<uint8_t>{255, 0}));

  const std::string elev = write("e.npy", npy_bytes("<f4", false, "(2, 3)", raw<float>({1, 2, 3, 4, 5, 6.5f})));
  const GridMap with_elevation = load_npy_map(u8, elev, 0.2);
  ASSERT_TRUE(with_elevation.has_elevation());
  EXPECT_FLOAT_EQ(with_elevation.elevation_m[2], 6.5f);  // flipped like traversability
  EXPECT_FLOAT_EQ(with_elevation.elevation_m[3], 1.0f);
  EXPECT_DOUBLE_EQ(with_elevation.resolution_m, 0.2);
}

TEST_F(MapIoTest, NpyBadMagic) {
  const std::string path = write("magic.npy", std::string("\x93NUMPZ\x01\x00\x10\x00{}", 12));
  EXPECT_THAT(load_error([&] { load_npy(path); }), AllOf(HasSubstr(path), HasSubstr("bad magic")));
}

TEST_F(MapIoTest, NpyTruncatedHeader) {
  const std::string full = npy_bytes("|u1", false, "(2, 2)", raw<uint8_t>({1, 2, 3, 4}));
  const std::string path = write("hdr.npy", full.substr(0, 40));
  EXPECT_THAT(load_error([&] { load_npy(path); }), AllOf(HasSubstr(path), HasSubstr("truncated header")));
  const std::string tiny = write("tiny.npy", full.substr(0, 8));
  EXPECT_THAT(load_error([&] { load_npy(tiny); }), HasSubstr("truncated header"));
}

TEST_F(MapIoTest, NpyTruncatedData) {
  const std::string path = write("data.npy", npy_bytes("<f4", false, "(2, 2)", raw<float>({1, 2, 3})));
  EXPECT_THAT(load_error([&] { load_npy(path); }),
              AllOf(HasSubstr(path), HasSubstr("truncated data"), HasSubstr("needs 16 bytes"), HasSubstr("holds 12")));
}

TEST_F(MapIoTest, NpyBadDtype) {
  const std::string path = write("i8.npy", npy_bytes("<i8", false, "(1, 1)", raw<int64_t>({1})));
  EXPECT_THAT(load_error([&] { load_npy(path); }), AllOf(HasSubstr(path), HasSubstr("unsupported dtype '<i8'")));
}

TEST_F(MapIoTest, NpyFortranOrder) {
  const std::string path = write("f.npy", npy_bytes("|u1", true, "(2, 2)", raw<uint8_t>({1, 2, 3, 4})));
  EXPECT_THAT(load_error([&] { load_npy(path); }), AllOf(HasSubstr(path), HasSubstr("fortran_order")));
}

TEST_F(MapIoTest, NpyBadHeaderDict) {
  std::string bytes = npy_bytes("|u1", false, "(2, 2)", raw<uint8_t>({1, 2, 3, 4}));
  bytes.replace(bytes.find("'shape'"), 7, "'shapo'");
  const std::string path = write("dict.npy", bytes);
  EXPECT_THAT(load_error([&] { load_npy(path); }), HasSubstr("no 'shape'"));
}

TEST_F(MapIoTest, NpyShapeMismatchAndNotTwoD) {
  const std::string trav = write("t.npy", npy_bytes("|u1", false, "(2, 2)", raw<uint8_t>({1, 2, 3, 4})));
  const std::string elev = write("e.npy", npy_bytes("<f4", false, "(2, 3)", raw<float>({1, 2, 3, 4, 5, 6})));
  EXPECT_THAT(load_error([&] { load_npy_map(trav, elev); }),
              AllOf(HasSubstr(elev), HasSubstr("(2, 3)"), HasSubstr("does not match"), HasSubstr("(2, 2)")));
  const std::string cube = write("c.npy", npy_bytes("|u1", false, "(2, 1, 2)", raw<uint8_t>({1, 2, 3, 4})));
  EXPECT_THAT(load_error([&] { load_npy_map(cube); }), HasSubstr("2-D"));
  const std::string int_elev = write("ie.npy", npy_bytes("|u1", false, "(2, 2)", raw<uint8_t>({1, 2, 3, 4})));
  EXPECT_THAT(load_error([&] { load_npy_map(trav, int_elev); }), HasSubstr("float32"));
}

TEST_F(MapIoTest, NpyNonFiniteElevation) {
  const std::string trav = write("t.npy", npy_bytes("|u1", false, "(2, 2)", raw<uint8_t>({1, 2, 3, 4})));
  const std::string elev = write("e.npy", npy_bytes("<f4", false, "(2, 2)", raw<float>({1, 2, NAN, 4})));
  EXPECT_THAT(load_error([&] { load_npy_map(trav, elev); }),
              AllOf(HasSubstr(elev), HasSubstr("row 1, column 0"), HasSubstr("not finite")));
}

// --- Dispatch -------------------------------------------------------------------------------------

TEST_F(MapIoTest, LoadMapDispatch) {
  EXPECT_EQ(load_map(data_path("street/Berlin_1_256.map")).width, 256);
  EXPECT_EQ(load_map(data_path("bottleneck/single_17_512.png")).width, 512);
  const std::string path = write("map.tiff", "x");
  EXPECT_THAT(load_error([&] { load_map(path); }), AllOf(HasSubstr(path), HasSubstr("unknown map file extension '.tiff'")));
  const std::string upper = write("SMALL.MAP", "type octile\nheight 1\nwidth 1\nmap\n@\n");
  EXPECT_EQ(load_map(upper).traversability, std::vector<uint8_t>{0});
}

}  // namespace
}  // namespace bigha
