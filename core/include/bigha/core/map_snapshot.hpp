#pragma once
// An immutable, versioned map plus everything the search's hot path precomputes from it once.
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bigha/core/distance_field.hpp"
#include "bigha/core/grid_map.hpp"

namespace bigha {

// The obstacle cells as one bit per cell (1 = obstacle), row-major, with a frame of kPad obstacle
// cells around the map standing for "outside the map". Answers "is there an obstacle among the
// cells [c0, c1] of row r" with one unaligned 64-bit load, for runs of up to kMaxRun cells.
class ObstacleMask {
  static_assert(std::endian::native == std::endian::little, "run() reads the bytes as one little-endian word");

 public:
  static constexpr int kPad = 64;     // cells of "outside" on every side
  static constexpr int kMaxRun = 57;  // longest run one query covers (64 bits minus a byte's shift)

  ObstacleMask() = default;
  static ObstacleMask compute(const GridMap& map);

  bool empty() const { return bytes_.empty(); }
  // Whether the cells (c, r) with c in [c0, c1] lie inside the mask (map plus frame).
  bool covers(int c0, int c1, int r) const {
    return c0 >= -kPad && c1 < width_ + kPad && r >= -kPad && r < height_ + kPad;
  }
  // Obstacle bits of the cells c0..c1 of row r, bit i for cell c0 + i. Requires covers(c0, c1, r)
  // and 0 <= c1 - c0 < kMaxRun.
  uint64_t run(int c0, int c1, int r) const {
    const std::size_t bit = static_cast<std::size_t>(r + kPad) * stride_bits_ + static_cast<std::size_t>(c0 + kPad);
    uint64_t word;
    std::memcpy(&word, bytes_.data() + (bit >> 3), sizeof(word));
    word >>= bit & 7;
    return word & (~0ull >> (63 - (c1 - c0)));
  }

 private:
  int width_ = 0, height_ = 0;
  std::size_t stride_bits_ = 0;  // bits per row, a multiple of 8
  std::vector<uint8_t> bytes_;   // 8 spare bytes at the end, so that every query may load 64 bits
};

struct MapSnapshot {
  std::string id;            // the map's name (a map id on the wire, or the file name)
  uint64_t version = 0;      // increases with every update of the same id
  GridMap grid;              // unknown cells already resolved by the map's allow_unknown (apply_unknown_policy)
  DistanceField clearance;   // distance from each cell centre to the nearest obstacle, metres
  ObstacleMask obstacles;    // the traversability layer's obstacles as bits, for the exact footprint test

  // Validates the grid (std::invalid_argument on bad input), applies its unknown-cell policy and
  // precomputes the distance field and the obstacle mask.
  static std::shared_ptr<const MapSnapshot> build(GridMap grid, std::string id = "map", uint64_t version = 0);
};

using MapSnapshotPtr = std::shared_ptr<const MapSnapshot>;

}  // namespace bigha
