// The daemon's conversions at the wire: paths beyond limits.max_path_states are thinned evenly,
// keeping the first and the last state, and the sample says how many states were planned; a whole
// path carries its pieces and whether it is executable, a thinned one no pieces; a map update keeps
// its origin, its cell order (from the southern row) and its unknown cells and policy.
#include "wire_convert.hpp"

#include <gtest/gtest.h>

namespace {

using namespace bigha;

service::ReplyRoute route() { return {"request-7", "subject:CN=planner", "subject:CN=planner", false, "guid:0102030405060708090a0b0c", {}}; }

PlanSolutionEvent path_of(std::size_t n) {
  PlanSolutionEvent e;
  e.cost = 12.5;
  for (std::size_t i = 0; i < n; ++i) {
    e.path.push_back({static_cast<double>(i), 0.0, 0.0});
    e.times_s.push_back(0.05 * static_cast<double>(i));
  }
  return e;
}

TEST(WireConvert, LongPathsAreThinnedAndSaySo) {
  const wire::PlanSolution s = service::to_wire_solution("d", route(), 0, 3, path_of(101), 11);
  ASSERT_EQ(s.path().size(), 11u);
  EXPECT_EQ(s.path_states_planned(), 101u);
  EXPECT_EQ(s.path().front().state()[0], 0.0);
  EXPECT_EQ(s.path().back().state()[0], 100.0);
  EXPECT_EQ(s.path()[5].state()[0], 50.0) << "evenly thinned";
  EXPECT_DOUBLE_EQ(s.path()[5].time_s(), 2.5);
  EXPECT_EQ(s.requester(), "guid:0102030405060708090a0b0c") << "answers name the requesting participant";
  EXPECT_EQ(s.map_version(), 3u);
}

TEST(WireConvert, ShortPathsAreSentWhole) {
  PlanSolutionEvent e = path_of(7);
  e.executable = false;
  e.pieces = {{PieceKind::kEdge, 3, 0, 2, 5.0}, {PieceKind::kBridge, -1, 2, 4, 1.5}, {PieceKind::kConnection, -1, 4, 6, 6.0}};
  const wire::PlanSolution s = service::to_wire_solution("d", route(), 0, 3, e, 11);
  ASSERT_EQ(s.path().size(), 7u);
  EXPECT_EQ(s.path_states_planned(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(s.path()[i].state()[0], static_cast<double>(i));
  EXPECT_FALSE(s.executable());
  ASSERT_EQ(s.pieces().size(), 3u);
  EXPECT_EQ(s.pieces()[0].kind(), wire::PIECE_EDGE);
  EXPECT_EQ(s.pieces()[0].control(), 3);
  EXPECT_EQ(s.pieces()[1].kind(), wire::PIECE_BRIDGE);
  EXPECT_EQ(s.pieces()[2].kind(), wire::PIECE_CONNECTION);
  EXPECT_EQ(s.pieces()[2].first_state(), 4u);
  EXPECT_EQ(s.pieces()[2].last_state(), 6u);
  EXPECT_DOUBLE_EQ(s.pieces()[2].cost(), 6.0);
}

TEST(WireConvert, ThinnedPathsCarryNoPieces) {
  PlanSolutionEvent e = path_of(101);
  e.pieces = {{PieceKind::kEdge, 0, 0, 100, 1.0}};
  EXPECT_TRUE(service::to_wire_solution("d", route(), 0, 3, e, 11).pieces().empty());
}

TEST(WireConvert, MapUpdatesKeepOriginCellOrderAndUnknownCells) {
  wire::MapUpdate m;
  m.map_id("room");
  m.version(4);
  m.kind(wire::MAP_FULL);
  m.resolution_m(0.05);
  m.origin_x_m(-2.0);
  m.origin_y_m(-1.0);
  m.width(3);
  m.height(2);
  m.traversability({255, 0, 255, 255, 255, 0});  // row 0 (south) first
  m.unknown({0, 0, 0, 1, 0, 0});
  m.allow_unknown(true);
  const service::MapUpdateData u = service::to_map_update(std::move(m), "guid:mapper");
  EXPECT_DOUBLE_EQ(u.grid.origin_x_m, -2.0);
  EXPECT_DOUBLE_EQ(u.grid.origin_y_m, -1.0);
  EXPECT_FALSE(u.grid.is_free_point(-2.0 + 0.06, -1.0 + 0.01));  // southern row, column 1
  EXPECT_TRUE(u.grid.is_unknown_cell(0, 1));
  EXPECT_TRUE(u.grid.allow_unknown);
  const MapSnapshotPtr snapshot = MapSnapshot::build(u.grid);
  EXPECT_TRUE(snapshot->grid.is_free_cell(0, 1)) << "allowed unknown cells are drivable";
}

TEST(WireConvert, MessagesAreCutToTheWireBoundAtACharacter) {
  service::StatusEvent e;
  e.route = route();
  e.message.assign(BIGHA_MAX_MESSAGE_LENGTH - 2, 'x');
  e.message += "\u00e9\u00e9";  // 4 bytes of UTF-8 past the bound
  const wire::PlanStatus s = service::to_wire_status("d", e);
  const std::string m = s.message().to_string();
  EXPECT_LE(m.size(), BIGHA_MAX_MESSAGE_LENGTH);
  EXPECT_TRUE(m.ends_with("...")) << m;
  EXPECT_NE(static_cast<unsigned char>(m[m.size() - 4]), 0xC3) << "not cut inside a two-byte character";
}

}  // namespace
