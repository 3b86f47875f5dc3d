#pragma once
// A generated bigha type (fastddsgen's PubSubType) with bounds checks on both ways, for
// registration with a participant in place of the generated type.
//
// - Decoding: check_payload() first; a sample beyond a bound, in another encoding or malformed is
//   refused whole (the reader drops it) and logged in the RefusalLog. Nothing is thrown: every
//   exception of the generated decoder is caught here, on the DDS thread that decodes.
// - Encoding: a sample this process would write beyond a bound fails the write instead of
//   sending what peers must refuse.
// - m_typeSize, the largest payload a reader that preallocates its samples accepts (Fast DDS drops
//   larger samples as they arrive, before storing them), is accepted_payload_bytes(): lower it with
//   with_bound() for a field whose limit is configured (a daemon's max_map_cells). A sample within
//   that size whose lowered fields are beyond their bound is decoded without them (wire_guard.hpp).
#include <algorithm>
#include <memory>
#include <string>
#include <utility>

#include "bigha/wire/wire_guard.hpp"

namespace bigha::wire {

template <class Generated>
class GuardedType : public Generated {
 public:
  using SerializedPayload_t = eprosima::fastrtps::rtps::SerializedPayload_t;

  GuardedType(WireSchema schema, std::shared_ptr<RefusalLog> log) : schema_(std::move(schema)), log_(std::move(log)) {
    this->m_typeSize = static_cast<uint32_t>(accepted_payload_bytes(schema_));
  }

  bool deserialize(SerializedPayload_t* payload, void* data) override {
    std::string why;
    try {
      const PayloadCheck check = check_payload(schema_, payload->data, payload->length);
      why = check.refusal;
      if (why.empty() && check.cut_at != 0) {
        // Beyond a lowered bound: the fields before it only, the rest as empty sequences.
        SerializedPayload_t head(static_cast<uint32_t>(4 + check.cut_at + 4 * check.cut_fields));
        std::copy_n(payload->data, 4 + check.cut_at, head.data);
        std::fill_n(head.data + 4 + check.cut_at, 4 * check.cut_fields, 0);
        head.length = head.max_size;
        if (Generated::deserialize(&head, data)) return true;
        why = schema_.name + ": the sample could not be decoded";
      } else if (why.empty()) {
        if (Generated::deserialize(payload, data)) return true;
        why = schema_.name + ": the sample could not be decoded";
      }
    } catch (const std::exception& e) {
      why = schema_.name + ": the sample could not be decoded (" + e.what() + ")";
    } catch (...) {
      why = schema_.name + ": the sample could not be decoded";
    }
    refuse(std::move(why));
    return false;
  }

  bool serialize(void* data, SerializedPayload_t* payload) override {
    try {
      if (!Generated::serialize(data, payload)) return false;
      const PayloadCheck check = check_payload(schema_, payload->data, payload->length);
      if (check.refusal.empty() && check.cut_at == 0) return true;
      refuse("not sent: " + (check.refusal.empty() ? schema_.name + ": beyond this participant's bounds" : check.refusal));
    } catch (...) {
      refuse(schema_.name + ": not sent: the sample could not be encoded");
    }
    return false;
  }

 private:
  void refuse(std::string why) noexcept {
    try {
      if (log_) log_->refused(schema_.name, std::move(why));
    } catch (...) {
    }
  }
  const WireSchema schema_;
  const std::shared_ptr<RefusalLog> log_;
};

}  // namespace bigha::wire
