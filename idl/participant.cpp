#include "bigha/wire/participant.hpp"

#include "bigha/wire/client_filter.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/core/policy/ParameterTypes.hpp>
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <pwd.h>
#include <unistd.h>

#include "security_files.hpp"

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;
namespace fs = std::filesystem;

namespace {

// Fast DDS 2.9.1 (Debian's, built with FASTDDS_STATISTICS) fills a participant QoS's empty
// "fastdds.physical_data.user" property while it enables the participant, with
// eprosima::SystemInfo::get_username(), which calls getpwuid(): libc's static buffer, not
// thread-safe. Two threads creating participants at once (a test's clients, an application with
// several Clients) race inside the library (ThreadSanitizer saw it in bigha-soak). We fill the
// property first, with the re-entrant getpwuid_r, so that the library never calls getpwuid, and
// create participants one at a time (creation is rare; it also keeps the factory's own lazy set-up
// single-threaded).
std::mutex& creation_mutex() {
  static std::mutex m;
  return m;
}

void fill_physical_user(dds::DomainParticipantQos& qos) {
  std::string* user = eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(
      qos.properties(), dds::parameter_policy_physical_data_user);
  if (user == nullptr || !user->empty()) return;  // a build without statistics has no such property
  struct passwd pwd {};
  struct passwd* found = nullptr;
  std::vector<char> buffer(16384);
  if (getpwuid_r(geteuid(), &pwd, buffer.data(), buffer.size(), &found) == 0 && found != nullptr &&
      found->pw_name != nullptr && found->pw_name[0] != '\0') {
    *user = found->pw_name;
  } else {
    *user = "uid " + std::to_string(geteuid());
  }
}

// What checked_security_dir() does not check (a subject without a grant, a grant that expired, a
// malformed governance), Fast DDS reports only in its log. A consumer registered once, next to
// whatever consumers the application has, keeps the errors logged while secure participants are
// being created so that the exception can carry them.
class SecurityErrorCapture {
 public:
  static SecurityErrorCapture& instance() {
    static SecurityErrorCapture* capture = [] {
      auto* c = new SecurityErrorCapture();  // lives as long as the process: the Log may call it at exit
      dds::Log::RegisterConsumer(std::make_unique<Forwarder>(c));
      return c;
    }();
    return *capture;
  }
  void arm() {
    std::lock_guard lock(mutex_);
    if (armed_++ == 0) errors_.clear();
  }
  // Disarms and returns the errors logged since arm() (of every secure creation running meanwhile).
  std::vector<std::string> disarm(bool flush) {
    if (flush) dds::Log::Flush();  // the Log hands entries to consumers on its own thread
    std::lock_guard lock(mutex_);
    --armed_;
    return errors_;
  }

 private:
  struct Forwarder : dds::LogConsumer {
    explicit Forwarder(SecurityErrorCapture* c) : capture(c) {}
    void Consume(const dds::Log::Entry& entry) override { capture->consume(entry); }
    SecurityErrorCapture* capture;
  };
  void consume(const dds::Log::Entry& entry) {
    // Fast DDS 2.9 logs some security errors with an empty message; the creation failure itself is no news.
    if (entry.kind != dds::Log::Kind::Error || entry.message.empty() ||
        entry.message.find("Cannot create participant due to initialization error") != std::string::npos ||
        entry.message.find("Problem creating RTPSParticipant") != std::string::npos) {
      return;
    }
    std::lock_guard lock(mutex_);
    if (armed_ > 0 && errors_.size() < 16) errors_.push_back(entry.message);
  }
  std::mutex mutex_;
  int armed_ = 0;
  std::vector<std::string> errors_;
};

std::string file_uri(const fs::path& dir, const char* file) { return "file://" + (dir / file).string(); }

void add_security_properties(dds::DomainParticipantQos& qos, const fs::path& dir) {
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(dir, "identity_ca.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(dir, "cert.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file_uri(dir, "key.pem"));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(dir, "permissions_ca.pem"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file_uri(dir, "governance.p7s"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file_uri(dir, "permissions.p7s"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

namespace {
void empty_and_delete(dds::DomainParticipant* participant, dds::Publisher* publisher) {
  std::vector<dds::DataWriter*> writers;
  publisher->get_datawriters(writers);
  for (dds::DataWriter* w : writers) {
    size_t removed = 0;
    w->clear_history(&removed);
    publisher->delete_datawriter(w);
  }
  participant->delete_publisher(publisher);
}
}  // namespace

void ParticipantDeleter::track(dds::Publisher* publisher) const {
  std::lock_guard lock(publishers_->mutex);
  publishers_->list.push_back(publisher);
}

void ParticipantDeleter::untrack(dds::Publisher* publisher) const {
  std::lock_guard lock(publishers_->mutex);
  auto& l = publishers_->list;
  l.erase(std::remove(l.begin(), l.end(), publisher), l.end());
}

void ParticipantDeleter::operator()(dds::DomainParticipant* participant) const {
  if (participant == nullptr) return;
  std::vector<dds::Publisher*> publishers;
  {
    std::lock_guard lock(publishers_->mutex);
    publishers.swap(publishers_->list);
  }
  for (dds::Publisher* p : publishers) empty_and_delete(participant, p);
  participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

dds::Publisher* create_publisher(const ParticipantPtr& participant, const dds::PublisherQos& qos) {
  dds::Publisher* publisher = participant->create_publisher(qos);
  if (publisher != nullptr) participant.get_deleter().track(publisher);
  return publisher;
}

void delete_publisher(const ParticipantPtr& participant, dds::Publisher* publisher) {
  if (!participant || publisher == nullptr) return;
  participant.get_deleter().untrack(publisher);
  empty_and_delete(participant.get(), publisher);
}

ParticipantPtr create_participant(const ParticipantConfig& config) {
  if (config.domain_id < 0 || config.domain_id > 232) {
    throw std::runtime_error("DDS domain id " + std::to_string(config.domain_id) + " is outside 0..232");
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // Start from the library's built-in default, never from an XML default profile, so that no file in
  // the working directory can re-enable the builtin transports.
  dds::DomainParticipantQos qos = dds::DomainParticipantQos();
  qos.name(config.name);
  qos.transport().use_builtin_transports = false;

  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(config.shm_segment_bytes);
  qos.transport().user_transports.push_back(shm);

  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {config.udp_interface.empty() ? std::string("127.0.0.1") : config.udp_interface};
  udp->sendBufferSize = config.udp_buffer_bytes;
  udp->receiveBufferSize = config.udp_buffer_bytes;
  qos.transport().user_transports.push_back(udp);
  qos.transport().send_socket_buffer_size = config.udp_buffer_bytes;
  qos.transport().listen_socket_buffer_size = config.udp_buffer_bytes;

  // Discovery on a single machine is cheap: announce often (Fast DDS's default is every 3 s for a
  // 20 s lease) so that a peer whose first announcements were missed is found quickly, and so that
  // the lease survives a few announcements lost on a loaded host.
  check_lease_s(config.lease_s, "the participant lease");
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(std::min(1.0, config.lease_s / 8));
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(config.lease_s);
  discovery.initial_announcements.count = 10;
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 50000000);

  const bool secure = !config.security_dir.empty();
  fs::path security_dir;
  if (secure) {
    security_dir = detail::checked_security_dir(config.security_dir);
    add_security_properties(qos, security_dir);
    SecurityErrorCapture::instance().arm();
  }
  fill_physical_user(qos);
  dds::DomainParticipant* participant = nullptr;
  {
    std::lock_guard creating(creation_mutex());
    participant = factory->create_participant(config.domain_id, qos, config.listener,
                                              config.listener ? dds::StatusMask::none() : dds::StatusMask::all());
  }
  if (secure) {
    const std::vector<std::string> reasons = SecurityErrorCapture::instance().disarm(participant == nullptr);
    if (participant == nullptr) {
      std::string message = "cannot create a secure (DDS Security) participant on domain " + std::to_string(config.domain_id) +
                            " with the files in " + security_dir.string() + ": ";
      for (std::size_t i = 0; i < reasons.size(); ++i) message += (i ? "; " : "") + reasons[i];
      if (reasons.empty()) message += detail::likely_refusal_cause(security_dir);
      throw std::runtime_error(message);
    }
  }
  if (participant == nullptr) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(config.domain_id) +
                             " (is /dev/shm full or are stale segments left? try `fastdds shm clean`)");
  }
  ParticipantPtr owned(participant);
  register_client_filter(participant);
  return owned;
}

void check_lease_s(double lease_s, const std::string& what) {
  // (Duration_t(seconds) splits into seconds and nanoseconds; Fast DDS 2.9 loops for ever on 1e9 ns.)
  if (!std::isfinite(lease_s) || lease_s < 1.0 || lease_s > 3600.0) {
    throw std::invalid_argument(what + " must be 1..3600 seconds, got " + std::to_string(lease_s));
  }
}

int parse_domain_id(const std::string& text) {
  int value = -1;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value < 0 || value > 232) {
    throw std::invalid_argument("domain id '" + text + "' is not an integer in 0..232");
  }
  return value;
}

int domain_id_from_env(int fallback) {
  const char* env = std::getenv("BIGHA_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return fallback;
  try {
    return parse_domain_id(env);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("BIGHA_DOMAIN_ID: ") + e.what());
  }
}

}  // namespace bigha::wire
