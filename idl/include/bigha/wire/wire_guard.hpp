#pragma once
// Bounds checks on serialized samples, before anything is decoded.
//
// fastddsgen 2.3's decoders do not enforce IDL bounds: a string longer than its bound is silently
// cut, a sequence longer than its bound is accepted, and nothing but the sample's own length limits
// what they allocate. So every bigha type is registered through GuardedType (guarded_type.hpp),
// whose decoder first walks the CDR payload with a schema of the type (wire_schemas.cpp, the same
// fields and bounds as bigha.idl) and refuses the whole sample when any string or sequence is beyond
// its bound, the encoding is not XCDR1, or the payload ends early. Nothing it refuses reaches the
// generated decoder, and nothing it does throws.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace bigha::wire {

// One field of a struct as XCDR1 lays it out.
struct WireField {
  enum class Kind : uint8_t {
    kBool,        // 1 byte
    kU32,         // 4 bytes: (unsigned) long, enums
    kU64,         // 8 bytes: (unsigned) long long
    kF64,         // 8 bytes
    kString,      // u32 length (with the terminating NUL), then the characters; bound = characters
    kOctets,      // sequence<octet, bound>
    kFloats,      // sequence<float, bound>
    kDoubles,     // sequence<double, bound>
    kStructSeq,   // sequence<element, bound>
    kStruct,      // a nested struct, element
  };
  const char* name;
  Kind kind;
  uint32_t bound = 0;
  const struct WireSchema* element = nullptr;
  // A sequence bound that a participant lowered below the wire's (with_bound): a sample beyond it
  // but within `wire_bound` is not refused but decoded without this and the following fields, which
  // must all be sequences, so that its header can be read and the refusal reported by name (a map
  // update with more cells than the daemon takes). 0: `bound` is the wire's.
  uint32_t wire_bound = 0;
};

struct WireSchema {
  std::string name;
  std::vector<WireField> fields;
};

struct PayloadCheck {
  // Why the payload is refused, e.g. "PlanRequest.request_id: 300 characters, more than the bound
  // 64". Empty when it is within every bound.
  std::string refusal;
  // Within the wire's bounds but beyond a lowered one: the body offset (4-aligned) of the first
  // lowered field; decode only what precedes it (the rest as empty sequences). 0: decode it all.
  std::size_t cut_at = 0;
  std::size_t cut_fields = 0;  // the fields from cut_at on
  std::size_t body_bytes = 0;  // what the walk read (a sample ends there; padding may follow)
};
PayloadCheck check_payload(const WireSchema& schema, const unsigned char* data, std::size_t length);

// The largest XCDR1 payload (encapsulation included) a sample of `schema` can have: what a reader
// that preallocates its samples needs, and the most it will ever accept.
std::size_t max_payload_bytes(const WireSchema& schema);

// The largest payload a participant's preallocating readers take in (GuardedType's m_typeSize): the
// schema's maximum and as much again (64 KiB for types over 1 MiB), so that a sample somewhat beyond
// a bound still reaches the bounds check and is counted; anything larger is dropped by DDS as it
// arrives, uncounted, before a byte of it is stored.
std::size_t accepted_payload_bytes(const WireSchema& schema);

// The schema with the bound of the field `field` (a top-level field) set to `bound` (lower only).
WireSchema with_bound(WireSchema schema, const std::string& field, uint32_t bound);

// Counts and remembers refusals of what peers sent: a participant's guarded types log the samples
// they refuse (from DDS threads), a daemon the requests and claims it refuses. Thread safe.
class RefusalLog {
 public:
  static constexpr std::size_t kKept = 16;
  struct Entry {
    std::string what;    // a type or topic name
    std::string reason;
    std::string peer;    // the sender's identity, where known
  };
  void refused(const std::string& what, std::string reason, std::string peer = {});
  uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  // The last kKept refusals, oldest first.
  std::vector<Entry> recent() const;

 private:
  std::atomic<uint64_t> count_{0};
  mutable std::mutex mutex_;
  std::vector<Entry> recent_;
};

}  // namespace bigha::wire
