#pragma once
// Open-addressing hash map from an exact integer cell key to the vertex that holds the cell, in 4 bytes
// a slot: the search's dominance maps (one per level) and its dedupe map. Such a map holds about one
// entry per stored vertex, so a slot that copied its key (CellMap: 4N + 4 bytes) cost as much as the
// vertex itself (e.g. 28 B a slot for the hovercraft, 57 B a vertex at the map's load).
//
// A slot holds the vertex id (28 bits: VertexPool's limit), 3 tag bits of the key's hash and one
// "exception" bit. The key itself is recomputed from the vertex on a tag match: key_of(id), the cell
// of the vertex's stored (float) state at the map's level. Keys are never truncated, so two different
// cells never share an entry. A key inserted for a vertex whose stored state lies in another cell is
// an exception: the search keys a new vertex by its double state, and rounding to float crosses a
// cell edge where a state sits on one (rare for positions; for the hovercraft's speeds, which move on
// a lattice of thrust * dt steps, about 6% of the dedupe map's keys). Its slot has the bit set and the
// exact key lives in a side table sorted by id. A vertex has at most one such key per map (its
// double state's cell at this level), so that table never needs to forget an id.
//
// On a look-up the vertex behind a matching slot is loaded anyway (its cost decides what the search
// does), so recomputing its key adds arithmetic, not memory traffic; a tag collision (1 in 8 occupied
// slots probed) costs one extra load. Linear probing, power-of-two capacity, load factor at most 0.7;
// no erase (the search only adds cells). Slot 0xFFFFFFFF is empty.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <vector>

#include "bigha/core/search/cell_map.hpp"

namespace bigha {

template <int N>
class VertexCellMap {
 public:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  static constexpr uint32_t kIdBits = 28;
  static constexpr uint32_t kIdMask = (1u << kIdBits) - 1;
  static constexpr uint32_t kMaxId = kIdMask - 1;  // id kIdMask with tag 7 and the bit set would read as empty

  explicit VertexCellMap(std::size_t expected = 0) { reset(expected); }

  // Empties the map; capacity for `expected` entries (none: allocated on the first insert).
  void reset(std::size_t expected = 0) {
    slots_.clear();
    slots_.shrink_to_fit();
    if (expected > 0) {
      std::size_t cap = 16;
      while (cap * 7 < expected * 10) cap <<= 1;
      slots_.assign(cap, kNone);
    }
    size_ = 0;
    exceptions_.clear();
    exceptions_.shrink_to_fit();
  }
  std::size_t size() const { return size_; }
  std::size_t exceptions() const { return exceptions_.size(); }
  std::size_t bytes() const { return slots_.capacity() * sizeof(uint32_t) + exceptions_.capacity() * sizeof(Exception); }

  // Where a look-up of key ended: the slot (for set()) and the vertex there, or kNone.
  struct Hit {
    uint32_t slot;
    uint32_t id;
  };

  // The vertex stored for key, or kNone. key_of(id): the cell of vertex id's stored state.
  template <class KeyOf>
  uint32_t find(const CellKey<N>& key, KeyOf&& key_of) const {
    if (slots_.empty()) return kNone;
    return probe(key, hash_cell<N>(key), key_of).id;
  }

  // Asks the processor to fetch the slot where a look-up of key begins; changes nothing.
  void prefetch(const CellKey<N>& key) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[hash_cell<N>(key) & (slots_.size() - 1)]);
  }

  // The vertex for key (hit.id), or, when absent, stores id_if_new (hit.id = kNone). is_stored_key():
  // whether key is key_of(id_if_new), i.e. not an exception; called only when inserting.
  template <class IsStoredKey, class KeyOf>
  Hit find_or_insert(const CellKey<N>& key, uint32_t id_if_new, IsStoredKey&& is_stored_key, KeyOf&& key_of) {
    if (10 * (size_ + 1) > 7 * slots_.size()) grow(key_of);
    const uint64_t h = hash_cell<N>(key);
    const Hit hit = probe(key, h, key_of);
    if (hit.id == kNone) {
      slots_[hit.slot] = encode(id_if_new, tag_of(h), is_stored_key(), key);
      ++size_;
    }
    return hit;
  }

  // Replaces the vertex of the slot a look-up of `key` returned.
  void set(uint32_t slot, const CellKey<N>& key, uint32_t id, bool is_stored_key) {
    slots_[slot] = encode(id, slots_[slot] >> 29, is_stored_key, key);
  }

 private:
  struct Exception {
    uint32_t id;
    CellKey<N> key;
  };
  static uint32_t tag_of(uint64_t h) { return static_cast<uint32_t>(h >> 61); }  // never index bits
  uint32_t encode(uint32_t id, uint32_t tag, bool is_stored_key, const CellKey<N>& key) {
    if (is_stored_key) return (tag << 29) | id;
    add_exception(id, key);
    return (tag << 29) | (1u << kIdBits) | id;
  }

  // The slot holding key, or the empty slot where it would go (id kNone).
  template <class KeyOf>
  Hit probe(const CellKey<N>& key, uint64_t h, KeyOf& key_of) const {
    const std::size_t mask = slots_.size() - 1;
    const uint32_t tag = tag_of(h);
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const uint32_t s = slots_[i];
      if (s == kNone) return {static_cast<uint32_t>(i), kNone};
      if ((s >> 29) == tag && same_cell<N>(key_of_slot(s, key_of), key)) return {static_cast<uint32_t>(i), s & kIdMask};
    }
  }
  template <class KeyOf>
  CellKey<N> key_of_slot(uint32_t s, KeyOf& key_of) const {
    const uint32_t id = s & kIdMask;
    return (s >> kIdBits) & 1u ? *find_exception(id) : key_of(id);
  }

  const CellKey<N>* find_exception(uint32_t id) const {
    const auto it = std::lower_bound(exceptions_.begin(), exceptions_.end(), id,
                                     [](const Exception& e, uint32_t i) { return e.id < i; });
    return it != exceptions_.end() && it->id == id ? &it->key : nullptr;
  }
  void add_exception(uint32_t id, const CellKey<N>& key) {
    // The search only makes an exception for the vertex it is adding, the newest: appending keeps the
    // table sorted by id. A vertex has one exception per map (its double state's cell), kept once.
    if (exceptions_.empty() || exceptions_.back().id < id) {
      exceptions_.push_back({id, key});
      return;
    }
    const auto it = std::lower_bound(exceptions_.begin(), exceptions_.end(), id,
                                     [](const Exception& e, uint32_t i) { return e.id < i; });
    if (it != exceptions_.end() && it->id == id) {
      assert(same_cell<N>(it->key, key));
      return;
    }
    exceptions_.insert(it, {id, key});
  }

  template <class KeyOf>
  void grow(KeyOf& key_of) {
    std::vector<uint32_t> old;
    old.swap(slots_);
    slots_.assign(old.empty() ? 2048 : old.size() * 2, kNone);
    const std::size_t mask = slots_.size() - 1;
    constexpr std::size_t kAhead = 16;  // the vertices are scattered: fetch them ahead of the rehash
    for (std::size_t j = 0; j < old.size(); ++j) {
      if constexpr (requires { key_of.prefetch(0u); }) {
        if (j + kAhead < old.size() && old[j + kAhead] != kNone) key_of.prefetch(old[j + kAhead] & kIdMask);
      }
      const uint32_t s = old[j];
      if (s == kNone) continue;
      std::size_t i = hash_cell<N>(key_of_slot(s, key_of)) & mask;
      while (slots_[i] != kNone) i = (i + 1) & mask;
      slots_[i] = s;  // the tag is the hash's top bits: the same at every capacity
    }
  }

  std::vector<uint32_t> slots_;
  std::size_t size_ = 0;
  std::vector<Exception> exceptions_;  // sorted by id
};

}  // namespace bigha
