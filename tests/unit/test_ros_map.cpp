// map.yaml read as nav2_map_server reads it: every YAML style, negate, the three modes, the thresholds
// at their edges, transparency, unknown cells and their policy, and clear errors for bad files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "map_test_files.hpp"

namespace bigha {
namespace {

using namespace bigha::test;
using ::testing::AllOf;
using ::testing::HasSubstr;
using RosMapTest = MapFileTest;

constexpr const char* kGoodYaml =
    "image: room.pgm\n"
    "resolution: 0.05  # metres per pixel\n"
    "origin: [-1.5, 2.0, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

// Image row 0 {0, 254, 200, 100, 30} is the NORTHERN row, image row 1 {254 x 4, 0} the southern one.
// Grey 0 is occupied (occ = 1), 254 free (0.004), 200 unknown (0.216), 100 unknown (0.608 < 0.65),
// 30 occupied (0.88).
const std::string kRoomPixels = B({0, 254, 200, 100, 30, 254, 254, 254, 254, 0});

TEST_F(RosMapTest, TrinaryGridFromTheSouthernRowWithUnknownCells) {
  write("room.pgm", pgm(5, 2, kRoomPixels));
  const std::string yaml = write("room.yaml", kGoodYaml);
  const OccupancyGrid occupancy = load_ros_occupancy(yaml);
  EXPECT_EQ(occupancy.data, (std::vector<int8_t>{0, 0, 0, 0, 100, 100, 0, -1, -1, 100}));
  const GridMap map = load_ros_map(yaml);
  EXPECT_EQ(map.width, 5);
  EXPECT_EQ(map.height, 2);
  EXPECT_DOUBLE_EQ(map.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(map.origin_x_m, -1.5);
  EXPECT_DOUBLE_EQ(map.origin_y_m, 2.0);
  EXPECT_EQ(map.traversability, (std::vector<uint8_t>{255, 255, 255, 255, 0, 0, 255, 0, 0, 0}));
  EXPECT_EQ(map.unknown, (std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0, 1, 1, 0}));
  EXPECT_FALSE(map.allow_unknown);
  EXPECT_EQ(load_map(yaml).traversability, map.traversability);
  // The lower-left pixel's corner is the origin: the image's bottom-left pixel holds (-1.5, 2.0).
  EXPECT_EQ(map.row_of(2.0 + 0.01), 0);
  EXPECT_TRUE(map.is_free_point(-1.5 + 0.01, 2.0 + 0.01));
  EXPECT_FALSE(map.is_free_point(-1.5 + 0.01, 2.0 + 0.06));  // grey 0, the image's top-left pixel
}

TEST_F(RosMapTest, FlowAndBlockStylesReadTheSame) {
  write("room.pgm", pgm(5, 2, kRoomPixels));
  const GridMap plain = load_ros_map(write("plain.yaml", kGoodYaml));
  const std::string block =
      "# a map written by hand\n"
      "image: \"room.pgm\"\n"
      "resolution: 0.05\n"
      "origin:\n"
      "  - -1.5\n"
      "  - 2.0\n"
      "  - 0.0\n"
      "negate: false\n"
      "occupied_thresh: 0.65\n"
      "free_thresh: 0.196\n"
      "mode: trinary\n";
  const std::string flow =
      "{image: 'room.pgm', resolution: 5.0e-2, origin: [-1.5, 2, 0], negate: 0, occupied_thresh: 0.65, free_thresh: 0.196}\n";
  for (const std::string& text : {block, flow}) {
    const GridMap map = load_ros_map(write("styled.yaml", text));
    EXPECT_EQ(map.traversability, plain.traversability);
    EXPECT_EQ(map.unknown, plain.unknown);
    EXPECT_DOUBLE_EQ(map.origin_x_m, -1.5);
    EXPECT_DOUBLE_EQ(map.origin_y_m, 2.0);
    EXPECT_DOUBLE_EQ(map.resolution_m, 0.05);
  }
}

TEST_F(RosMapTest, NegateMakesDarkFree) {
  write("room.pgm", pgm(5, 2, kRoomPixels));
  for (const char* value : {"1", "true", "True"}) {
    SCOPED_TRACE(value);
    const OccupancyGrid o = load_ros_occupancy(write("neg.yaml", replaced(kGoodYaml, "negate: 0", std::string("negate: ") + value)));
    // occ = grey / 255: 254 occupied, 0 free, 200 occupied (0.78), 100 unknown (0.39), 30 free (0.12).
    EXPECT_EQ(o.data, (std::vector<int8_t>{100, 100, 100, 100, 0, 0, 100, 100, -1, 0}));
    EXPECT_TRUE(o.parameters.negate);
  }
}

TEST_F(RosMapTest, ThresholdsIncludeTheirEdges) {
  struct Pixel {
    uint8_t grey;
    int8_t expected;
  };
  auto expect_pixels = [](const RosMapParameters& p, std::initializer_list<Pixel> pixels) {
    for (const Pixel& px : pixels) EXPECT_EQ(ros_occupancy_of_pixel(p, px.grey), px.expected) << "grey " << int{px.grey};
  };
  // negate 1: occ = grey / 255 exactly (in single precision, as map_server): 51 / 255 is free_thresh
  // 0.2 and 204 / 255 is occupied_thresh 0.8.
  RosMapParameters p;
  p.negate = true;
  p.free_thresh = 0.2;
  p.occupied_thresh = 0.8;
  expect_pixels(p, {{51, 0}, {52, kOccupancyUnknown}, {203, kOccupancyUnknown}, {204, 100}});
  // scale: 52 gives round(100 (52/255 - 0.2) / 0.6) = round(0.65) = 1, 128 gives round(50.3) = 50.
  p.mode = RosMapMode::kScale;
  expect_pixels(p, {{51, 0}, {52, 1}, {128, 50}, {204, 100}});
  // Thresholds 0 and 1: only pure white is free and only pure black occupied.
  RosMapParameters edges;
  edges.free_thresh = 0.0;
  edges.occupied_thresh = 1.0;
  expect_pixels(edges, {{255, 0}, {254, kOccupancyUnknown}, {1, kOccupancyUnknown}, {0, 100}});
}

TEST_F(RosMapTest, ScaleModeKeepsOccupancyBetweenTheThresholds) {
  write("room.pgm", pgm(5, 2, kRoomPixels));
  const std::string yaml = write("scale.yaml", std::string(kGoodYaml) + "mode: scale\n");
  const OccupancyGrid o = load_ros_occupancy(yaml);
  // 200: 100 * (0.2157 - 0.196) / 0.454 = 4.3 -> 4; 100: 90.7 -> 91.
  EXPECT_EQ(o.data, (std::vector<int8_t>{0, 0, 0, 0, 100, 100, 0, 4, 91, 100}));
  const GridMap map = load_ros_map(yaml);
  EXPECT_FALSE(map.has_unknown());
  // Below lethal is drivable (as Nav2's static layer by default), the occupancy kept as cost.
  EXPECT_EQ(map.traversability[7], 255 - 10);  // 255 - round(2.54 * 4)
  EXPECT_EQ(map.traversability[8], 255 - 231);
  EXPECT_EQ(map.traversability[9], 0);
}

TEST_F(RosMapTest, RawModeTakesGreyAsOccupancy) {
  write("raw.pgm", pgm(5, 1, B({0, 37, 100, 101, 255})));
  const std::string text = replaced(replaced(kGoodYaml, "room.pgm", "raw.pgm"), "negate: 0", "negate: 1") + "mode: raw\n";
  EXPECT_EQ(load_ros_occupancy(write("raw.yaml", text)).data, (std::vector<int8_t>{0, 37, 100, -1, -1}));  // negate ignored
}

TEST_F(RosMapTest, TransparentPixelsAreUnknownExceptInRawMode) {
  // Grey + alpha: (0, opaque) occupied, (255, half transparent) unknown, (32, transparent).
  write("alpha.png", PngBuilder::encode(3, 1, 8, 4, PngBuilder::rows({B({0x00, 0xff, 0xff, 0x80, 0x20, 0x00})})));
  const std::string trinary = replaced(kGoodYaml, "room.pgm", "alpha.png");
  EXPECT_EQ(load_ros_occupancy(write("a.yaml", trinary)).data, (std::vector<int8_t>{100, -1, -1}));
  EXPECT_EQ(load_ros_occupancy(write("s.yaml", trinary + "mode: scale\n")).data, (std::vector<int8_t>{100, -1, -1}));
  EXPECT_EQ(load_ros_occupancy(write("r.yaml", trinary + "mode: raw\n")).data, (std::vector<int8_t>{0, -1, 32}));
}

TEST_F(RosMapTest, UnknownCellsFollowTheMapsPolicy) {
  write("room.pgm", pgm(5, 2, kRoomPixels));
  GridMap map = load_ros_map(write("room.yaml", kGoodYaml));
  const MapSnapshotPtr forbid = MapSnapshot::build(map);
  EXPECT_FALSE(forbid->grid.is_free_cell(2, 1));  // unknown
  EXPECT_TRUE(forbid->grid.is_free_cell(1, 1));
  map.allow_unknown = true;
  const MapSnapshotPtr allow = MapSnapshot::build(map);
  EXPECT_TRUE(allow->grid.is_free_cell(2, 1));
  EXPECT_EQ(allow->grid.traversability[map.index(2, 1)], kUnknownDrivableTraversability);
  EXPECT_FALSE(allow->grid.is_free_cell(4, 1));  // occupied stays occupied
  EXPECT_GT(allow->clearance.centre_distance_m(2, 1), 0.0f);
  EXPECT_EQ(forbid->clearance.centre_distance_m(2, 1), 0.0f);
}

TEST_F(RosMapTest, WithPngImage) {
  write("room.png", PngBuilder::encode(2, 1, 8, 0, PngBuilder::rows({B({0xff, 0x00})})));
  EXPECT_EQ(load_ros_map(write("png.yaml", replaced(kGoodYaml, "room.pgm", "\"room.png\""))).traversability,
            (std::vector<uint8_t>{255, 0}));
}

TEST_F(RosMapTest, ImageThatIsNoFile) {
  // An image path naming an endless device or a directory ends in a clear error, not a hang or an
  // allocation without bound.
  const std::string zero = write("zero.yaml", replaced(kGoodYaml, "room.pgm", "/dev/zero"));
  EXPECT_THAT(load_error([&] { load_ros_map(zero); }), AllOf(HasSubstr("/dev/zero"), HasSubstr("MiB")));
  const std::string dir = write("dir.yaml", replaced(kGoodYaml, "room.pgm", "/tmp"));
  EXPECT_THAT(load_error([&] { load_ros_map(dir); }), AllOf(HasSubstr("/tmp"), HasSubstr("directory")));
}

TEST_F(RosMapTest, MissingKeysNameTheKey) {
  write("room.pgm", pgm(1, 1, "\xfe"));
  for (const char* key : {"resolution", "negate", "free_thresh", "origin", "image"}) {
    SCOPED_TRACE(key);
    std::string text(kGoodYaml);
    const std::size_t at = text.find(key);
    text.erase(at, text.find('\n', at) - at + 1);
    const std::string yaml = write("nokey.yaml", text);
    EXPECT_THAT(load_error([&] { load_ros_map(yaml); }), AllOf(HasSubstr(yaml), HasSubstr(std::string("missing key '") + key)));
  }
}

TEST_F(RosMapTest, BadValuesNameKeyAndLine) {
  write("room.pgm", pgm(1, 1, "\xfe"));
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"[-1.5, 2.0, 0.0]", "[-1.5, 2.0, 0.3]", "yaw 0.3"},
      {"[-1.5, 2.0, 0.0]", "[-1.5, 2.0]", "expected 3 numbers"},
      {"0.05", "fine", "'fine' is not a finite number"},
      {"0.05", "-0.05", "resolution must be"},
      {"negate: 0", "negate: maybe", "expected 0, 1, true or false"},
      {"free_thresh: 0.196", "free_thresh: 0.7", "above occupied_thresh"},
      {"free_thresh: 0.196", "free_thresh: 1.5", "not between 0 and 1"},
      {"negate: 0", "negate: 0\nmode: Trinary", "expected trinary, scale or raw"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    const std::string yaml = write("bad.yaml", replaced(kGoodYaml, c.from, c.to));
    EXPECT_THAT(load_error([&] { load_ros_map(yaml); }), AllOf(HasSubstr(yaml), HasSubstr("line "), HasSubstr(c.expect)));
  }
  const std::string broken = write("broken.yaml", "image: [room.pgm\nresolution: 0.05\n");
  EXPECT_THAT(load_error([&] { load_ros_map(broken); }), AllOf(HasSubstr(broken), HasSubstr("not valid YAML")));
  const std::string list = write("list.yaml", "- image\n- resolution\n");
  EXPECT_THAT(load_error([&] { load_ros_map(list); }), AllOf(HasSubstr(list), HasSubstr("mapping")));
}

TEST_F(RosMapTest, MissingOrBrokenImage) {
  const std::string no_image = write("noimage.yaml", kGoodYaml);  // room.pgm is not written
  EXPECT_THAT(load_error([&] { load_ros_map(no_image); }),
              AllOf(HasSubstr(no_image), HasSubstr("key 'image'"), HasSubstr("room.pgm"), HasSubstr("cannot open")));
  write("room.pgm", "P2\n1 1\n255\n0\n");
  EXPECT_THAT(load_error([&] { load_ros_map(no_image); }), HasSubstr("P2"));
  write("room.pgm", pgm(3, 3, "\xfe\xfe"));
  EXPECT_THAT(load_error([&] { load_ros_map(no_image); }), HasSubstr("truncated"));
}

}  // namespace
}  // namespace bigha
