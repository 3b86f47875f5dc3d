#pragma once
// A minimal 8-connected lattice model over a boolean grid, for testing the search's invariants
// independently of the vehicle models. Cells are 1 m; moves go to the 8 neighbouring cell centres.
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <string_view>
#include <vector>

#include "bigha/core/models/model.hpp"

namespace bigha::testing {

class LatticeModel {
 public:
  using State = std::array<double, 2>;
  static constexpr int kDim = 2;
  static constexpr std::string_view kName = "lattice";
  static constexpr std::array<bool, 2> kPeriodic = {false, false};

  // blocked[r * width + c]; start/goal are cell centres (c + 0.5, r + 0.5).
  LatticeModel(int width, int height, std::vector<bool> blocked, State start, State goal, double goal_radius = 0.1)
      : w_(width), h_(height), blocked_(std::move(blocked)), start_(start), goal_(goal), radius_(goal_radius) {}

  int num_controls() const { return 8; }
  double propagate(const State& s, int control, Direction d, State& out) const {
    // Backward gives the predecessor s - d_c, from which move c reaches s (the SearchModel contract).
    const double sign = d == Direction::kForward ? 1.0 : -1.0;
    out = {s[0] + sign * kDx[control], s[1] + sign * kDy[control]};
    if (!free_at(out[0], out[1])) return kInf;
    // Diagonal moves must not cut blocked corners (the same two cells in either direction).
    const State& from = d == Direction::kForward ? s : out;
    if (kDx[control] != 0 && kDy[control] != 0 &&
        (!free_at(from[0] + kDx[control], from[1]) || !free_at(from[0], from[1] + kDy[control])))
      return kInf;
    return std::hypot(kDx[control], kDy[control]);
  }
  void edge_samples(const State& s, int control, Direction d, std::vector<State>& samples) const {
    State out;
    propagate(s, control, d, out);
    samples.push_back(out);
  }
  double heuristic(const State& s, Direction d) const {
    const State& t = d == Direction::kForward ? goal_ : start_;
    const double dx = std::abs(s[0] - t[0]), dy = std::abs(s[1] - t[1]);
    const double octile = std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy);
    return std::max(0.0, octile - radius_);
  }
  bool in_target(const State& s, Direction d) const {
    const State& t = d == Direction::kForward ? goal_ : start_;
    return std::hypot(s[0] - t[0], s[1] - t[1]) <= radius_;
  }
  State sample_goal(std::mt19937_64&) const { return goal_; }
  bool is_valid(const State& s) const { return free_at(s[0], s[1]); }
  double cost_lower_bound(const State& a, const State& b) const { return std::hypot(a[0] - b[0], a[1] - b[1]); }
  State start() const { return start_; }
  State goal() const { return goal_; }
  std::array<double, 2> level0_cell() const { return {8.0, 8.0}; }

  bool free_at(double x, double y) const {
    const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
    return c >= 0 && r >= 0 && c < w_ && r < h_ && !blocked_[static_cast<std::size_t>(r) * w_ + c];
  }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  int w_, h_;
  std::vector<bool> blocked_;
  State start_, goal_;
  double radius_;
};

static_assert(SearchModel<LatticeModel>);

// A random lattice world: blocked cells with the given percentage, start and goal at free cell
// centres.
struct LatticeProblem {
  int w, h;
  std::vector<bool> blocked;
  LatticeModel::State start, goal;
};

inline LatticeProblem random_lattice_problem(uint64_t seed, int w, int h, int blocked_percent) {
  std::mt19937_64 rng(seed);
  LatticeProblem p{w, h, std::vector<bool>(static_cast<std::size_t>(w) * h), {}, {}};
  for (std::size_t i = 0; i < p.blocked.size(); ++i) p.blocked[i] = static_cast<int>(rng() % 100) < blocked_percent;
  auto free_cell = [&]() {
    while (true) {
      const int c = static_cast<int>(rng() % w), r = static_cast<int>(rng() % h);
      if (!p.blocked[static_cast<std::size_t>(r) * w + c]) return LatticeModel::State{c + 0.5, r + 0.5};
    }
  };
  p.start = free_cell();
  p.goal = free_cell();
  return p;
}

// The exact optimum: Dijkstra over the same moves and corner rule as LatticeModel.
inline double lattice_dijkstra(const LatticeModel& m) {
  using State = LatticeModel::State;
  std::vector<double> dist(static_cast<std::size_t>(m.width()) * m.height(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  auto idx = [&](const State& s) { return static_cast<int>(s[1]) * m.width() + static_cast<int>(s[0]); };
  dist[idx(m.start())] = 0;
  q.push({0, idx(m.start())});
  while (!q.empty()) {
    auto [d, i] = q.top();
    q.pop();
    if (d > dist[i]) continue;
    const State s{i % m.width() + 0.5, i / m.width() + 0.5};
    if (m.in_target(s, Direction::kForward)) return d;
    for (int c = 0; c < 8; ++c) {
      State out;
      const double w = m.propagate(s, c, Direction::kForward, out);
      if (w < 1e18 && d + w < dist[idx(out)]) {
        dist[idx(out)] = d + w;
        q.push({d + w, idx(out)});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace bigha::testing
