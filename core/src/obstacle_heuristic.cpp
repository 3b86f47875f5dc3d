#include "bigha/core/obstacle_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bigha {
namespace {

constexpr double kUnreachable = std::numeric_limits<double>::infinity();
// sqrt(4 - 2 sqrt 2): the largest ratio of the octile to the Euclidean length of a vector.
constexpr double kOctilePerEuclid = 1.0823922002923940;

// d as a float no larger than d.
float float_not_above(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d) f = std::nextafter(f, 0.0f);
  return f;
}

}  // namespace

ObstacleHeuristic::ObstacleHeuristic(MapSnapshotPtr map, const PoseBox& target, double clearance_radius_m,
                                     int cells_per_node)
    : map_(std::move(map)), target_(target), radius_m_(clearance_radius_m), k_(cells_per_node) {
  if (!map_) throw std::invalid_argument("obstacle heuristic: no map");
  if (!(radius_m_ >= 0) || !std::isfinite(radius_m_))
    throw std::invalid_argument("obstacle heuristic: the clearance radius must be a finite number of metres >= 0");
  if (k_ < 1) throw std::invalid_argument("obstacle heuristic: cells_per_node must be >= 1");
  const GridMap& g = map_->grid;
  node_m_ = k_ * g.resolution_m;
  origin_x_m_ = g.origin_x_m;
  origin_y_m_ = g.origin_y_m;
  nodes_x_ = (g.width + k_ - 1) / k_;
  nodes_y_ = (g.height + k_ - 1) / k_;

  // Admitted nodes, with a frame of non-admitted ones: (nodes_x_ + 2) x (nodes_y_ + 2).
  const int px = nodes_x_ + 2;
  std::vector<uint8_t> admitted(static_cast<std::size_t>(px) * (nodes_y_ + 2), 0);
  const double half_diagonal = 0.5 * std::numbers::sqrt2 * g.resolution_m;
  for (int r = 0; r < g.height; ++r) {
    const int nr = r / k_ + 1;
    for (int c = 0; c < g.width; ++c) {
      if (g.traversability[g.index(c, r)] == 0) continue;
      if (radius_m_ > 0) {
        const double centre = static_cast<double>(map_->clearance.centre_distance_m(c, r));
        if (centre * (1 + 1e-6) + 1e-9 + half_diagonal < radius_m_) continue;  // float rounding: generous
      }
      admitted[static_cast<std::size_t>(nr) * px + c / k_ + 1] = 1;
    }
  }
  const int cx = nodes_x_ + 1, cy = nodes_y_ + 1;  // corners per axis
  mask_.assign(static_cast<std::size_t>(cx) * cy, 0);
  for (int j = 0; j < cy; ++j) {
    for (int i = 0; i < cx; ++i) {
      // Corner (i, j) is the north-east corner of padded node (i, j), the north-west one of (i + 1, j)...
      const auto at = [&](int a, int b) { return admitted[static_cast<std::size_t>(b) * px + a]; };
      mask_[static_cast<std::size_t>(j) * cx + i] = static_cast<uint8_t>(at(i, j) | (at(i + 1, j) << 1) |
                                                                         (at(i, j + 1) << 2) | (at(i + 1, j + 1) << 3));
    }
  }
  settled_ = std::vector<std::atomic<float>>(mask_.size());
  for (auto& s : settled_) s.store(kUnsettled, std::memory_order_relaxed);
  tentative_.assign(mask_.size(), kUnreachable);

  // Seeds: every corner of every admitted node whose centre lies within a / sqrt 2 of T (each node
  // holding a point of T does).
  const double reach = node_m_ * (0.5 * std::numbers::sqrt2) * (1 + 1e-9) + 1e-9;
  const double ex = std::abs(target_.cos_theta) * target_.along_m + std::abs(target_.sin_theta) * target_.cross_m + node_m_;
  const double ey = std::abs(target_.sin_theta) * target_.along_m + std::abs(target_.cos_theta) * target_.cross_m + node_m_;
  const auto node_of = [](double v, double o, double a) { return static_cast<long long>(std::floor((v - o) / a)); };
  const long long i0 = std::max(0LL, node_of(target_.x - ex, origin_x_m_, node_m_));
  const long long i1 = std::min<long long>(nodes_x_ - 1, node_of(target_.x + ex, origin_x_m_, node_m_));
  const long long j0 = std::max(0LL, node_of(target_.y - ey, origin_y_m_, node_m_));
  const long long j1 = std::min<long long>(nodes_y_ - 1, node_of(target_.y + ey, origin_y_m_, node_m_));
  for (long long j = j0; j <= j1; ++j) {
    for (long long i = i0; i <= i1; ++i) {
      if (!admitted[static_cast<std::size_t>(j + 1) * px + i + 1]) continue;
      const double x = origin_x_m_ + (i + 0.5) * node_m_, y = origin_y_m_ + (j + 0.5) * node_m_;
      if (!(target_.distance_m(x, y) <= reach)) continue;
      for (long long b = j; b <= j + 1; ++b) {
        for (long long a = i; a <= i + 1; ++a) {
          const auto corner = static_cast<uint32_t>(b * cx + a);
          if (tentative_[corner] == 0) continue;
          tentative_[corner] = 0;
          heap_.push_back({0.0, corner});
        }
      }
    }
  }
  if (heap_.empty()) exhausted_.store(true, std::memory_order_release);
  heap_bytes_.store(heap_.capacity() * sizeof(HeapEntry), std::memory_order_relaxed);
}

bool ObstacleHeuristic::settle_one() const {
  const auto later = [](const HeapEntry& a, const HeapEntry& b) { return a.d > b.d; };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const HeapEntry e = heap_.back();
    heap_.pop_back();
    if (settled_[e.corner].load(std::memory_order_relaxed) != kUnsettled || e.d > tentative_[e.corner]) continue;
    settled_[e.corner].store(float_not_above(e.d), std::memory_order_release);
    settled_count_.fetch_add(1, std::memory_order_relaxed);
    const int cx = nodes_x_ + 1;
    const int i = static_cast<int>(e.corner % cx), j = static_cast<int>(e.corner / cx);
    const uint8_t m = mask_[e.corner];
    // bit 0 SW, 1 SE, 2 NW, 3 NE. An axis edge needs a node on either side, a diagonal its own node.
    struct Move {
      int di, dj;
      uint8_t needs;
      bool diagonal;
    };
    static constexpr Move kMoves[8] = {{1, 0, 0b1010, false},  {-1, 0, 0b0101, false}, {0, 1, 0b1100, false},
                                       {0, -1, 0b0011, false}, {1, 1, 0b1000, true},   {-1, 1, 0b0100, true},
                                       {1, -1, 0b0010, true},  {-1, -1, 0b0001, true}};
    const double straight = node_m_, diagonal = node_m_ * std::numbers::sqrt2;
    for (const Move& mv : kMoves) {
      if (!(m & mv.needs)) continue;  // an edge beside an admitted node has both ends inside the grid
      const auto next = static_cast<uint32_t>((j + mv.dj) * cx + (i + mv.di));
      if (settled_[next].load(std::memory_order_relaxed) != kUnsettled) continue;
      const double d = e.d + (mv.diagonal ? diagonal : straight);
      if (d < tentative_[next]) {
        tentative_[next] = d;
        heap_.push_back({d, next});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
    return true;
  }
  exhausted_.store(true, std::memory_order_release);
  return false;
}

void ObstacleHeuristic::settle_until(uint32_t corner) const {
  while (settled_[corner].load(std::memory_order_relaxed) == kUnsettled) {
    if (!settle_one()) return;
  }
}

double ObstacleHeuristic::corner_distance_m(uint32_t corner) const {
  float v = settled_[corner].load(std::memory_order_acquire);
  if (v != kUnsettled) return v;
  if (exhausted_.load(std::memory_order_acquire)) return kUnreachable;
  std::lock_guard<std::mutex> lock(mutex_);
  settle_until(corner);
  heap_bytes_.store(heap_.capacity() * sizeof(HeapEntry), std::memory_order_relaxed);
  v = settled_[corner].load(std::memory_order_relaxed);
  return v != kUnsettled ? static_cast<double>(v) : kUnreachable;
}

double ObstacleHeuristic::distance_m(double x_m, double y_m) const {
  const double fx = (x_m - origin_x_m_) / node_m_, fy = (y_m - origin_y_m_) / node_m_;
  if (!(fx >= 0 && fy >= 0 && fx < nodes_x_ && fy < nodes_y_)) return 0.0;  // also NaN
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const int cx = nodes_x_ + 1;
  const auto sw = static_cast<uint32_t>(j * cx + i);
  if (!(mask_[sw] & 0b1000)) return 0.0;  // node (i, j) is the north-east node of its south-west corner
  double best = -kUnreachable;
  for (int b = 0; b <= 1; ++b) {
    for (int a = 0; a <= 1; ++a) {
      const double d = corner_distance_m(sw + static_cast<uint32_t>(b * cx + a));
      if (d == kUnreachable) return kUnreachable;  // the corners of an admitted node are joined: none reaches T
      const double gx = origin_x_m_ + (i + a) * node_m_ - x_m, gy = origin_y_m_ + (j + b) * node_m_ - y_m;
      const double gap = std::sqrt(gx * gx + gy * gy) * (1 + 1e-12);  // rounded up: it is subtracted
      best = std::max(best, d / kOctilePerEuclid - gap);
    }
  }
  const double h = (best - node_m_ * (0.5 * std::numbers::sqrt2)) * (1 - 1e-9) - 1e-9;  // rounding margin
  return h > 0 ? h : 0.0;
}

void ObstacleHeuristic::settle_all() const {
  std::lock_guard<std::mutex> lock(mutex_);
  while (settle_one()) {
  }
  heap_bytes_.store(heap_.capacity() * sizeof(HeapEntry), std::memory_order_relaxed);
}

std::size_t ObstacleHeuristic::memory_bytes() const {
  // The arrays keep their size after construction; the heap's capacity is published after each
  // settling step, so this takes no lock (a cache measures its entries while searches settle them).
  return mask_.capacity() + settled_.size() * sizeof(std::atomic<float>) + tentative_.capacity() * sizeof(double) +
         heap_bytes_.load(std::memory_order_relaxed);
}

}  // namespace bigha
