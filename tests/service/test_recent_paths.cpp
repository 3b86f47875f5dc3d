// The kept solutions warm starts begin from (service/recent_paths.hpp): the newest per request,
// the last two requests per identity, a share per process, and the global bounds, oldest out first;
// and the watches (service/path_watches.hpp) whose paths it keeps pinned.
#include <gtest/gtest.h>

#include <string>

#include "path_watches.hpp"
#include "recent_paths.hpp"

namespace bigha::service {
namespace {

// Built in place: GCC 12 warns falsely (-Wstringop-overflow) on "guid:" + std::to_string(i) inlined.
std::string id(const char* prefix, std::size_t i) {
  std::string s(prefix);
  s += std::to_string(i);
  return s;
}

PlanSolutionEvent solution(std::size_t states, double x) {
  PlanSolutionEvent e;
  for (std::size_t i = 0; i < states; ++i) {
    e.path.push_back({x + static_cast<double>(i), 0.0, 0.0});
    e.times_s.push_back(0.1 * static_cast<double>(i));
  }
  return e;
}

TEST(RecentPaths, TheNewestSolutionOfARequestIsKeptForItsIdentityAndModel) {
  RecentPaths r;
  r.remember("guid:a", "proc:a", "r1", "kinematic_car", solution(3, 0));
  r.remember("guid:a", "proc:a", "r1", "kinematic_car", solution(4, 10));  // replaces the earlier one
  const auto p = r.find("guid:a", "r1", "kinematic_car");
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->states.size(), 4u);
  EXPECT_EQ(p->states[0][0], 10.0);
  EXPECT_EQ(p->times_s.size(), 4u);
  EXPECT_FALSE(r.find("guid:b", "r1", "kinematic_car").has_value()) << "another identity's request of the same id";
  EXPECT_FALSE(r.find("guid:a", "r1", "hovercraft").has_value()) << "another model";
  EXPECT_EQ(r.paths(), 1u);
  EXPECT_EQ(r.numbers(), 4u * 3u + 4u);
}

TEST(RecentPaths, EachIdentityKeepsItsLastTwoRequestsAndTheTotalsAreBounded) {
  RecentPaths r;
  for (int i = 0; i < 5; ++i) r.remember("guid:a", "proc:a", id("r", static_cast<std::size_t>(i)), "kinematic_car", solution(2, i));
  r.remember("guid:b", "proc:b", "x", "kinematic_car", solution(2, 0));
  EXPECT_FALSE(r.find("guid:a", "r2", "kinematic_car").has_value());
  EXPECT_TRUE(r.find("guid:a", "r3", "kinematic_car").has_value());
  EXPECT_TRUE(r.find("guid:a", "r4", "kinematic_car").has_value());
  EXPECT_TRUE(r.find("guid:b", "x", "kinematic_car").has_value()) << "one identity's requests never push out another's";
  EXPECT_EQ(r.paths(), 3u);
  // Many identities: at most kMaxPaths paths, the oldest out first.
  for (std::size_t i = 0; i < RecentPaths::kMaxPaths + 10; ++i) r.remember(id("guid:", i), id("proc:", i), "q", "point2d", solution(1, 0));
  EXPECT_EQ(r.paths(), RecentPaths::kMaxPaths);
  EXPECT_FALSE(r.find("guid:0", "q", "point2d").has_value());
  EXPECT_TRUE(r.find(id("guid:", RecentPaths::kMaxPaths + 9), "q", "point2d").has_value());
  // A path beyond an account's share is not kept; the numbers never exceed the bounds.
  r.remember("guid:big", "proc:big", "huge", "kinematic_car", solution(RecentPaths::kMaxNumbersPerAccount / 4 + 1, 0));
  EXPECT_FALSE(r.find("guid:big", "huge", "kinematic_car").has_value());
  r.remember("guid:big", "proc:big", "large", "kinematic_car", solution(RecentPaths::kMaxNumbersPerAccount / 8, 0));
  EXPECT_TRUE(r.find("guid:big", "large", "kinematic_car").has_value());
  EXPECT_LE(r.numbers(), RecentPaths::kMaxNumbers);
}

// A process opening many participants keeps at most its share: it cannot push out another
// process's kept paths, however many identities it uses.
TEST(RecentPaths, ManyParticipantsOfOneProcessKeepOnlyItsShare) {
  RecentPaths r;
  r.remember("guid:victim", "proc:victim", "mine", "kinematic_car", solution(3, 0));
  for (std::size_t i = 0; i < 3 * RecentPaths::kMaxPaths; ++i) r.remember(id("guid:f", i), "proc:flood", "q", "kinematic_car", solution(3, 0));
  EXPECT_EQ(r.paths(), RecentPaths::kPerAccount + 1);
  EXPECT_TRUE(r.find("guid:victim", "mine", "kinematic_car").has_value());
  EXPECT_TRUE(r.find(id("guid:f", 3 * RecentPaths::kMaxPaths - 1), "q", "kinematic_car").has_value()) << "the newest kept";
  EXPECT_FALSE(r.find("guid:f0", "q", "kinematic_car").has_value()) << "the oldest gone";
  // Its numbers are bounded per process too.
  r.remember("guid:big", "proc:flood", "huge", "kinematic_car", solution(RecentPaths::kMaxNumbersPerAccount / 4, 0));
  EXPECT_TRUE(r.find("guid:big", "huge", "kinematic_car").has_value());
  EXPECT_TRUE(r.find("guid:victim", "mine", "kinematic_car").has_value());
}

ReplyRoute route(const std::string& identity, const std::string& account, const std::string& request_id) {
  ReplyRoute r;
  r.identity = identity;
  r.account = account;
  r.request_id = request_id;
  r.requester = identity;
  return r;
}

Watch watch(const std::string& identity, const std::string& account, const std::string& request_id, const std::string& map = "m") {
  Watch w;
  w.route = route(identity, account, request_id);
  w.map_id = map;
  return w;
}

TEST(PathWatches, AreBoundedPerAccountAndInAllAndAReplacementTakesTheWatchOver) {
  RecentPaths paths;
  PathWatches w(paths, 3, 2);
  EXPECT_EQ(w.add(watch("guid:a1", "process:a", "r1")), "");
  EXPECT_EQ(w.add(watch("guid:a2", "process:a", "r2")), "") << "another participant of the same process";
  const std::string refused = w.add(watch("guid:a1", "process:a", "r3"));
  EXPECT_NE(refused.find("limits.max_watches_per_client = 2"), std::string::npos) << refused;
  EXPECT_EQ(w.add(watch("guid:a1", "process:a", "r3"), "r1"), "") << "replacing r1 frees its watch";
  EXPECT_FALSE(w.watched("guid:a1", "r1"));
  EXPECT_TRUE(w.watched("guid:a1", "r3"));
  EXPECT_EQ(w.add(watch("guid:b", "process:b", "x")), "");
  const std::string full = w.add(watch("guid:c", "process:c", "y"));
  EXPECT_NE(full.find("limits.max_watches = 3"), std::string::npos) << full;
  EXPECT_EQ(w.size(), 3u);
  EXPECT_EQ(paths.pins(), 3u);
  EXPECT_EQ(w.on_map("m").size(), 3u);
  EXPECT_TRUE(w.on_map("other").empty());
  EXPECT_FALSE(w.remove("guid:b", "r3")) << "only the request's own identity ends its watch";
  EXPECT_TRUE(w.remove("guid:a1", "r3"));
  EXPECT_EQ(w.remove_participant(wire::GuidPrefix{}), 2u) << "the routes above all name the zero participant";
  EXPECT_EQ(w.size(), 0u);
  EXPECT_EQ(paths.pins(), 0u);
}

TEST(PathWatches, AWatchedPathIsNotPushedOutOfRecentPaths) {
  RecentPaths paths;
  PathWatches w(paths, 8, 8);
  ASSERT_EQ(w.add(watch("guid:a", "process:a", "watched")), "");
  PlanSolutionEvent s = solution(5, 0);
  s.pieces.push_back({});
  paths.remember("guid:a", "process:a", "watched", "kinematic_car", s, 4);
  // The identity's next requests would push its oldest out (2 per identity): not the watched one.
  for (int i = 0; i < 5; ++i) paths.remember("guid:a", "process:a", id("r", static_cast<std::size_t>(i)), "kinematic_car", solution(3, i));
  const auto kept = paths.solution("guid:a", "watched");
  ASSERT_TRUE(kept.has_value());
  EXPECT_EQ(kept->sequence, 4u);
  EXPECT_EQ(kept->path.size(), 5u);
  EXPECT_EQ(kept->pieces.size(), 1u);
  EXPECT_TRUE(paths.find("guid:a", "r4", "kinematic_car").has_value());
  EXPECT_FALSE(paths.find("guid:a", "r2", "kinematic_car").has_value());
  // Unwatched, it goes like any other.
  w.remove("guid:a", "watched");
  paths.remember("guid:a", "process:a", "r5", "kinematic_car", solution(3, 5));
  EXPECT_FALSE(paths.solution("guid:a", "watched").has_value());
}

}  // namespace
}  // namespace bigha::service
