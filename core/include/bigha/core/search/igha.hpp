#pragma once
// IGHA*: Incremental Generalized Hybrid A*, one search direction (DESIGN.md section 1).
//
// A tree is grown by integrating the model's controls. The state space is hashed at a hierarchy of
// resolutions R_l = R_0 / division_factor^l. At the current level a successor whose cell already
// holds a cheaper vertex is frozen (kept, not pruned); otherwise it becomes the cell's dominant
// vertex and is active. Active vertices are expanded in f = g + h order. An iteration ends when the
// queue is empty, when its best f is no better than the incumbent (branch and bound), when a target
// vertex is popped (an anytime solution), or when Shift decides to drop to a coarser level (after
// more than H pops of vertices that were novel at a coarser level). Between iterations Bound drops
// vertices with f >= incumbent, Project re-hashes the vertices at the new level and Activate wakes,
// per cell, the cheapest frozen vertex that no registered vertex beats.
//
// The search is steppable: step() expands at most one vertex, so two directions can be interleaved
// deterministically (lockstep) or run on their own threads.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bigha/core/angles.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/search/cell_map.hpp"
#include "bigha/core/search/igha_config.hpp"
#include "bigha/core/search/levels.hpp"
#include "bigha/core/search/vertex_cell_map.hpp"
#include "bigha/core/search/vertex_pool.hpp"

namespace bigha {

template <SearchModel M>
class Igha {
 public:
  using State = typename M::State;
  static constexpr int N = M::kDim;
  // Called when a target vertex is popped: the caller turns it into a path and offers it to the
  // incumbent, returning whether it became the new incumbent. If not (e.g. the Backward search's
  // bridge to the start is blocked), the vertex is expanded like any other.
  using TargetHook = std::function<bool(uint32_t id)>;
  // Called for every stored successor (active or frozen): the near-meet hook.
  using GeneratedHook = void (*)(void* context, uint32_t id);
  // Replaces the model's in_target(s, direction) as the test that makes a popped vertex a candidate
  // solution (Bi-IGHA*: a Backward vertex the start may be joined to).
  using TargetTest = bool (*)(const void* context, const State& s);

  Igha(const M& model, Direction direction, IghaConfig config, const std::atomic<double>* incumbent_cost)
      : model_(model), dir_(direction), cfg_(std::move(config)), incumbent_(incumbent_cost) {
    if (cfg_.num_levels < 1 || cfg_.num_levels > kMaxLevels) throw std::invalid_argument("num_levels must be in [1, 16]");
    if (!(cfg_.division_factor > 1.0)) throw std::invalid_argument("division_factor must be > 1");
    std::array<double, N> base = model_.level0_cell();
    if (!cfg_.level0_cell.empty()) {
      if (cfg_.level0_cell.size() != static_cast<std::size_t>(N)) {
        throw std::invalid_argument("level0_cell needs " + std::to_string(N) + " values");
      }
      std::copy(cfg_.level0_cell.begin(), cfg_.level0_cell.end(), base.begin());
    }
    for (double b : base)
      if (!(b > 0) || !std::isfinite(b)) throw std::invalid_argument("level0_cell values must be positive");
    inv_cell_.resize(cfg_.num_levels + 1);
    for (int l = 0; l <= cfg_.num_levels; ++l)
      for (int i = 0; i < N; ++i) inv_cell_[l][i] = std::pow(cfg_.division_factor, l) / base[i];
    dominance_.resize(cfg_.num_levels);
    expansions_per_level_.assign(cfg_.num_levels, 0);
    if (cfg_.variant == IghaVariant::kHybridAStar) {
      if (cfg_.fixed_level < 0 || cfg_.fixed_level >= cfg_.num_levels)
        throw std::invalid_argument("fixed_level must be a level in [0, num_levels)");
      level_ = cfg_.fixed_level;
    }
  }

  void set_target_hook(TargetHook hook) { on_target_ = std::move(hook); }
  void set_generated_hook(GeneratedHook hook, void* context) {
    on_generated_ = hook;
    generated_ctx_ = context;
  }
  void set_target_test(TargetTest test, const void* context) {
    target_test_ = test;
    target_ctx_ = context;
  }

  // Adds a root (the start, or the goal and goal-region samples for the Backward search).
  void add_root(const State& s, double g = 0.0, uint8_t root_index = 0) {
    roots_.push_back({s, g, root_index});
    insert_root(roots_.back());
  }

  // Expands at most one vertex. Returns false once the search has finished.
  bool step() {
    if (end_ != IghaEnd::kRunning) return false;
    const IghaEnd must_end =
        cfg_.termination.reason(expansions_.load(std::memory_order_relaxed), pool_.size(), (++steps_ & 31) == 0);
    if (must_end != IghaEnd::kRunning) return finish(must_end);

    uint32_t id = kNoVertex;
    while (end_ == IghaEnd::kRunning) {
      if (heap_.empty()) {
        end_iteration(level_ + 1);
        continue;
      }
      const HeapEntry top = heap_.front();
      if (pool_[top.id].status != VertexStatus::kActive) {  // demoted while queued: already frozen
        pop_heap();
        continue;
      }
      if (top.f >= incumbent_cost()) {
        end_iteration(level_ + 1);
        continue;
      }
      id = top.id;
      break;
    }
    if (end_ != IghaEnd::kRunning) return false;

    Vertex<N>& v = pool_[id];
    const State s = state_of(id);
    if (is_target(s) && on_target_ && on_target_(id)) {
      // A new incumbent: the iteration ends and the search goes on one level finer.
      pop_heap();
      v.status = VertexStatus::kTarget;
      solutions_.push_back({incumbent_cost(), expansions_.load(std::memory_order_relaxed), level_});
      end_iteration(level_ + 1);
      return end_ == IghaEnd::kRunning;
    }
    if (cfg_.variant == IghaVariant::kIgha && cfg_.hysteresis >= 0 && v.novel_level < level_ &&
        ++shift_count_ > cfg_.hysteresis) {
      // Shift: drop to the level where this vertex was novel. It stays queued (it is not lost).
      end_iteration(v.novel_level);
      return end_ == IghaEnd::kRunning;
    }
    pop_heap();
    expand(id, s);
    return true;
  }

  // Runs until finished; returns how it ended.
  IghaEnd run() {
    while (step()) {
    }
    return end_;
  }
  // Ends the search from outside (e.g. the other direction or a total budget).
  void finish_externally() { finish(IghaEnd::kExternal); }

  bool finished() const { return end_ != IghaEnd::kRunning; }
  IghaEnd end_reason() const { return end_; }
  Direction direction() const { return dir_; }
  const M& model() const { return model_; }
  int level() const { return level_atomic_.load(std::memory_order_relaxed); }
  uint64_t expansions() const { return expansions_.load(std::memory_order_relaxed); }
  uint64_t iterations() const { return iterations_; }
  const std::vector<uint64_t>& expansions_per_level() const { return expansions_per_level_; }
  const std::vector<SolutionRecord>& solutions() const { return solutions_; }
  const std::vector<uint32_t>& expansion_order() const { return expansion_order_; }
  const VertexPool<N>& pool() const { return pool_; }
  uint32_t num_vertices() const { return pool_.size(); }
  // Vertices generated so far (roots included); readable from any thread.
  uint64_t vertices_generated() const { return generated_.load(std::memory_order_relaxed); }
  std::size_t open_size() const { return heap_.size(); }

  // The state of a vertex as doubles, angles re-wrapped after the float round trip. Safe to call
  // from the other direction's thread for a vertex published through the near-meet index.
  State state_of(uint32_t id) const { return widen(pool_[id].state); }
  double g_of(uint32_t id) const { return pool_[id].g; }
  // Vertex ids from the root to id.
  std::vector<uint32_t> branch(uint32_t id) const {
    std::vector<uint32_t> out;
    for (uint32_t v = id; v != kNoVertex; v = pool_[v].parent) out.push_back(v);
    std::reverse(out.begin(), out.end());
    return out;
  }

  // Bytes held by the search's own structures (pool, queue, cell maps), for memory per vertex.
  std::size_t bytes() const {
    std::size_t b = pool_.bytes() + heap_.capacity() * sizeof(HeapEntry) + frozen_.capacity() * sizeof(uint32_t) +
                    dedupe_.bytes() + expansion_order_.capacity() * sizeof(uint32_t);
    for (const auto& m : dominance_) b += m.bytes();
    return b;
  }

  CellKey<N> cell_of(const State& s, int level) const {
    CellKey<N> k;
    for (int i = 0; i < N; ++i) {
      const double x = M::kPeriodic[i] ? s[i] + kPi : s[i];
      k[i] = floor_to_int32(x * inv_cell_[level][i]);
    }
    return k;
  }

 private:
  struct HeapEntry {
    double f;
    float g;
    uint32_t id;
  };
  // Lowest f first; among equal f the deeper vertex (larger g), then the older one (smaller id).
  static bool heap_less(const HeapEntry& a, const HeapEntry& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.id > b.id;
  }
  struct Root {
    State state;
    double g;
    uint8_t index;
  };

  // The cost of the best solution known to either direction (the paper's c*); infinity before one.
  double incumbent_cost() const { return incumbent_ ? incumbent_->load(std::memory_order_acquire) : kInf; }
  bool is_target(const State& s) const { return target_test_ ? target_test_(target_ctx_, s) : model_.in_target(s, dir_); }
  // Only this direction's thread adds vertices: a load and a store, no atomic read-modify-write.
  void count_generated() { generated_.store(generated_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
  bool finish(IghaEnd why) {
    if (end_ == IghaEnd::kRunning) end_ = why;
    return false;
  }
  void push_active(uint32_t id) {
    const Vertex<N>& v = pool_[id];
    heap_.push_back({v.g + v.h, static_cast<float>(v.g), id});
    std::push_heap(heap_.begin(), heap_.end(), heap_less);
  }
  void pop_heap() {
    std::pop_heap(heap_.begin(), heap_.end(), heap_less);
    heap_.pop_back();
  }
  static std::array<float, N> to_float(const State& s) {
    std::array<float, N> f;
    for (int i = 0; i < N; ++i) f[i] = static_cast<float>(s[i]);
    return f;
  }
  // A stored (float) state as doubles, angles re-wrapped: what state_of() gives for the vertex.
  static State widen(const std::array<float, N>& f) {
    State s;
    for (int i = 0; i < N; ++i) {
      s[i] = f[i];
      if (M::kPeriodic[i]) {
        if (s[i] >= kPi) s[i] -= kTwoPi;
        if (s[i] < -kPi) s[i] += kTwoPi;
      }
    }
    return s;
  }
  // widen(fs) for a vertex about to be stored, kept out of line on purpose: inlined next to the
  // to_float() that made fs, GCC 12's SLP vectorizer (-O3) folded the float -> double round trip of
  // the non-periodic dimensions away, using the double state itself; a key's float-rounding exception
  // then went unseen and the dedupe map missed a vertex.
  [[gnu::noinline]] static State stored_state(const std::array<float, N>& fs) { return widen(fs); }
  // The cell maps recompute a stored vertex's key from its state (vertex_cell_map.hpp).
  struct KeyOf {
    const Igha* search;
    int level;
    CellKey<N> operator()(uint32_t id) const { return search->cell_of(search->state_of(id), level); }
    void prefetch(uint32_t id) const { __builtin_prefetch(&search->pool_[id]); }
  };
  KeyOf key_of(int level) const { return {this, level}; }
  static constexpr uint32_t kNone = VertexCellMap<N>::kNone;
  // For a key computed from the vertex's own stored state (Project, Activate): never an exception.
  static constexpr auto kStoredKey = [] { return true; };
  static_assert(VertexPool<N>::kMaxVertices - 1 <= VertexCellMap<N>::kMaxId, "every vertex id fits a cell map's slot");

  void insert_root(const Root& r) {
    const std::array<float, N> fs = to_float(r.state);
    Vertex<N> v{r.g, fs, static_cast<float>(model_.heuristic(r.state, dir_)), kNoVertex, 0,
                VertexStatus::kActive, static_cast<uint8_t>(level_), r.index};
    const uint32_t id = pool_.add(v);
    count_generated();
    const State stored = stored_state(fs);
    const CellKey<N> key = cell_of(r.state, level_);
    const bool plain = same_cell<N>(key, cell_of(stored, level_));
    VertexCellMap<N>& dom = dominance_[level_];
    const auto e = dom.find_or_insert(key, id, [&] { return plain; }, key_of(level_));
    if (e.id == kNone || r.g < pool_[e.id].g) {
      if (e.id != kNone) {
        if (pool_[e.id].status == VertexStatus::kActive) demote(e.id);
        dom.set(e.slot, key, id, plain);
      }
      push_active(id);
    } else {
      pool_[id].status = VertexStatus::kFrozen;
      frozen_.push_back(id);
    }
    if (cfg_.dedupe) {
      const CellKey<N> dkey = cell_of(r.state, cfg_.num_levels);
      const bool dplain = same_cell<N>(dkey, cell_of(stored, cfg_.num_levels));
      const auto d = dedupe_.find_or_insert(dkey, id, [&] { return dplain; }, key_of(cfg_.num_levels));
      if (d.id != kNone && r.g < pool_[d.id].g) dedupe_.set(d.slot, dkey, id, dplain);
    }
    if (on_generated_) on_generated_(generated_ctx_, id);
  }

  void demote(uint32_t id) {
    pool_[id].status = VertexStatus::kFrozen;
    frozen_.push_back(id);
  }

  void expand(uint32_t id, const State& s) {
    Vertex<N>& v = pool_[id];
    v.status = VertexStatus::kExpanded;
    expansions_.fetch_add(1, std::memory_order_relaxed);
    ++expansions_per_level_[level_];
    if (cfg_.record_expansions) expansion_order_.push_back(id);
    const double g_parent = v.g;
    const int controls = model_.num_controls();
    State out;
    for (int c = 0; c < controls; ++c) {
      const double cost = model_.propagate(s, c, dir_, out);
      if (!(cost < kInf)) continue;
      // The cell look-ups below mostly miss the cache: start fetching while the heuristic runs.
      CellKey<N> dedupe_key{};
      if (cfg_.dedupe) {
        dedupe_key = cell_of(out, cfg_.num_levels);
        dedupe_.prefetch(dedupe_key);
      }
      const double g = g_parent + cost;
      const double h = model_.heuristic(out, dir_);
      if (g + h >= incumbent_cost()) continue;  // branch and bound: it could never improve the incumbent
      const std::array<float, N> fs = to_float(out);
      const State stored = stored_state(fs);  // the state the vertex will have: what the cell maps key it by
      if (cfg_.dedupe) {
        const uint32_t next_id = pool_.size();
        const auto plain = [&] { return same_cell<N>(dedupe_key, cell_of(stored, cfg_.num_levels)); };
        const auto d = dedupe_.find_or_insert(dedupe_key, next_id, plain, key_of(cfg_.num_levels));
        if (d.id != kNone) {
          if (pool_[d.id].g <= g) continue;
          dedupe_.set(d.slot, dedupe_key, next_id, plain());
        }
      }
      add_successor(out, fs, stored, g, h, id, static_cast<uint8_t>(c));
    }
  }

  // s: the successor's state as integrated; fs and stored: as the vertex keeps it (float) and gives it back.
  void add_successor(const State& s, const std::array<float, N>& fs, const State& stored, double g, double h,
                     uint32_t parent, uint8_t control) {
    const uint32_t id = pool_.add(Vertex<N>{g, fs, static_cast<float>(h), parent, control,
                                            VertexStatus::kFrozen, static_cast<uint8_t>(level_),
                                            pool_[parent].root_index});
    count_generated();
    Vertex<N>& v = pool_[id];
    if (cfg_.hysteresis >= 0 && cfg_.variant == IghaVariant::kIgha) {
      // Novel at a coarser level: record it there (the coarsest such level) for Shift.
      for (int l = 0; l < level_; ++l) {
        const CellKey<N> key = cell_of(s, l);
        const auto plain = [&] { return same_cell<N>(key, cell_of(stored, l)); };
        const auto e = dominance_[l].find_or_insert(key, id, plain, key_of(l));
        if (e.id == kNone || g < pool_[e.id].g) {
          if (e.id != kNone) dominance_[l].set(e.slot, key, id, plain());
          v.novel_level = static_cast<uint8_t>(l);
          break;
        }
      }
    }
    const CellKey<N> key = cell_of(s, level_);
    const auto plain = [&] { return same_cell<N>(key, cell_of(stored, level_)); };
    VertexCellMap<N>& dom = dominance_[level_];
    const auto e = dom.find_or_insert(key, id, plain, key_of(level_));
    if (e.id == kNone || g < pool_[e.id].g) {
      if (e.id != kNone) {
        if (pool_[e.id].status == VertexStatus::kActive) demote(e.id);
        dom.set(e.slot, key, id, plain());
      }
      v.status = VertexStatus::kActive;
      push_active(id);
    } else {
      frozen_.push_back(id);
    }
    if (on_generated_) on_generated_(generated_ctx_, id);
  }

  // Bound, Project and Activate, then continue at `next_level` (clamped to the hierarchy).
  void end_iteration(int next_level) {
    ++iterations_;
    shift_count_ = 0;
    if (cfg_.variant == IghaVariant::kHybridAStar) {
      finish(IghaEnd::kExhausted);  // one level, one pass: no frozen vertex is ever revisited
      return;
    }
    if (cfg_.variant == IghaVariant::kRestartPerLevel) {
      restart_at(level_ + 1);
      return;
    }
    // The open queue's vertices join the frozen set; Bound drops what cannot improve the incumbent.
    for (const HeapEntry& e : heap_) {
      if (pool_[e.id].status == VertexStatus::kActive) demote(e.id);
    }
    heap_.clear();
    if (!bound_frozen(incumbent_cost())) {
      finish(IghaEnd::kStopped);
      return;
    }

    for (int l = std::clamp(next_level, 0, cfg_.num_levels - 1);; ++l) {
      set_level(l);
      if (!project() || !activate()) {
        finish(IghaEnd::kStopped);
        return;
      }
      if (!heap_.empty()) return;
      if (l == cfg_.num_levels - 1) {
        finish(IghaEnd::kExhausted);
        return;
      }
    }
  }

  // Bound: drops the frozen vertices that cannot improve the incumbent (g + h >= c*). Returns false
  // when stopped.
  bool bound_frozen(double c_star) {
    std::vector<uint32_t> kept;
    kept.reserve(frozen_.size());
    for (uint32_t id : frozen_) {
      if (stop_requested(id)) return false;
      Vertex<N>& v = pool_[id];
      if (v.status != VertexStatus::kFrozen) continue;  // stale entry (re-activated and expanded since)
      if (static_cast<double>(v.g) + v.h >= c_star) {
        v.status = VertexStatus::kPruned;
        continue;
      }
      v.status = VertexStatus::kPruned;  // marks "already in kept"; restored below
      kept.push_back(id);
    }
    for (uint32_t id : kept) pool_[id].status = VertexStatus::kFrozen;
    frozen_.swap(kept);
    return true;
  }

  // A stop request is honoured inside these linear passes too, so it takes effect within about a
  // millisecond even on large trees. Returns false when stopped.
  bool stop_requested(uint32_t i) const { return (i & 4095) == 0 && cfg_.termination.stop_requested(); }

  // Project: every expanded (or target) vertex registers its cost in its cell at the new level.
  // Returns false when stopped.
  bool project() {
    VertexCellMap<N>& dom = dominance_[level_];
    for (uint32_t id = 0; id < pool_.size(); ++id) {
      if (stop_requested(id)) return false;
      const Vertex<N>& v = pool_[id];
      if (v.status != VertexStatus::kExpanded && v.status != VertexStatus::kTarget) continue;
      const CellKey<N> key = cell_of(state_of(id), level_);
      const auto e = dom.find_or_insert(key, id, kStoredKey, key_of(level_));
      if (e.id != kNone && v.g < pool_[e.id].g) dom.set(e.slot, key, id, true);
    }
    return true;
  }

  // Activate: per cell, the cheapest frozen vertex (ties: the older one) becomes active unless a
  // registered vertex of lower cost holds the cell. Returns false when stopped.
  bool activate() {
    VertexCellMap<N>& dom = dominance_[level_];
    VertexCellMap<N> cheapest(frozen_.size());
    const auto key_here = key_of(level_);
    for (uint32_t id : frozen_) {
      if (stop_requested(id)) return false;
      const Vertex<N>& v = pool_[id];
      const CellKey<N> key = cell_of(state_of(id), level_);
      const auto e = cheapest.find_or_insert(key, id, kStoredKey, key_here);
      if (e.id != kNone && (v.g < pool_[e.id].g || (v.g == pool_[e.id].g && id < e.id))) cheapest.set(e.slot, key, id, true);
    }
    // Activate it unless a registered vertex of lower cost holds the cell.
    std::vector<uint32_t> still_frozen;
    still_frozen.reserve(frozen_.size());
    for (uint32_t id : frozen_) {
      Vertex<N>& v = pool_[id];
      v.novel_level = static_cast<uint8_t>(level_);
      const CellKey<N> key = cell_of(state_of(id), level_);
      if (cheapest.find(key, key_here) == id) {
        const auto e = dom.find_or_insert(key, id, kStoredKey, key_here);
        if (e.id == kNone || v.g <= pool_[e.id].g) {
          if (e.id != kNone) dom.set(e.slot, key, id, true);
          v.status = VertexStatus::kActive;
          push_active(id);
          continue;
        }
      }
      still_frozen.push_back(id);
    }
    frozen_.swap(still_frozen);
    return true;
  }

  void restart_at(int level) {
    if (level >= cfg_.num_levels) {
      finish(IghaEnd::kExhausted);
      return;
    }
    pool_.clear();
    heap_.clear();
    frozen_.clear();
    for (auto& m : dominance_) m.reset();
    dedupe_.reset();
    set_level(level);
    for (const Root& r : roots_) insert_root(r);
  }

  void set_level(int l) {
    level_ = l;
    level_atomic_.store(l, std::memory_order_relaxed);
  }

  static constexpr double kInf = std::numeric_limits<double>::infinity();

  const M& model_;
  Direction dir_;
  IghaConfig cfg_;
  const std::atomic<double>* incumbent_;
  TargetHook on_target_;
  GeneratedHook on_generated_ = nullptr;
  void* generated_ctx_ = nullptr;
  TargetTest target_test_ = nullptr;
  const void* target_ctx_ = nullptr;

  std::vector<std::array<double, N>> inv_cell_;  // 1 / cell edge per level and dimension
  VertexPool<N> pool_;
  std::vector<HeapEntry> heap_;
  std::vector<uint32_t> frozen_;                 // ids with status kFrozen (may hold stale entries)
  std::vector<VertexCellMap<N>> dominance_;  // per level: the cheapest registered vertex per cell
  VertexCellMap<N> dedupe_;                  // one level finer than the finest: near-duplicate filter
  std::vector<Root> roots_;

  int level_ = 0;
  std::atomic<int> level_atomic_{0};
  int shift_count_ = 0;
  uint64_t steps_ = 0;
  uint64_t iterations_ = 0;
  std::atomic<uint64_t> expansions_{0};
  std::atomic<uint64_t> generated_{0};
  std::vector<uint64_t> expansions_per_level_;
  std::vector<SolutionRecord> solutions_;
  std::vector<uint32_t> expansion_order_;
  IghaEnd end_ = IghaEnd::kRunning;
};

}  // namespace bigha
