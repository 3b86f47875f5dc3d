#include "bigha/wire/identity.hpp"

namespace bigha::wire {

GuidPrefix participant_of(const eprosima::fastrtps::rtps::InstanceHandle_t& endpoint) {
  return eprosima::fastrtps::rtps::iHandle2GUID(endpoint).guidPrefix;
}

GuidPrefix participant_of(const eprosima::fastrtps::rtps::GUID_t& endpoint) { return endpoint.guidPrefix; }

namespace {

std::string hex_of(std::string out, const GuidPrefix& prefix, std::size_t bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < bytes; ++i) {
    out += kHex[(prefix.value[i] >> 4) & 15];
    out += kHex[prefix.value[i] & 15];
  }
  return out;
}

}  // namespace

std::string participant_identity(const GuidPrefix& prefix) { return hex_of("guid:", prefix, prefix.size); }

std::string process_account(const GuidPrefix& prefix) {
  const uint8_t v0 = prefix.value[0], v1 = prefix.value[1];
  std::size_t bytes = prefix.size;
  if (v0 == 0x01 && v1 == 0x0f) bytes = 8;       // eProsima Fast DDS
  else if (v0 == 0x01 && v1 == 0x10) bytes = 4;  // Eclipse Cyclone DDS
  return hex_of("process:", prefix, bytes);
}

std::string subject_identity(std::string_view subject) { return "subject:" + std::string(subject); }

}  // namespace bigha::wire
