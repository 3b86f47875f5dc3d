#include "bigha/wire/client_filter.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

bool second_cdr_string(const unsigned char* data, std::size_t length, std::string_view& out) {
  // Encapsulation header: 2 bytes representation (0x0000 CDR big endian, 0x0001 little endian), 2 options.
  if (data == nullptr || length < 4 || data[0] != 0) return false;
  const bool little = (data[1] & 1) != 0;
  const unsigned char* body = data + 4;
  const std::size_t size = length - 4;
  std::size_t pos = 0;
  auto read_string = [&](std::string_view& s) {
    pos = (pos + 3) & ~std::size_t{3};
    if (pos + 4 > size) return false;
    uint32_t n = 0;
    for (int i = 0; i < 4; ++i) {
      const uint32_t byte = body[pos + static_cast<std::size_t>(i)];
      n |= little ? byte << (8 * i) : byte << (8 * (3 - i));
    }
    pos += 4;
    if (n == 0 || n > size - pos) return false;  // n counts the terminating NUL
    s = std::string_view(reinterpret_cast<const char*>(body + pos), n - 1);
    pos += n;
    return true;
  };
  std::string_view first;
  return read_string(first) && read_string(out);
}

namespace {

class ClientIdFilter final : public dds::IContentFilter {
 public:
  explicit ClientIdFilter(std::string client_id) : client_id_(std::move(client_id)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    std::string_view id;
    return second_cdr_string(payload.data, payload.length, id) && id == client_id_;
  }

 private:
  std::string client_id_;
};

class ClientIdFilterFactory : public dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char*, const eprosima::fastdds::dds::TopicDataType*,
                                     const char*, const ParameterSeq& parameters,
                                     dds::IContentFilter*& filter) override {
    if (parameters.length() != 1 || parameters[0] == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    delete static_cast<ClientIdFilter*>(filter);  // IContentFilter has no virtual destructor: only ours come here
    filter = new ClientIdFilter(parameters[0]);
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, dds::IContentFilter* filter) override {
    delete static_cast<ClientIdFilter*>(filter);
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

void register_client_filter(dds::DomainParticipant* participant) {
  static ClientIdFilterFactory factory;  // outlives every participant
  const ReturnCode_t rc = participant->register_content_filter_factory(kClientFilterClass, &factory);
  if (rc != ReturnCode_t::RETCODE_OK) throw std::runtime_error("cannot register the DDS content filter of bigha clients");
}

}  // namespace bigha::wire
