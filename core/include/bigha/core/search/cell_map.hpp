#pragma once
// Open-addressing hash map from an exact integer cell key (one int32 per dimension) to a 32-bit
// value (a vertex id or an index). Keys are never truncated: two different cells never share an
// entry. Linear probing, power-of-two capacity, load factor at most 0.7; no erase (the search only
// adds cells). The value 0xFFFFFFFF marks an empty slot and cannot be stored.
#include <array>
#include <cstdint>
#include <vector>

namespace bigha {

template <int N>
using CellKey = std::array<int32_t, N>;

// floor(x) for x in int32 range (cell keys are: levels.hpp), exactly as static_cast<int32_t>(std::floor(x)).
// Without SSE4.1's rounding instruction std::floor is a dozen instructions, and the search computes
// several keys per successor; this is a truncation and a compare.
inline int32_t floor_to_int32(double x) {
  const int64_t t = static_cast<int64_t>(x);  // towards zero
  return static_cast<int32_t>(t - (x < static_cast<double>(t) ? 1 : 0));
}

template <int N>
inline uint64_t hash_cell(const CellKey<N>& k) {
  uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < N; ++i) {
    h ^= static_cast<uint32_t>(k[i]);
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  return h;
}

template <int N>
inline bool same_cell(const CellKey<N>& a, const CellKey<N>& b) {
  bool same = true;  // no early exit: N is tiny and branches cost more than compares
  for (int i = 0; i < N; ++i) same &= a[i] == b[i];
  return same;
}

template <int N>
class CellMap {
 public:
  static constexpr uint32_t kEmpty = 0xFFFFFFFFu;

  explicit CellMap(std::size_t expected = 1024) { reset(expected); }

  void reset(std::size_t expected = 1024) {
    std::size_t cap = 16;
    while (cap * 7 < expected * 10) cap <<= 1;
    slots_.assign(cap, Slot{{}, kEmpty});
    size_ = 0;
  }
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return slots_.capacity() * sizeof(Slot); }

  // The value stored for key, or nullptr.
  const uint32_t* find(const CellKey<N>& key) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash_cell<N>(key) & mask;; i = (i + 1) & mask) {
      const Slot& s = slots_[i];
      if (s.value == kEmpty) return nullptr;
      if (same_cell<N>(s.key, key)) return &s.value;
    }
  }

  // Asks the processor to fetch the slot where a look-up of key begins (a cache miss dominates a
  // look-up); changes nothing.
  void prefetch(const CellKey<N>& key) const { __builtin_prefetch(&slots_[hash_cell<N>(key) & (slots_.size() - 1)]); }

  // The value for key; when absent, `value_if_new` is stored and `inserted` is set.
  uint32_t& find_or_insert(const CellKey<N>& key, uint32_t value_if_new, bool& inserted) {
    if (10 * (size_ + 1) > 7 * slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash_cell<N>(key) & mask;; i = (i + 1) & mask) {
      Slot& s = slots_[i];
      if (s.value == kEmpty) {
        s.key = key;
        s.value = value_if_new;
        ++size_;
        inserted = true;
        return s.value;
      }
      if (same_cell<N>(s.key, key)) {
        inserted = false;
        return s.value;
      }
    }
  }

 private:
  struct Slot {
    CellKey<N> key;
    uint32_t value;
  };
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, Slot{{}, kEmpty});
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.value == kEmpty) continue;
      std::size_t i = hash_cell<N>(s.key) & mask;
      while (slots_[i].value != kEmpty) i = (i + 1) & mask;
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace bigha
