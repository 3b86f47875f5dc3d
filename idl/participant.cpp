#include "bigha/wire/participant.hpp"

#include "bigha/wire/client_filter.hpp"

#include <charconv>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;

void ParticipantDeleter::operator()(dds::DomainParticipant* participant) const {
  if (participant == nullptr) return;
  participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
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

  // Discovery on a single machine is cheap: announce every second (default 3 s) so that a peer whose
  // first announcements were missed is found quickly, and drop dead peers after 10 s (default 20 s).
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(10, 0);
  discovery.initial_announcements.count = 10;
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 50000000);

  dds::DomainParticipant* participant = factory->create_participant(config.domain_id, qos);
  if (participant == nullptr) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(config.domain_id) +
                             " (is /dev/shm full or are stale segments left? try `fastdds shm clean`)");
  }
  ParticipantPtr owned(participant);
  register_client_filter(participant);
  return owned;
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
