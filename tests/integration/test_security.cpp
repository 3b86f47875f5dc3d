// DDS Security secure mode (issue 7). The CTest fixture makes the test PKI (scripts/make_security_ca.sh)
// in $BIGHA_TEST_SECURITY_DIR: a daemon, a planner and a mapper under one identity CA, and a rogue
// with a complete PKI of its own. A secure daemon serves the planner and the mapper as far as their
// permissions go, and never matches a participant without security or one of another CA: their
// requests and maps never reach it, and they do not even discover its endpoints.
// Domains: 107 (valid participants, bad files), 108 (a participant without security), 109 (the rogue).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/participant.hpp"
#include "bigha/wire/topics.hpp"
#include "daemon_process.hpp"

using namespace bigha;
using namespace bigha::itest;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

namespace dds = eprosima::fastdds::dds;

constexpr int kSecureDomain = 107;
constexpr int kPlainDomain = 108;
constexpr int kRogueDomain = 109;

std::string role_dir(const std::string& role) {
  const char* root = std::getenv("BIGHA_TEST_SECURITY_DIR");
  if (root == nullptr || *root == '\0') {
    std::fprintf(stderr, "test_security needs BIGHA_TEST_SECURITY_DIR (the CTest fixture makes it)\n");
    std::abort();
  }
  return std::string(root) + "/" + role;
}

std::string subject(const std::string& role) { return "CN=" + role + ",O=bigha test"; }

// A secure bighad on `domain` with the daemon's certificate.
std::vector<std::string> secure_args(int domain) {
  return {"--domain-id", std::to_string(domain), "--security", role_dir("daemon")};
}

// A client on `domain`; `role` empty: without security.
ClientOptions options(int domain, const std::string& role, double discovery_timeout_s) {
  ClientOptions o = test_client_options();
  o.domain_id = domain;
  o.security_dir = role.empty() ? "" : role_dir(role);
  o.discovery_timeout_s = discovery_timeout_s;
  return o;
}

GridMap open_map() {
  GridMap m;
  m.width = m.height = 64;
  m.resolution_m = 0.1;
  m.traversability.assign(64 * 64, 255);
  return m;
}

PlanRequest quick_city_request() {
  PlanRequest r = city_request();
  r.options.max_expansions_per_direction = 20000;
  return r;
}

// What the daemon reports, as a secure observer sees it (three status periods old at most).
DaemonInfo status_of(const Client& observer, const std::string& name) {
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));  // a status published after the last event
  for (const auto& d : observer.daemons(5)) {
    if (d.name == name) return d;
  }
  ADD_FAILURE() << "the observer lost daemon " << name;
  return {};
}

bool lists_map(const DaemonInfo& d, const std::string& map_id) {
  for (const auto& m : d.maps) {
    if (m.id == map_id) return true;
  }
  return false;
}

// A participant that writes plan requests straight to bigha/plan_request, past the Client (which
// sends nothing before it sees a daemon): without security, or with another folder's certificate.
class RequestInjector {
 public:
  RequestInjector(int domain, const std::string& security_dir) {
    wire::ParticipantConfig pc;
    pc.domain_id = domain;
    pc.name = "bigha-test/injector";
    pc.security_dir = security_dir;
    participant_ = wire::create_participant(pc);
    dds::TypeSupport type(new wire::PlanRequestPubSubType());
    type.register_type(participant_.get());
    dds::Topic* topic = participant_->create_topic(wire::kPlanRequestTopic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
    // Secure mode: the partition of its certificate's subject, as a client's (topics.hpp).
    pub_qos.partition().push_back(security_dir.empty() ? wire::pool_partition(wire::kDefaultPool).c_str()
                                                       : wire::identity_partition(wire::kDefaultPool, wire::security_subject(security_dir)).c_str());
    dds::Publisher* publisher = wire::create_publisher(participant_, pub_qos);
    writer_ = publisher->create_datawriter(topic, wire::writer_qos(wire::TopicKind::kPlanRequest));
    if (writer_ == nullptr) throw std::runtime_error("the injector cannot write plan requests");
  }
  // Sends a request (any request counts in the daemon's requests_total, even a rejected one) every
  // 100 ms for `duration`, so that a daemon that could match this writer would get several.
  void send_for(const std::string& daemon, std::chrono::milliseconds duration) {
    const auto until = Clock::now() + duration;
    for (int i = 0; Clock::now() < until; ++i) {
      wire::PlanRequest r;
      r.request_id("injected-" + std::to_string(i));
      r.target_daemon(daemon);
      r.model("point2d");
      r.map_id("city");
      writer_->write(&r);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

 private:
  wire::ParticipantPtr participant_;
  dds::DataWriter* writer_ = nullptr;
};

// The bigha endpoints a participant without security discovers.
class DiscoveryWatcher : public dds::DomainParticipantListener {
 public:
  explicit DiscoveryWatcher(int domain) {
    wire::ParticipantConfig pc;
    pc.domain_id = domain;
    pc.name = "bigha-test/eavesdropper";
    participant_ = wire::create_participant(pc);
    participant_->set_listener(this);
  }
  ~DiscoveryWatcher() override {
    participant_->set_listener(nullptr);
    participant_.reset();
  }
  void on_subscriber_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    add(info.info.topicName().to_string());
  }
  void on_publisher_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    add(info.info.topicName().to_string());
  }
  std::set<std::string> topics() const {
    std::lock_guard lock(mutex_);
    return topics_;
  }

 private:
  void add(const std::string& topic) {
    std::lock_guard lock(mutex_);
    topics_.insert(topic);
  }
  wire::ParticipantPtr participant_;
  mutable std::mutex mutex_;
  std::set<std::string> topics_;
};

// A scratch copy of a role's folder, to break one file.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& role) {
    char tmpl[] = "/tmp/bigha_security_XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
    for (const auto& entry : fs::directory_iterator(role_dir(role))) fs::copy(entry.path(), path_ / entry.path().filename());
  }
  ~ScratchDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) out.push_back(line);
  }
  return out;
}

}  // namespace

TEST(Security, PlannerPlansAndMapperPublishesUnderTheirPermissions) {
  DaemonProcess daemon(test_config("secure", 2, 4), secure_args(kSecureDomain));
  Client planner(options(kSecureDomain, "planner", 20));
  EXPECT_EQ(planner.security_subject(), subject("planner"));
  ASSERT_TRUE(wait_for_daemon(planner, "secure", 30)) << "the secure planner never saw the secure daemon";

  const PlanHandle handle = planner.plan(quick_city_request());
  const PlanOutcome& outcome = handle.wait();
  ASSERT_EQ(outcome.final_status.status, RequestStatus::kSucceeded) << outcome.final_status.message;
  ASSERT_GE(outcome.statuses.size(), 3u);
  EXPECT_EQ(outcome.statuses[0], RequestStatus::kAccepted);
  EXPECT_GE(outcome.solutions.size(), 1u);
  EXPECT_EQ(outcome.solutions.size() + outcome.final_status.solutions_dropped, outcome.final_status.solutions);

  Client mapper(options(kSecureDomain, "mapper", 20));
  const uint64_t version = mapper.publish_map("mapped", open_map(), 0, /*wait_for_ack=*/true);
  EXPECT_TRUE(mapper.wait_for_map_version("mapped", version, 10)) << "the daemon never reported the mapper's map";
  EXPECT_TRUE(planner.wait_for_map_version("mapped", version, 10));

  // The injector reaches a secure daemon when it has a valid certificate with the rights to: the
  // negative tests below use the same injector without one.
  RequestInjector injector(kSecureDomain, role_dir("planner"));
  const uint64_t before = status_of(planner, "secure").requests_total;
  injector.send_for("secure", std::chrono::milliseconds(1000));
  EXPECT_GT(status_of(planner, "secure").requests_total, before);

  const auto started = lines_with(daemon.log(), "secure mode");
  ASSERT_EQ(started.size(), 1u) << daemon.log();
  EXPECT_NE(started[0].find(subject("daemon")), std::string::npos) << started[0];
  EXPECT_EQ(daemon.terminate(), 0);
}

TEST(Security, TrafficIsEncryptedAndEndpointsAreHiddenFromPlainParticipants) {
  // What Fast DDS enforces: the signed governance (its text is readable inside the S/MIME document).
  std::ifstream in(role_dir("daemon") + "/governance.p7s");
  const std::string governance((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* kind : {"discovery", "liveliness", "rtps"}) {
    EXPECT_NE(governance.find(std::string("<") + kind + "_protection_kind>ENCRYPT<"), std::string::npos) << kind;
  }
  for (const char* topic : {wire::kPlanRequestTopic, wire::kPlanCancelTopic, wire::kMapUpdateTopic, wire::kPlanSolutionTopic,
                            wire::kPlanStatusTopic, wire::kDaemonStatusTopic, wire::kPathValidityTopic}) {
    EXPECT_NE(governance.find(std::string("<topic_expression>") + topic + "<"), std::string::npos) << topic;
  }
  EXPECT_EQ(lines_with(governance, "<data_protection_kind>ENCRYPT<").size(), 7u);
  EXPECT_EQ(lines_with(governance, "<metadata_protection_kind>ENCRYPT<").size(), 7u);
  EXPECT_TRUE(lines_with(governance, "<allow_unauthenticated_participants>true").empty());

  // An eavesdropper without security on the domain of a secure daemon and client at work.
  DaemonProcess daemon(test_config("secure-hidden", 1, 2), secure_args(kSecureDomain));
  DiscoveryWatcher eavesdropper(kSecureDomain);
  Client planner(options(kSecureDomain, "planner", 20));
  ASSERT_TRUE(wait_for_daemon(planner, "secure-hidden", 30));
  EXPECT_EQ(planner.plan(quick_city_request()).wait().final_status.status, RequestStatus::kSucceeded);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(eavesdropper.topics().empty()) << "a plain participant discovered " << joined(eavesdropper.topics());

  // It does discover a client without security on the same domain: the watcher works.
  Client plain(options(kSecureDomain, "", 1));
  const auto until = Clock::now() + std::chrono::seconds(5);
  while (!eavesdropper.topics().count(wire::kDaemonStatusTopic) && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(eavesdropper.topics().count(wire::kDaemonStatusTopic), 1u);
}

// The participant without security and the rogue must both stay strangers to the secure daemon.
void expect_never_matched(int domain, const std::string& daemon_name, const std::string& role) {
  SCOPED_TRACE(role.empty() ? "a participant without security" : "the " + role);
  DaemonProcess daemon(test_config(daemon_name, 1, 2), secure_args(domain));
  Client observer(options(domain, "planner", 20));
  ASSERT_TRUE(wait_for_daemon(observer, daemon_name, 30));

  Client stranger(options(domain, role, 2));
  try {
    stranger.plan(quick_city_request());
    ADD_FAILURE() << "plan() through a daemon it must not match did not throw";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("no bighad answered"), std::string::npos) << e.what();
  }
  EXPECT_THROW(stranger.publish_map("intruder", open_map(), 1, /*wait_for_ack=*/true), ClientError);
  EXPECT_TRUE(stranger.daemons(0.5).empty());
  // Written without waiting: a matched daemon would get it (transient local) while `stranger` lives.
  stranger.publish_map("intruder", open_map(), 1, /*wait_for_ack=*/false);
  RequestInjector injector(domain, role.empty() ? "" : role_dir(role));
  injector.send_for(daemon_name, std::chrono::milliseconds(1500));

  const DaemonInfo seen = status_of(observer, daemon_name);
  EXPECT_EQ(seen.requests_total, 0u) << "a request of a stranger reached the daemon";
  EXPECT_FALSE(lists_map(seen, "intruder")) << "a map of a stranger reached the daemon";
  EXPECT_TRUE(lists_map(seen, "city"));
  EXPECT_EQ(daemon.terminate(), 0);
}

TEST(Security, ParticipantWithoutSecurityIsNotMatched) { expect_never_matched(kPlainDomain, "secure-vs-plain", ""); }

TEST(Security, ParticipantOfAnotherCaIsNotMatched) {
  // The rogue's own folder is consistent: it starts, with every endpoint its own permissions grant.
  EXPECT_EQ(Client(options(kRogueDomain, "rogue", 1)).security_subject(), subject("rogue"));
  expect_never_matched(kRogueDomain, "secure-vs-rogue", "rogue");
}

TEST(Security, PermissionsDecideWhoPublishesMapsAndWhoPlans) {
  DaemonProcess daemon(test_config("secure-perms", 1, 2), secure_args(kSecureDomain));
  Client planner(options(kSecureDomain, "planner", 20));
  ASSERT_TRUE(wait_for_daemon(planner, "secure-perms", 30));

  const std::string map_denied = "this participant is not permitted to publish bigha/map_update";
  try {
    planner.publish_map("planner-map", open_map(), 1, /*wait_for_ack=*/false);
    ADD_FAILURE() << "the planner published a map";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find(map_denied), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(subject("planner")), std::string::npos) << e.what();
  }
  try {
    planner.publish_patch("planner-map", 0, 0, open_map());
    ADD_FAILURE() << "the planner published a patch";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find(map_denied), std::string::npos) << e.what();
  }

  Client mapper(options(kSecureDomain, "mapper", 20));
  try {
    mapper.plan(quick_city_request());
    ADD_FAILURE() << "the mapper sent a plan request";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("not permitted to publish bigha/plan_request"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mapper.cancel("anything"), ClientError);

  // The refusals broke nothing: the planner still plans.
  EXPECT_EQ(planner.plan(quick_city_request()).wait().final_status.status, RequestStatus::kSucceeded);
  const DaemonInfo seen = status_of(planner, "secure-perms");
  EXPECT_FALSE(lists_map(seen, "planner-map"));
  EXPECT_EQ(seen.requests_total, 1u) << "only the planner's request may have reached the daemon";
  EXPECT_EQ(daemon.terminate(), 0);
}

TEST(Security, BadFilesStopTheDaemonWithOneClearLine) {
  ScratchDir missing("daemon");
  fs::remove(missing.path() / "permissions.p7s");
  ScratchDir foreign("daemon");
  fs::copy_file(role_dir("rogue") + "/identity_ca.pem", foreign.path() / "identity_ca.pem", fs::copy_options::overwrite_existing);
  ScratchDir mismatched("daemon");
  fs::copy_file(role_dir("planner") + "/key.pem", mismatched.path() / "key.pem", fs::copy_options::overwrite_existing);

  const std::pair<const ScratchDir*, std::string> cases[] = {
      {&missing, "permissions.p7s is missing"},
      {&foreign, "is not valid under the identity CA"},
      {&mismatched, "key.pem is not the private key of"},
  };
  for (const auto& [dir, expected] : cases) {
    SCOPED_TRACE(expected);
    DaemonProcess daemon(test_config("secure-bad", 1, 2),
                         {"--domain-id", std::to_string(kSecureDomain), "--security", dir->path().string()});
    EXPECT_EQ(daemon.wait_exit(std::chrono::seconds(10)), 1);
    const std::string log = daemon.log();
    const auto critical = lines_with(log, "critical");
    ASSERT_EQ(critical.size(), 1u) << log;
    EXPECT_NE(critical[0].find(expected), std::string::npos) << critical[0];
    EXPECT_NE(critical[0].find("--security"), std::string::npos) << critical[0];
    EXPECT_TRUE(lines_with(log, "Error]").empty()) << "Fast DDS reported it too:\n" << log;
  }
  try {
    ClientOptions o = options(kSecureDomain, "", 1);
    o.security_dir = foreign.path().string();
    Client refused(o);
    ADD_FAILURE() << "a client started with a certificate its identity CA did not sign";
  } catch (const ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("unable to get local issuer certificate"), std::string::npos) << e.what();
  }
}
