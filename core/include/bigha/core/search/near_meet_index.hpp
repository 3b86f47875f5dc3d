// Spatial hash of one search direction's vertices, for the other direction to find near-meets:
// pairs (u, v) with |u_i - v_i| < R_LCR_i in every dimension (angles periodic).
//
// Only the position (the first two dimensions of every model's state) is hashed: cells are
// kCellWidth R_LCR wide in x and y, and a lookup visits the cells the query's R_LCR box overlaps
// (at most kPerDim^2); the other dimensions are tested entry by entry. Hashing heading or speed too
// would make a lookup visit 3^N cells, nearly all of them (the LCR spans a quarter turn), each a
// hash probe: measured, that cost more than scanning the few more entries per cell. Each cell keeps
// its entries contiguously with their least cost, so a lookup skips whole cells and entries that
// cannot beat the incumbent. Entries copy the state and cost: a lookup never touches the other
// direction's vertex pool. One mutex guards the index: its owner inserts while the other
// direction's thread queries.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/search/cell_map.hpp"

namespace bigha {

template <int N>
class NearMeetIndex {
  static_assert(N >= 2, "the first two dimensions are the position");

 public:
  struct Entry {
    std::array<float, N> state;
    uint32_t id;
    double g;
  };

  NearMeetIndex(const std::array<double, N>& lcr, const std::array<bool, N>& periodic)
      : lcr_(lcr), periodic_(periodic) {
    for (int i = 0; i < N; ++i) {
      if (!(lcr[i] > 0) || !std::isfinite(lcr[i])) throw std::invalid_argument("LCR values must be positive");
    }
    for (int i = 0; i < 2; ++i) {
      if (periodic[i]) throw std::invalid_argument("near-meet index: the position dimensions cannot be periodic");
      inv_cell_[i] = 1.0 / (kCellWidth * lcr[i]);
    }
  }

  void insert(const std::array<double, N>& s, double g, uint32_t id) {
    const CellKey<2> key = key_of(s[0], s[1]);
    Entry e;
    for (int i = 0; i < N; ++i) e.state[i] = static_cast<float>(s[i]);
    e.id = id;
    e.g = g;
    std::lock_guard<std::mutex> lock(mutex_);
    bool inserted = false;
    const uint32_t b = cells_.find_or_insert(key, static_cast<uint32_t>(buckets_.size()), inserted);
    if (inserted) buckets_.emplace_back();
    Bucket& bucket = buckets_[b];
    bucket.min_g = std::min(bucket.min_g, g);
    bucket.entries.push_back(e);
    ++size_;
  }

  // Calls f(entry) for every stored entry within R_LCR of s in every dimension whose cost plus
  // g_query is below `bound` (entries that could not beat the incumbent are skipped).
  template <class F>
  void for_each_near(const std::array<double, N>& s, double g_query, double bound, F&& f) const {
    // The cells the box s +- R_LCR overlaps, per position dimension.
    int32_t lo[2], hi[2];
    for (int i = 0; i < 2; ++i) {
      lo[i] = static_cast<int32_t>(std::floor((s[i] - lcr_[i]) * inv_cell_[i]));
      hi[i] = static_cast<int32_t>(std::floor((s[i] + lcr_[i]) * inv_cell_[i]));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (int32_t cx = lo[0]; cx <= hi[0]; ++cx) {
      for (int32_t cy = lo[1]; cy <= hi[1]; ++cy) {
        const uint32_t* b = cells_.find(CellKey<2>{cx, cy});
        if (!b) continue;
        const Bucket& bucket = buckets_[*b];
        if (!(g_query + bucket.min_g < bound)) continue;
        for (const Entry& e : bucket.entries) {
          if (g_query + e.g < bound && within(s, e.state)) f(e);
        }
      }
    }
  }

  bool within(const std::array<double, N>& a, const std::array<float, N>& b) const {
    for (int i = 0; i < N; ++i) {
      double d = std::abs(a[i] - static_cast<double>(b[i]));
      if (periodic_[i] && d > kPi) d = kTwoPi - d;
      if (!(d < lcr_[i])) return false;
    }
    return true;
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return size_;
  }
  std::size_t bytes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t b = cells_.bytes() + buckets_.capacity() * sizeof(Bucket);
    for (const Bucket& k : buckets_) b += k.entries.capacity() * sizeof(Entry);
    return b;
  }

 private:
  static constexpr double kCellWidth = 1.0;  // cell edge in units of R_LCR
  struct Bucket {
    double min_g = std::numeric_limits<double>::infinity();
    std::vector<Entry> entries;
  };
  CellKey<2> key_of(double x, double y) const {
    return {static_cast<int32_t>(std::floor(x * inv_cell_[0])), static_cast<int32_t>(std::floor(y * inv_cell_[1]))};
  }

  std::array<double, N> lcr_;
  std::array<bool, N> periodic_;
  double inv_cell_[2] = {1, 1};
  mutable std::mutex mutex_;
  CellMap<2> cells_;
  std::vector<Bucket> buckets_;
  std::size_t size_ = 0;
};

}  // namespace bigha
