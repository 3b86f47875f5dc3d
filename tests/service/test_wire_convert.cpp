// The daemon's conversion of solutions to the wire: paths beyond limits.max_path_states are thinned
// evenly, keeping the first and the last state, and the sample says how many states were planned.
#include "wire_convert.hpp"

#include <gtest/gtest.h>

namespace {

using namespace bigha;

service::ReplyRoute route() { return {"request-7", "subject:CN=planner", "guid:0102030405060708090a0b0c", {}}; }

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
  const wire::PlanSolution s = service::to_wire_solution("d", route(), 0, 3, path_of(7), 11);
  ASSERT_EQ(s.path().size(), 7u);
  EXPECT_EQ(s.path_states_planned(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(s.path()[i].state()[0], static_cast<double>(i));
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
