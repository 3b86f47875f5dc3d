#pragma once
// THE one factory of DDS participants in bigha. Every participant uses loopback-only transports:
// no builtin transports (they multicast discovery on every interface), shared memory with a segment
// big enough for a 1000 x 1000 two-layer map, and UDPv4 restricted to 127.0.0.1. With a security
// directory it is a DDS Security participant (secure mode): authenticated, access-controlled, encrypted.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
class Publisher;
class PublisherQos;
}

namespace bigha::wire {

struct ParticipantConfig {
  int domain_id = 0;            // 0..232
  std::string name = "bigha";   // shown by discovery tools
  // A 1000 x 1000 map with traversability (1 B) and elevation (4 B) is a 5 MB sample; the segment
  // must hold at least 4 of the largest samples for shared memory to stay fast.
  uint32_t shm_segment_bytes = 32u * 1024u * 1024u;
  uint32_t udp_buffer_bytes = 4u * 1024u * 1024u;
  // The only interface UDP may use. Loopback unless a deployment (docker/README.md) names another.
  std::string udp_interface = "127.0.0.1";
  // Secure mode (DDS Security) when not empty: a folder with identity_ca.pem, permissions_ca.pem,
  // governance.p7s, permissions.p7s, cert.pem and key.pem (scripts/make_security_ca.sh makes a test
  // set). Relative paths are taken from the working directory. Only participants authenticated by the
  // same identity CA and allowed by the signed permissions then match; every message is encrypted.
  std::string security_dir;
  // How long peers keep this participant after its last announcement (it announces every
  // lease_s / 8, at least every second): a crashed process is dropped by its peers this long after
  // it died, and its requests end (docs/WIRE.md, "Dead clients"). Peers on a loaded host must hear
  // an announcement within the lease, or they drop a live participant.
  double lease_s = 10.0;
  // Called for discovery events (participants, readers, writers) from the first one on.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
};

// Checks a lease in seconds (finite, 1..3600); throws std::invalid_argument naming `what`.
void check_lease_s(double lease_s, const std::string& what);

// The files a security directory must hold, in the order they are checked.
inline constexpr const char* kSecurityFiles[] = {"identity_ca.pem", "permissions_ca.pem", "governance.p7s",
                                                 "permissions.p7s", "cert.pem", "key.pem"};

// Deletes the participant and everything it created; the publishers made with create_publisher()
// first, through delete_publisher().
class ParticipantDeleter {
 public:
  void operator()(eprosima::fastdds::dds::DomainParticipant* participant) const;
  // The publishers create_publisher() made and delete_publisher() has not deleted yet.
  void track(eprosima::fastdds::dds::Publisher* publisher) const;
  void untrack(eprosima::fastdds::dds::Publisher* publisher) const;

 private:
  struct Publishers {
    std::mutex mutex;
    std::vector<eprosima::fastdds::dds::Publisher*> list;
  };
  std::shared_ptr<Publishers> publishers_ = std::make_shared<Publishers>();
};
using ParticipantPtr = std::unique_ptr<eprosima::fastdds::dds::DomainParticipant, ParticipantDeleter>;

// Every publisher of bigha is made and deleted through these two. delete_publisher() empties each
// writer's history (DataWriter::clear_history) before deleting the writer: Fast DDS 2.9.1's
// ~StatefulWriter releases the samples still in the history one by one while the writer's periodic
// heartbeat can still fire, and a heartbeat that meets a released sample (its sequence number reset)
// loops forever in StatefulWriter::add_gaps_for_holes_in_history_ holding the writer's lock, so the
// deleting thread, and the process, hang (seen in the id-flood test: a hostile peer leaving with
// unacknowledged samples). With an empty history the heartbeat has no sample to meet.
eprosima::fastdds::dds::Publisher* create_publisher(const ParticipantPtr& participant,
                                                   const eprosima::fastdds::dds::PublisherQos& qos);
void delete_publisher(const ParticipantPtr& participant, eprosima::fastdds::dds::Publisher* publisher);

// Throws std::runtime_error with a message naming the domain id when Fast DDS refuses. In secure mode
// it first checks that the six files are readable (the message names the first that is not), and when
// Fast DDS refuses the identity or the permissions, the message carries its reasons (a certificate not
// signed by the identity CA, expired, a bad signature on the governance or permissions, no grant...).
ParticipantPtr create_participant(const ParticipantConfig& config);

// The subject of the certificate (cert.pem) of a security directory in RFC 2253 form, as the
// permissions' grants name it (e.g. "CN=daemon,O=bigha test"). Throws std::runtime_error.
std::string security_subject(const std::string& security_dir);

// The domain id from the environment variable BIGHA_DOMAIN_ID, else `fallback`. Throws
// std::invalid_argument when the variable is set but not an integer in 0..232.
int domain_id_from_env(int fallback = 0);
// Parses a --domain-id value; throws std::invalid_argument naming the value when not in 0..232.
int parse_domain_id(const std::string& text);

}  // namespace bigha::wire
