// Secure mode (DDS Security) with valid certificates: two planners and two mappers of the same CA.
// Requests, cancels, maps and answers travel in the partition of the sender's certificate subject,
// which only that subject's signed grant may use: the daemon knows the sender by its subject, a
// planner cannot even make a reader of another planner's answers, its cancels of the other's
// requests are refused, and a mapper cannot take over another mapper's map.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "bigha/wire/identity.hpp"
#include "bigha/wire/topics.hpp"
#include "hostile_peer.hpp"
#include "security_support.hpp"

using namespace bigha;
using namespace bigha::security_test;

namespace {

std::string role_dir(const std::string& role) {
  const char* root = std::getenv("BIGHA_TEST_SECURITY_DIR");
  if (root == nullptr || *root == '\0') std::abort();
  return std::string(root) + "/" + role;
}
std::string subject(const std::string& role) { return "CN=" + role + ",O=bigha test"; }
ClientOptions as(const std::string& role) {
  ClientOptions o = itest::test_client_options();
  o.security_dir = role_dir(role);
  o.discovery_timeout_s = 20;
  return o;
}
GridMap open_map() {
  GridMap m;
  m.width = m.height = 40;
  m.resolution_m = 0.1;
  m.traversability.assign(1600, 255);
  return m;
}

}  // namespace

TEST(SecureIsolation, IdentitiesAreCertificateSubjectsAndStayApart) {
  itest::DaemonProcess daemon(daemon_config("secure-iso"), {"--security", role_dir("daemon")});
  Client planner(as("planner"));
  ASSERT_TRUE(itest::wait_for_daemon(planner, "secure-iso", 30));
  EXPECT_EQ(planner.identity(), "subject:" + subject("planner"));

  // planner2's answers reader in its own partition: it never sees planner's answers.
  const std::string own = wire::identity_partition(wire::kDefaultPool, subject("planner2"));
  HostilePeer snoop(itest::test_domain_id(), "planner2", own, role_dir("planner2"));
  std::atomic<int> answers{0};
  snoop.read(wire::kPlanStatusTopic, [&](const std::vector<uint8_t>&, const HostilePeer::Info&) { ++answers; });
  snoop.read(wire::kPlanSolutionTopic, [&](const std::vector<uint8_t>&, const HostilePeer::Info&) { ++answers; });
  // ... and it may not make one in planner's partition at all.
  const std::string theirs = wire::identity_partition(wire::kDefaultPool, subject("planner"));
  HostilePeer intruder(itest::test_domain_id(), "planner2-in-planner", theirs, role_dir("planner2"));
  EXPECT_THROW(intruder.read(wire::kPlanStatusTopic, [](const std::vector<uint8_t>&, const HostilePeer::Info&) {}),
               std::runtime_error);

  PlanRequest slow = quick_request();
  slow.options.max_expansions_per_direction = 60000;
  std::atomic<bool> executing{false};
  PlanHandle handle = planner.plan(slow, {}, [&](const StatusUpdate& u) { executing = executing || u.status == RequestStatus::kExecuting; });
  for (int i = 0; i < 500 && !executing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // Even knowing the id, planner2 cannot cancel planner's request.
  ASSERT_TRUE(snoop.wait_matched(wire::kPlanCancelTopic, 1, std::chrono::seconds(10)));
  CdrBuilder cancel;
  cancel.string(handle.request_id());
  snoop.send(wire::kPlanCancelTopic, cancel.bytes());
  expect_served_once(handle.wait());
  EXPECT_EQ(answers, 0) << "planner2 received answers meant for planner";

  // Maps: the second mapper cannot take over the first one's.
  Client mapper(as("mapper"));
  ASSERT_TRUE(mapper.wait_for_map_version("survey", mapper.publish_map("survey", open_map()), 20));
  Client mapper2(as("mapper2"));
  ASSERT_TRUE(itest::wait_for_daemon(mapper2, "secure-iso", 30));
  try {
    mapper2.publish_map("survey", open_map());
    ADD_FAILURE() << "mapper2 published over mapper's map";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to subject:" + subject("mapper")), std::string::npos) << e.what();
  }
  HostilePeer raw_mapper2(itest::test_domain_id(), "mapper2-raw", wire::identity_partition(wire::kDefaultPool, subject("mapper2")),
                          role_dir("mapper2"));
  ASSERT_TRUE(raw_mapper2.wait_matched(wire::kMapUpdateTopic, 1, std::chrono::seconds(10)));
  RawMap take;
  take.map_id = "survey";
  take.version = 2;
  raw_mapper2.send(wire::kMapUpdateTopic, take.encode());

  const DaemonInfo seen = fresh_status(planner, "secure-iso");
  EXPECT_TRUE(lists_refusal(seen, "cancel of request '" + handle.request_id() + "' refused: it is another identity's",
                            "subject:" + subject("planner2")));
  EXPECT_TRUE(lists_map_rejection(seen, "survey", "belongs to subject:" + subject("mapper"), "subject:" + subject("mapper2")));
  EXPECT_NE(daemon.log().find("(subject:" + subject("planner") + ", map 'city'"), std::string::npos)
      << "the daemon knows the planner by its certificate subject";
  EXPECT_EQ(daemon.terminate(), 0);
}
