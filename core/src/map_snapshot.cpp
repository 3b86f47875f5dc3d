#include "bigha/core/map_snapshot.hpp"

namespace bigha {

ObstacleMask ObstacleMask::compute(const GridMap& map) {
  ObstacleMask m;
  m.width_ = map.width;
  m.height_ = map.height;
  const std::size_t cols = static_cast<std::size_t>(map.width) + 2 * kPad;
  const std::size_t rows = static_cast<std::size_t>(map.height) + 2 * kPad;
  m.stride_bits_ = (cols + 7) / 8 * 8;
  m.bytes_.assign(rows * m.stride_bits_ / 8 + 8, 0xFF);  // everything "outside" to begin with
  for (int r = 0; r < map.height; ++r) {
    const std::size_t row_bit = static_cast<std::size_t>(r + kPad) * m.stride_bits_ + kPad;
    for (int c = 0; c < map.width; ++c) {
      if (map.traversability[map.index(c, r)] == 0) continue;
      const std::size_t bit = row_bit + static_cast<std::size_t>(c);
      m.bytes_[bit >> 3] &= static_cast<uint8_t>(~(1u << (bit & 7)));
    }
  }
  return m;
}

std::shared_ptr<const MapSnapshot> MapSnapshot::build(GridMap grid, std::string id, uint64_t version) {
  grid.validate();
  apply_unknown_policy(grid);
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->id = std::move(id);
  snapshot->version = version;
  snapshot->clearance = DistanceField::compute(grid);
  snapshot->obstacles = ObstacleMask::compute(grid);
  snapshot->grid = std::move(grid);
  return snapshot;
}

}  // namespace bigha
