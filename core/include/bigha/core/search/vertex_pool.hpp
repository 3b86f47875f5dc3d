#pragma once
// Vertex storage of one search direction, addressed by 32-bit ids, with no per-vertex allocation.
//
// Storage grows in fixed chunks that never move, so a vertex, once published to the other search
// direction (through the near-meet index's mutex), can be read from that thread while this one keeps
// adding vertices. Of a vertex only `status` changes after creation, and only its owner thread
// writes or reads it; state, g, h, parent and control are immutable.
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>

namespace bigha {

inline constexpr uint32_t kNoVertex = 0xFFFFFFFFu;

enum class VertexStatus : uint8_t {
  kActive = 0,   // in the open queue, dominant in its cell at the current level
  kFrozen = 1,   // kept, not expanded: dominated at the level where it was generated or demoted
  kExpanded = 2,
  kTarget = 3,   // popped in the target region: a solution, never expanded
  kPruned = 4    // dropped by Bound (f >= incumbent); never revisited
};

// Packed to 4-byte alignment, g first: 8 + 4N + 12 bytes with no padding (32 B for N = 3, 36 for
// N = 4, 44 for N = 6; 8-byte alignment padded N = 4 and 6 to 40 and 48). An unaligned g only
// straddles a cache line where the vertex does anyway; x86 loads it at full speed.
#pragma pack(push, 4)
template <int N>
struct Vertex {
  double g;                    // cost from this direction's root
  std::array<float, N> state;  // metres, radians, m/s (float: the hot path's precision is ample)
  float h;                     // heuristic at creation
  uint32_t parent;             // kNoVertex for a root
  uint8_t control;             // control index of the edge parent -> this
  VertexStatus status;
  uint8_t novel_level;         // coarsest level at which this vertex was dominant when generated
  uint8_t root_index;          // which root it descends from (Backward goal samples)
};
#pragma pack(pop)
static_assert(sizeof(Vertex<3>) == 32 && sizeof(Vertex<4>) == 36 && sizeof(Vertex<6>) == 44);

template <int N>
class VertexPool {
 public:
  static constexpr uint32_t kChunkBits = 14;
  static constexpr uint32_t kChunkSize = 1u << kChunkBits;
  static constexpr uint32_t kMaxChunks = 1u << 14;
  // 268M vertices less one: the cell maps keep an id in 28 bits and need one value free (vertex_cell_map.hpp).
  static constexpr uint32_t kMaxVertices = (1u << 28) - 1;

  VertexPool() : chunks_(std::make_unique<std::unique_ptr<Vertex<N>[]>[]>(kMaxChunks)) {}

  uint32_t size() const { return size_; }
  uint32_t add(const Vertex<N>& v) {
    const uint32_t id = size_;
    const uint32_t c = id >> kChunkBits;
    if (id >= kMaxVertices) throw std::length_error("vertex pool exhausted");
    if ((id & (kChunkSize - 1)) == 0) {
      chunks_[c] = std::make_unique<Vertex<N>[]>(kChunkSize);
    }
    chunks_[c][id & (kChunkSize - 1)] = v;
    ++size_;
    return id;
  }
  Vertex<N>& operator[](uint32_t id) { return chunks_[id >> kChunkBits][id & (kChunkSize - 1)]; }
  const Vertex<N>& operator[](uint32_t id) const { return chunks_[id >> kChunkBits][id & (kChunkSize - 1)]; }
  std::size_t bytes() const {
    return static_cast<std::size_t>((size_ + kChunkSize - 1) >> kChunkBits) * kChunkSize * sizeof(Vertex<N>);
  }
  void clear() {
    for (uint32_t c = 0; c < ((size_ + kChunkSize - 1) >> kChunkBits); ++c) chunks_[c].reset();
    size_ = 0;
  }

 private:
  std::unique_ptr<std::unique_ptr<Vertex<N>[]>[]> chunks_;
  uint32_t size_ = 0;
};

}  // namespace bigha
