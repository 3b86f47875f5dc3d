// RgbImage drawing with cairo, PNG writing (read back with the map loader) and map pictures north up.
#include "bigha/core/image.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "bigha/core/map_io.hpp"
#include "bigha/core/render.hpp"
#include "map_test_files.hpp"

namespace bigha {
namespace {

namespace fs = std::filesystem;

int count_colour(const RgbImage& image, Rgb colour) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) n += image.get(x, y) == colour;
  }
  return n;
}

using ImageFileTest = test::MapFileTest;  // a test with its own temporary folder

TEST_F(ImageFileTest, PngRoundtripThroughTheMapLoader) {
  RgbImage image(7, 5, {255, 255, 255});
  image.set(0, 0, {0, 0, 0});
  image.set(6, 4, {255, 0, 0});   // luminance 76
  image.set(3, 2, {0, 255, 0});   // 150
  image.set(1, 4, {0, 0, 255});   // 29
  image.set(5, 1, {100, 100, 100});
  const std::string path = (dir_ / "roundtrip.png").string();
  image.write_png(path);

  const GreyImage grey = read_png_grey(path);
  ASSERT_EQ(grey.width, 7);
  ASSERT_EQ(grey.height, 5);
  EXPECT_EQ(grey.at(0, 0), 0);
  EXPECT_EQ(grey.at(6, 4), 76);
  EXPECT_EQ(grey.at(3, 2), 150);
  EXPECT_EQ(grey.at(1, 4), 29);
  EXPECT_EQ(grey.at(5, 1), 100);
  EXPECT_EQ(grey.at(2, 2), 255);

  // As a map the picture's top row is the northern row: picture (x, y) is grid cell (x, 4 - y).
  const GridMap map = load_png_map(path, 0.1, 128);
  ASSERT_EQ(map.width, 7);
  ASSERT_EQ(map.height, 5);
  EXPECT_EQ(map.traversability[map.index(0, 4)], 0);
  EXPECT_EQ(map.traversability[map.index(6, 0)], 0);
  EXPECT_EQ(map.traversability[map.index(3, 2)], 255);  // 150 >= 128
  EXPECT_EQ(map.traversability[map.index(5, 3)], 0);
  EXPECT_EQ(map.traversability[map.index(4, 1)], 255);
  EXPECT_EQ(map.traversability[map.index(0, 0)], 255);
}

TEST_F(ImageFileTest, WritePngFailureNamesThePath) {
  const std::string path = (dir_ / "no_such_dir" / "x.png").string();
  try {
    RgbImage(4, 4).write_png(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(RgbImage().write_png((dir_ / "empty.png").string()), std::runtime_error);  // 0 x 0
  EXPECT_FALSE(fs::exists(dir_ / "empty.png"));  // no broken file left behind
}

TEST(Image, SetGetClipAndBlend) {
  RgbImage image(3, 2, {10, 20, 30});
  EXPECT_EQ(image.get(2, 1), (Rgb{10, 20, 30}));
  image.set(-1, 0, {1, 1, 1});  // clipped, no crash
  image.set(3, 0, {1, 1, 1});
  EXPECT_EQ(count_colour(image, {10, 20, 30}), 6);
  RgbImage white(1, 1, {255, 255, 255});
  white.blend(0, 0, {0, 0, 0}, 0.5);
  EXPECT_NEAR(white.get(0, 0).r, 128, 1);
  white.blend(0, 0, {0, 0, 0}, 2.0);  // clamped to 1
  EXPECT_EQ(white.get(0, 0), (Rgb{0, 0, 0}));
  // A copy owns its pixels: drawing on it leaves the original alone.
  RgbImage copy = image;
  copy.fill_rect(0, 0, 3, 2, {200, 0, 0});
  EXPECT_EQ(count_colour(copy, {200, 0, 0}), 6);
  EXPECT_EQ(count_colour(image, {10, 20, 30}), 6);
}

TEST(Image, CairoLinesRectsAndCircles) {
  const Rgb ink{200, 0, 0};
  RgbImage rect(10, 10);
  rect.fill_rect(7, 7, 10, 10, ink);  // pixel-aligned, clipped to 3 x 3
  EXPECT_EQ(count_colour(rect, ink), 9);

  RgbImage disc(100, 100);
  disc.fill_circle(50.0, 50.0, 20.0, ink);
  const double area = std::numbers::pi * 20.0 * 20.0;
  int inked = 0;  // pixels at least half covered (anti-aliased edges are mixed)
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) inked += disc.get(x, y).g < 128;
  EXPECT_NEAR(inked, area, 0.03 * area);
  EXPECT_EQ(disc.get(50, 50), ink);
  EXPECT_EQ(disc.get(50, 75), (Rgb{255, 255, 255}));

  // A 3 px line along pixel row 10 (centre y = 10.5): rows 9 to 11 inked, rows 7 and 13 untouched.
  RgbImage thick(20, 20);
  thick.draw_line(2, 10.5, 17, 10.5, ink, 3.0);
  for (int y : {9, 10, 11}) EXPECT_EQ(thick.get(10, y), ink) << y;
  for (int y : {7, 13}) EXPECT_EQ(thick.get(10, y), (Rgb{255, 255, 255})) << y;

  RgbImage dashed(40, 40);
  dashed.draw_polygon({5, 5, 35, 5, 35, 35, 5, 35}, ink, 2.0, 0.5, true);
  const Rgb inside = dashed.get(20, 20);
  EXPECT_NEAR(inside.r, (255 + 200) / 2, 2);  // half ink over white
  EXPECT_NEAR(inside.g, 128, 2);
  EXPECT_EQ(dashed.get(5, 20), ink);  // the outline, on the left edge (dashes start at a corner)
}

TEST(Image, TextIsDejaVuWithDistinctGlyphs) {
  const Rgb ink{0, 0, 255};
  RgbImage image(200, 40);
  image.draw_text(3, 4, "Bi-IGHA* 42", ink, 12.0);
  const TextSize size = RgbImage::measure_text("Bi-IGHA* 42", 12.0);
  EXPECT_GT(size.width_px, 50);
  EXPECT_LT(size.width_px, 100);
  EXPECT_GT(size.height_px, 12);
  EXPECT_LT(size.height_px, 18);
  EXPECT_NEAR(RgbImage::measure_text("Bi-IGHA* 42", 24.0).width_px, 2 * size.width_px, 2.0);
  int inked = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.get(x, y) == Rgb{255, 255, 255}) continue;
      ++inked;
      EXPECT_TRUE(x >= 2 && x <= 4 + size.width_px && y >= 3 && y <= 5 + size.height_px) << x << ", " << y;
    }
  }
  EXPECT_GT(inked, 60);

  RgbImage blank(40, 20);
  blank.draw_text(0, 0, "   ", ink);
  EXPECT_EQ(count_colour(blank, {255, 255, 255}), 40 * 20);
  // Glyphs a 5 x 7 font confused ('g' read as '9') differ, as do O/0 and l/1.
  auto glyph = [&](const char* c) {
    RgbImage g(16, 20);
    g.draw_text(1, 1, c, ink, 14.0);
    std::vector<Rgb> pixels;
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 16; ++x) pixels.push_back(g.get(x, y));
    return pixels;
  };
  EXPECT_NE(glyph("g"), glyph("9"));
  EXPECT_NE(glyph("O"), glyph("0"));
  EXPECT_NE(glyph("l"), glyph("1"));
}

TEST(Image, ScaleBarLengths) {
  EXPECT_DOUBLE_EQ(scale_bar_length_m(50, 200), 2.0);    // at most 4 m: 2 m
  EXPECT_DOUBLE_EQ(scale_bar_length_m(50, 350), 5.0);    // at most 7 m: 5 m
  EXPECT_DOUBLE_EQ(scale_bar_length_m(10, 100), 10.0);   // exactly 10 m
  EXPECT_DOUBLE_EQ(scale_bar_length_m(1000, 150), 0.1);  // 15 cm: 10 cm
  EXPECT_DOUBLE_EQ(scale_bar_length_m(0, 100), 0.0);
}

TEST(RenderMap, NorthUpColoursAndScale) {
  GridMap map;
  map.width = 100;
  map.height = 50;
  map.resolution_m = 0.2;
  map.origin_x_m = 1.0;
  map.traversability.assign(100 * 50, 255);
  map.traversability[map.index(10, 20)] = 0;
  map.traversability[map.index(30, 20)] = 100;
  map.unknown.assign(100 * 50, 0);
  map.unknown[map.index(50, 40)] = 1;
  const RgbImage image = render_map(map, 1024);
  EXPECT_EQ(image.width(), 1000);  // 10 pixels per cell
  EXPECT_EQ(image.height(), 500);
  const MapToPixel& m = image.map_to_pixel();
  EXPECT_DOUBLE_EQ(m.px_per_m, 50.0);
  EXPECT_DOUBLE_EQ(m.x_px(map.x_of(10)), 105.0);  // centre of column 10
  // North up: grid row 20 (from the south) is picture rows 290..299 of 500 (from the top).
  EXPECT_DOUBLE_EQ(m.y_px(map.y_of(20)), 295.0);
  EXPECT_DOUBLE_EQ(m.y_px(map.origin_y_m + map.height_m()), 0.0);
  const Rgb obstacle = image.get(105, 295), free = image.get(505, 205), costly = image.get(305, 295);
  EXPECT_EQ(obstacle, kMapObstacleColour);
  EXPECT_EQ(image.get(105, 205), free);  // grid row 20 counted from the top would be here
  EXPECT_GT(free.r, 200);
  EXPECT_GT(costly.r, obstacle.r);
  EXPECT_LT(costly.r, free.r);
  EXPECT_EQ(image.get(505, 95), kMapUnknownColour);  // grid row 40: picture rows 90..99

  // Shrinking keeps a lone obstacle cell visible.
  GridMap big;
  big.width = 2048;
  big.height = 1024;
  big.traversability.assign(2048u * 1024u, 255);
  big.traversability[big.index(1001, 501)] = 0;
  const RgbImage small = render_map(big, 512);
  EXPECT_EQ(small.width(), 512);
  EXPECT_EQ(small.height(), 256);
  EXPECT_EQ(small.get(1001 / 4, (1023 - 501) / 4), kMapObstacleColour);
  EXPECT_EQ(count_colour(small, kMapObstacleColour), 1);
}

TEST(RenderMap, MarksTheWorldOrigin) {
  // Origin (-2, -1): the world's (0, 0) lies inside, at picture (20, 40) of an 80 x 60 map at 1 px per
  // 0.1 m cell (enlarged 12x by render_map): the marker's dot is drawn there, in black.
  GridMap map;
  map.width = 80;
  map.height = 60;
  map.resolution_m = 0.1;
  map.origin_x_m = -2.0;
  map.origin_y_m = -1.0;
  map.traversability.assign(80 * 60, 255);
  const RgbImage image = render_map(map, 960);
  const MapToPixel& m = image.map_to_pixel();
  EXPECT_DOUBLE_EQ(m.x_px(0.0), 240.0);
  EXPECT_DOUBLE_EQ(m.y_px(0.0), 600.0);
  EXPECT_EQ(image.get(240, 600), (Rgb{0, 0, 0}));
  EXPECT_NE(image.get(240, 600 - 20), image.get(400, 300));  // the y arrow runs up from it
  EXPECT_NE(image.get(240 + 20, 600), image.get(400, 300));  // the x arrow to the right
}

TEST(RenderMap, ElevationTintsAndShades) {
  GridMap map;
  map.width = 64;
  map.height = 64;
  map.traversability.assign(64 * 64, 255);
  map.elevation_m.resize(64 * 64);
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) map.elevation_m[map.index(c, r)] = static_cast<float>(std::sin(c * 0.2) * 0.5);
  }
  const RgbImage image = render_map(map, 64);
  // Light comes from the north-west.
  const Rgb a = image.get(5, 30);   // rising to the east: faces west, towards the light
  const Rgb b = image.get(20, 30);  // falling to the east: faces away
  EXPECT_GT(a.g, b.g + 20);
  EXPECT_FALSE(a.r == a.g && a.g == a.b);  // tinted, not grey

  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) map.elevation_m[map.index(c, r)] = static_cast<float>(std::sin(r * 0.2) * 0.5);
  }
  const RgbImage ns = render_map(map, 64);
  // Grid rows 0..7 rise to the north (face south, away from the light): picture rows 56..63.
  // Grid rows 10..20 fall to the north (face the light): picture rows 43..53.
  EXPECT_GT(ns.get(30, 48).g, ns.get(30, 60).g + 20);
}

}  // namespace
}  // namespace bigha
