#include "bigha/wire/identity.hpp"

namespace bigha::wire {

GuidPrefix participant_of(const eprosima::fastrtps::rtps::InstanceHandle_t& endpoint) {
  return eprosima::fastrtps::rtps::iHandle2GUID(endpoint).guidPrefix;
}

GuidPrefix participant_of(const eprosima::fastrtps::rtps::GUID_t& endpoint) { return endpoint.guidPrefix; }

std::string participant_identity(const GuidPrefix& prefix) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "guid:";
  for (auto byte : prefix.value) {
    out += kHex[(byte >> 4) & 15];
    out += kHex[byte & 15];
  }
  return out;
}

std::string subject_identity(std::string_view subject) { return "subject:" + std::string(subject); }

}  // namespace bigha::wire
