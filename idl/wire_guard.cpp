#include "bigha/wire/wire_guard.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace bigha::wire {

namespace {

// Reads an XCDR1 body. Alignment counts from the first byte after the 4-byte encapsulation header,
// as the CDR encoders of every DDS implementation do.
class Cursor {
 public:
  Cursor(const unsigned char* body, std::size_t size, bool little) : body_(body), size_(size), little_(little) {}

  bool align(std::size_t n) {
    const std::size_t aligned = (pos_ + n - 1) / n * n;
    if (aligned > size_) return false;
    pos_ = aligned;
    return true;
  }
  bool skip(std::size_t n) {
    if (n > size_ - pos_) return false;
    pos_ += n;
    return true;
  }
  bool u32(uint32_t& v) {
    if (!align(4) || size_ - pos_ < 4) return false;
    v = 0;
    for (int i = 0; i < 4; ++i) {
      const uint32_t b = body_[pos_ + static_cast<std::size_t>(i)];
      v |= little_ ? b << (8 * i) : b << (8 * (3 - i));
    }
    pos_ += 4;
    return true;
  }
  const unsigned char* here() const { return body_ + pos_; }
  std::size_t left() const { return size_ - pos_; }
  std::size_t pos() const { return pos_; }

 private:
  const unsigned char* body_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool little_;
};

std::string over(const std::string& where, uint64_t n, const char* unit, uint32_t bound) {
  return where + ": " + std::to_string(n) + " " + unit + ", more than the bound " + std::to_string(bound);
}

// Walks one struct; returns why it is refused, or an empty string (with `cut` set at the first
// field of a top-level struct beyond a lowered bound).
std::string walk(const WireSchema& s, Cursor& c, const std::string& path, PayloadCheck* cut = nullptr) {
  using K = WireField::Kind;
  std::size_t lowered_at = 0, lowered_index = s.fields.size();  // the first field with a lowered bound
  for (std::size_t index = 0; index < s.fields.size(); ++index) {
    const WireField& f = s.fields[index];
    const std::string where = path + "." + f.name;
    const std::string truncated = where + ": the sample ends inside this field";
    switch (f.kind) {
      case K::kBool:
        if (!c.skip(1)) return truncated;
        break;
      case K::kU32:
        if (!c.align(4) || !c.skip(4)) return truncated;
        break;
      case K::kU64:
      case K::kF64:
        if (!c.align(8) || !c.skip(8)) return truncated;
        break;
      case K::kString: {
        uint32_t n = 0;
        if (!c.u32(n) || n > c.left()) return truncated;
        // The length counts the terminating NUL when there is one (as decoders read it).
        const uint32_t chars = n > 0 && c.here()[n - 1] == '\0' ? n - 1 : n;
        if (chars > f.bound) return over(where, chars, "characters", f.bound);
        c.skip(n);
        break;
      }
      case K::kOctets:
      case K::kFloats:
      case K::kDoubles: {
        if (!c.align(4)) return truncated;
        if (cut && f.wire_bound != 0 && lowered_index == s.fields.size()) {
          lowered_at = c.pos();
          lowered_index = index;
        }
        uint32_t n = 0;
        if (!c.u32(n)) return truncated;
        if (n > f.bound) {
          if (!cut || f.wire_bound == 0 || n > f.wire_bound) return over(where, n, "elements", f.wire_bound ? f.wire_bound : f.bound);
          // Beyond the lowered bound only: decode nothing from the first lowered field on.
          cut->cut_at = lowered_at;
          cut->cut_fields = s.fields.size() - lowered_index;
        }
        const std::size_t width = f.kind == K::kOctets ? 1 : f.kind == K::kFloats ? 4 : 8;
        if (n > 0 && (!c.align(width) || !c.skip(std::size_t{n} * width))) return truncated;
        break;
      }
      case K::kStructSeq: {
        uint32_t n = 0;
        if (!c.u32(n)) return truncated;
        if (n > f.bound) return over(where, n, "elements", f.bound);
        for (uint32_t i = 0; i < n; ++i) {
          if (std::string why = walk(*f.element, c, where + "[" + std::to_string(i) + "]"); !why.empty()) return why;
        }
        break;
      }
      case K::kStruct:
        if (std::string why = walk(*f.element, c, where); !why.empty()) return why;
        break;
    }
  }
  return {};
}

std::size_t padding(std::size_t at, std::size_t size) { return (size - at % size) % size; }

// The largest encoding of a struct that starts at body offset `at`, as fastddsgen computes it
// (every string and sequence at its bound, with the padding each field then needs).
std::size_t max_bytes(const WireSchema& s, std::size_t at) {
  using K = WireField::Kind;
  const std::size_t start = at;
  for (const WireField& f : s.fields) {
    switch (f.kind) {
      case K::kBool: at += 1; break;
      case K::kU32: at += padding(at, 4) + 4; break;
      case K::kU64:
      case K::kF64: at += padding(at, 8) + 8; break;
      case K::kString: at += padding(at, 4) + 4 + f.bound + 1; break;
      case K::kOctets: at += padding(at, 4) + 4 + f.bound; break;
      case K::kFloats:
        at += padding(at, 4) + 4;
        at += padding(at, 4) + std::size_t{f.bound} * 4;
        break;
      case K::kDoubles:
        at += padding(at, 4) + 4;
        at += padding(at, 8) + std::size_t{f.bound} * 8;
        break;
      case K::kStructSeq:
        at += padding(at, 4) + 4;
        for (uint32_t i = 0; i < f.bound; ++i) at += max_bytes(*f.element, at);
        break;
      case K::kStruct: at += max_bytes(*f.element, at); break;
    }
  }
  return at - start;
}

}  // namespace

PayloadCheck check_payload(const WireSchema& schema, const unsigned char* data, std::size_t length) {
  PayloadCheck out;
  // Encapsulation: 0x0000 CDR big endian, 0x0001 CDR little endian (XCDR1); anything else (XCDR2,
  // parameter lists) would be misread by the XCDR1 decoders.
  if (data == nullptr || length < 4) {
    out.refusal = schema.name + ": the sample is shorter than its encapsulation header";
    return out;
  }
  if (data[0] != 0 || data[1] > 1) {
    static constexpr char kHex[] = "0123456789abcdef";
    out.refusal = schema.name + ": encoding 0x" + kHex[data[0] >> 4] + kHex[data[0] & 15] + kHex[data[1] >> 4] +
                  kHex[data[1] & 15] + " is not XCDR1 (plain CDR); bigha's types are @final and travel as XCDR1";
    return out;
  }
  Cursor c(data + 4, length - 4, data[1] == 1);
  out.refusal = walk(schema, c, schema.name, &out);
  out.body_bytes = c.pos();
  if (!out.refusal.empty()) out.cut_at = out.cut_fields = 0;
  return out;
}

std::size_t max_payload_bytes(const WireSchema& schema) { return 4 + max_bytes(schema, 0); }

std::size_t accepted_payload_bytes(const WireSchema& schema) {
  const std::size_t max = max_payload_bytes(schema);
  const std::size_t slack = max <= (std::size_t{1} << 20) ? max : std::size_t{64} << 10;
  return (max + slack + 3) / 4 * 4;
}

WireSchema with_bound(WireSchema schema, const std::string& field, uint32_t bound) {
  for (WireField& f : schema.fields) {
    if (f.name != field || bound >= f.bound) continue;
    f.wire_bound = f.bound;
    f.bound = bound;
  }
  return schema;
}

void RefusalLog::refused(const std::string& what, std::string reason, std::string peer) {
  count_.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard lock(mutex_);
  if (recent_.size() == kKept) recent_.erase(recent_.begin());
  recent_.push_back({what, std::move(reason), std::move(peer)});
}

std::vector<RefusalLog::Entry> RefusalLog::recent() const {
  std::lock_guard lock(mutex_);
  return recent_;
}

}  // namespace bigha::wire
