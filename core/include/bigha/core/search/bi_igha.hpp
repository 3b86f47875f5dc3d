#pragma once
// Bi-IGHA*: a Forward IGHA* from the start and a Backward IGHA* from the goal (and goal-region
// samples), sharing one Incumbent and finding each other through near-meets (DESIGN.md section 1).
//
// Every generated vertex goes into its direction's NearMeetIndex and is looked up in the other's;
// a pair (u, v) within R_LCR is a candidate, ranked by g_u + g_v + the model's cost lower bound
// between them, and tried (joined: join() below) only while that rank can beat the incumbent.
// The Backward search's target is the start: a popped Backward vertex in the start region or within
// R_LCR of the start is joined to the start the same way. Only a joined path, with its true cost,
// reaches the incumbent (NearMeetMode::kExact), unless the paper's rule is asked for (kPaper).
// Each direction keeps its own level. Two schedules run the same code: lockstep (one thread
// alternating one expansion each: bit-reproducible) and threads (one thread per direction).
//
// Threads: a join on one direction's thread reads the other direction's vertex pool (the branch of
// the vertex it found in the index). That is safe: pool chunks never move, a vertex is written
// completely before the index publishes it (under the index's mutex), and of a published vertex
// only `status` changes later, which the other thread never reads. Everything else a join touches
// is its own thread's (failure cache, candidate buffer) or atomic (counters, levels, expansions).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <unordered_set>
#include <vector>

#include "bigha/core/models/connection.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/search/bi_path.hpp"
#include "bigha/core/search/igha.hpp"
#include "bigha/core/search/incumbent.hpp"
#include "bigha/core/search/join_types.hpp"
#include "bigha/core/search/near_meet_index.hpp"
#include "bigha/core/search/search_kinds.hpp"

namespace bigha {

template <SearchModel M>
struct BiSolutionEvent {
  uint32_t sequence;
  const BiPath<M>* path;
  int level_forward, level_backward;
  uint64_t expansions_forward, expansions_backward;
  uint64_t vertices_forward, vertices_backward;  // generated so far
  JoinCounts joins;                               // so far
  double elapsed_ms;
};

template <SearchModel M>
struct BiIghaConfig {
  static constexpr int N = M::kDim;
  PlannerKind planner = PlannerKind::kBidirectional;
  Schedule schedule = Schedule::kLockstep;
  IghaConfig search;                         // levels, hysteresis, variant, deadline, stop (both directions)
  uint64_t max_expansions_per_direction = 0; // 0 = unlimited
  uint64_t max_expansions_total = 0;         // both directions together; 0 = unlimited
  uint64_t max_vertices_total = 0;           // both directions together, split evenly; 0 = unlimited
  std::array<double, N> lcr{};               // near-meet radius per dimension
  NearMeetMode near_meet = NearMeetMode::kExact;
  // Exact mode: first try to join by replaying the Backward branch's controls from u itself (no
  // connection; works when the gap is small against the goal region), then connect. The model's
  // choice by default (join_by_replay_first, connection.hpp).
  bool replay_before_connect = join_by_replay_first<M>();
  int max_join_attempts_per_vertex = 4;      // joins tried per generated vertex (the cheapest-ranked first)
  int max_join_ancestors = 3;                // exact mode: also connect to this many of v's Backward ancestors
  // Join budget per direction, in integration steps (connect_work_steps, connection.hpp): a join is
  // tried only while this direction's joins have integrated fewer states than join_work_share times
  // its expansions' own (controls x steps per edge each), plus join_work_base_expansions
  // expansions' worth to begin with. A model whose connections rarely succeed and cost many
  // rollouts (the hovercraft) cannot spend the search's time on them; one whose connections are
  // cheap and mostly succeed (Reeds-Shepp) is hardly limited. Deterministic: counts, not clocks.
  double join_work_share = 0.5;
  double join_work_base_expansions = 1000;
  int goal_samples = 0;                      // extra Backward roots in the goal region
  uint64_t seed = 1;
  // End the plan when the Forward search has exhausted its search (no vertex that could beat the
  // incumbent is left at its finest level): a forward IGHA* alone would end there, and the Backward
  // one would otherwise go on to its own end (up to twice the work of a one-way search). Not the
  // other way round: a Backward search that ends first (measured on point2d problems of Berlin) can
  // leave a cheaper path that the Forward one still finds.
  bool end_when_forward_exhausts = true;
};

template <SearchModel M>
class BiIgha {
 public:
  using State = typename M::State;
  static constexpr int N = M::kDim;
  using Path = BiPath<M>;
  using SolutionCallback = std::function<void(const BiSolutionEvent<M>&)>;

  BiIgha(const M& model, BiIghaConfig<M> config) : model_(model), cfg_(std::move(config)) {
    cfg_.search.termination.driver_stop = &stop_all_;  // set when the total budget is spent
    IghaConfig fc = cfg_.search, bc = cfg_.search;
    fc.termination.max_expansions = bc.termination.max_expansions = cfg_.max_expansions_per_direction;
    // Each direction owns its share, so that the cap needs no counter shared between the threads.
    const uint64_t directions = cfg_.planner == PlannerKind::kBidirectional ? 2 : 1;
    fc.termination.max_vertices = bc.termination.max_vertices = cfg_.max_vertices_total == 0 ? 0 : std::max<uint64_t>(cfg_.max_vertices_total / directions, 1);
    if (cfg_.planner != PlannerKind::kBackward)
      forward_ = std::make_unique<Igha<M>>(model_, Direction::kForward, fc, &incumbent_cost());
    if (cfg_.planner != PlannerKind::kForward) {
      for (int i = 0; i < N; ++i) {
        if (!(cfg_.lcr[i] > 0)) throw std::invalid_argument("LCR values must be positive");
      }
      backward_ = std::make_unique<Igha<M>>(model_, Direction::kBackward, bc, &incumbent_cost());
      backward_->set_target_test(&BiIgha::is_backward_target, this);
    }
    if (cfg_.planner == PlannerKind::kBidirectional) {
      index_[0] = std::make_unique<NearMeetIndex<N>>(cfg_.lcr, M::kPeriodic);
      index_[1] = std::make_unique<NearMeetIndex<N>>(cfg_.lcr, M::kPeriodic);
      forward_->set_generated_hook(&BiIgha::on_generated_forward, this);
      backward_->set_generated_hook(&BiIgha::on_generated_backward, this);
    }
    // Integration states per expansion: every control's edge, as many states as an edge from the start has.
    std::vector<State> samples;
    model_.edge_samples(model_.start(), 0, Direction::kForward, samples);
    steps_per_expansion_ = static_cast<double>(model_.num_controls()) * static_cast<double>(std::max<std::size_t>(1, samples.size()));
    if (forward_) forward_->set_target_hook([this](uint32_t id) { return on_forward_target(id); });
    if (backward_) backward_->set_target_hook([this](uint32_t id) { return on_backward_target(id); });
  }

  void set_solution_callback(SolutionCallback cb) { on_solution_ = std::move(cb); }

  // A warm start: `path` (a drivable path from the start into the goal region, already validated by
  // the caller) becomes solution 0 when run() begins, before any expansion, and the incumbent's
  // cost, which both directions prune with, becomes `bound` (at most path.cost): from then on only
  // paths cheaper than `bound` are emitted (the replacement rule, planner.hpp). The path keeps its
  // own cost; best() returns it until a search path beats the bound.
  void set_previous(Path path, double bound) {
    previous_ = std::move(path);
    previous_bound_ = std::min(bound, previous_->cost);
  }

  // Plans to the end (budget, deadline, stop or exhaustion). Returns whether a solution exists.
  bool run() {
    t0_ = std::chrono::steady_clock::now();
    if (previous_) offer(std::move(*previous_), previous_bound_);
    previous_.reset();
    add_roots();
    if (cfg_.schedule == Schedule::kLockstep || !forward_ || !backward_) {
      while (running(forward_.get()) || running(backward_.get())) {
        if (running(forward_.get())) forward_->step();
        if (running(backward_.get())) backward_->step();
        enforce_total_budget();
        note_exhaustion(forward_.get());
        note_exhaustion(backward_.get());
      }
    } else {
      auto loop = [this](Igha<M>* s) {
        while (s->step()) enforce_total_budget();
        note_exhaustion(s);
      };
      std::thread tb(loop, backward_.get());
      loop(forward_.get());
      tb.join();
    }
    elapsed_ms_ = ms_since_start();
    return std::isfinite(incumbent_.cost());
  }

  double best_cost() const { return incumbent_.cost(); }
  // Whether a direction exhausted its search (the Forward one ends the plan: end_when_forward_exhausts).
  bool exhausted() const { return exhausted_.load(std::memory_order_relaxed); }
  std::pair<double, Path> best() const { return incumbent_.snapshot(); }
  unsigned solutions() const { return incumbent_.count(); }
  const Igha<M>* forward() const { return forward_.get(); }
  const Igha<M>* backward() const { return backward_.get(); }
  double elapsed_ms() const { return elapsed_ms_; }
  uint64_t expansions_forward() const { return forward_ ? forward_->expansions() : 0; }
  uint64_t expansions_backward() const { return backward_ ? backward_->expansions() : 0; }
  uint64_t vertices_forward() const { return forward_ ? forward_->vertices_generated() : 0; }
  uint64_t vertices_backward() const { return backward_ ? backward_->vertices_generated() : 0; }
  JoinCounts joins() const {
    JoinCounts j;
    for (const Side& s : side_) {
      j.candidates += s.candidates.load(std::memory_order_relaxed);
      j.attempts += s.attempts.load(std::memory_order_relaxed);
      j.successes += s.successes.load(std::memory_order_relaxed);
      j.cached += s.cached.load(std::memory_order_relaxed);
      j.by_replay += s.by_replay.load(std::memory_order_relaxed);
      j.over_budget += s.over_budget.load(std::memory_order_relaxed);
    }
    return j;
  }
  std::size_t bytes() const {
    std::size_t b = 0;
    if (forward_) b += forward_->bytes();
    if (backward_) b += backward_->bytes();
    for (const auto& i : index_)
      if (i) b += i->bytes();
    return b;
  }
  // States of the Backward roots (goal first, then accepted goal samples).
  const std::vector<State>& backward_roots() const { return backward_roots_; }
  // The Forward branch root..id from the exact start (replay_forward): kForwardGoal and partial paths.
  std::optional<Path> forward_path(uint32_t id) const {
    Path p;
    PathBuilder<M> b(model_, p);
    if (!replay_forward(id, b, p)) return std::nullopt;
    p.meet_forward = p.meet_backward = b.last();
    return p;
  }

 private:
  static constexpr uint32_t kStart = kNoVertex;  // "the start itself" in place of a Forward vertex id

  // Per direction, touched only by that direction's thread (the counters are read by any).
  struct Side {
    std::unordered_set<uint64_t> failed;  // (forward id, backward id) pairs whose join failed
    struct Candidate {
      double rank;
      uint32_t id;
    };
    std::vector<Candidate> buffer;
    std::atomic<uint64_t> candidates{0}, attempts{0}, successes{0}, cached{0}, by_replay{0}, over_budget{0};
    uint64_t work = 0;  // integration steps of this direction's joins (connect_work_steps)
    void bump(std::atomic<uint64_t>& c) { c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed); }
  };

  const std::atomic<double>& incumbent_cost() const { return incumbent_.cost_atomic(); }
  static bool running(const Igha<M>* s) { return s && !s->finished(); }

  // Called by the direction's own thread once it has finished.
  void note_exhaustion(const Igha<M>* s) {
    if (!s || !s->finished() || s->end_reason() != IghaEnd::kExhausted) return;
    exhausted_.store(true, std::memory_order_relaxed);
    if (cfg_.end_when_forward_exhausts && s == forward_.get() && backward_) stop_all_.store(true, std::memory_order_relaxed);
  }

  void enforce_total_budget() {
    if (!cfg_.max_expansions_total) return;
    if (expansions_forward() + expansions_backward() < cfg_.max_expansions_total) return;
    stop_all_.store(true, std::memory_order_relaxed);
    // Each direction ends itself on its next step through the shared flag.
  }

  void add_roots() {
    if (forward_) forward_->add_root(model_.start(), 0.0, 0);
    if (backward_) {
      backward_roots_.push_back(model_.goal());
      backward_->add_root(model_.goal(), 0.0, 0);
      // Goal-region samples are goal states themselves: a path may end on one, so they start at g = 0.
      std::mt19937_64 rng(cfg_.seed);
      for (int i = 0; i < cfg_.goal_samples && backward_roots_.size() < 255; ++i) {
        const State s = model_.sample_goal(rng);
        if (!model_.in_target(s, Direction::kForward) || !model_.is_valid(s)) continue;
        const uint8_t index = static_cast<uint8_t>(backward_roots_.size());
        backward_roots_.push_back(s);
        backward_->add_root(s, 0.0, index);
      }
    }
  }

  double ms_since_start() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  }

  // --- paths ---------------------------------------------------------------------------------
  // Re-integrates the Forward branch root..id from the exact start; false if a replayed edge fails
  // (possible only by rounding: the tree's states are single precision).
  bool replay_forward(uint32_t id, PathBuilder<M>& b, Path& p) const {
    b.start_at(model_.start());
    p.depth.forward = 1;
    if (id == kStart) return true;
    const std::vector<uint32_t> ids = forward_->branch(id);
    for (std::size_t k = 1; k < ids.size(); ++k) {
      if (!b.append_edge(forward_->pool()[ids[k]].control)) return false;
    }
    p.depth.forward = static_cast<uint32_t>(ids.size());
    return true;
  }

  // Drives the Backward branch id..root from the path's last state: each edge of that branch,
  // Backward from parent to child, is driven Forward from child to parent with the same control.
  bool replay_backward(uint32_t id, PathBuilder<M>& b, Path& p) const {
    const std::vector<uint32_t> ids = backward_->branch(id);  // root .. id
    for (std::size_t k = ids.size() - 1; k >= 1; --k) {
      if (!b.append_edge(backward_->pool()[ids[k]].control)) return false;
    }
    p.depth.backward = static_cast<uint32_t>(ids.size());
    return model_.in_target(b.last(), Direction::kForward);
  }

  // Joins Forward vertex fid (or the start) to Backward vertex bid; the path, if one exists that
  // could beat `best`. Exact: connect(u, v) then the Backward branch from the connection's end.
  std::optional<Path> join(uint32_t fid, uint32_t bid, double best, Side& side) const {
    const State v = backward_->state_of(bid);
    std::vector<uint32_t> targets;  // v, then its first Backward ancestors (exact mode)
    if constexpr (ConnectingModel<M>) {
      if (cfg_.near_meet == NearMeetMode::kExact && !cfg_.replay_before_connect && fid != kStart) {
        // Most exact joins fail in connect: probe it from the tree's single-precision state of u
        // first, before paying for the Forward branch's re-integration. A state a little further
        // along v's branch leaves a connection room for what v's own heading and speed would not.
        const State u_tree = forward_->state_of(fid);
        const double g_u = forward_->g_of(fid);
        uint32_t w = bid;
        for (int up = 0; up <= cfg_.max_join_ancestors && w != kNoVertex; ++up, w = backward_->pool()[w].parent) {
          // From the first target that connects on, all are kept for the exact attempt.
          if (!targets.empty() ||
              model_.connect(u_tree, backward_->state_of(w), Direction::kForward, best - g_u - backward_->g_of(w))) {
            targets.push_back(w);
          }
        }
        if (targets.empty()) return std::nullopt;
      }
    }
    Path p;
    PathBuilder<M> b(model_, p);
    if (!replay_forward(fid, b, p)) return std::nullopt;
    const State u = b.last();
    p.meet_forward = u;
    p.meet_backward = v;
    p.source = fid == kStart ? SolutionSource::kBackwardGoal : SolutionSource::kNearMeet;
    if (u == v) return replay_backward(bid, b, p) ? std::optional<Path>(std::move(p)) : std::nullopt;
    if (cfg_.near_meet == NearMeetMode::kPaper) {
      if (!bridge_free(u, v) || !b.append_bridge(v)) return std::nullopt;
      return replay_backward(bid, b, p) ? std::optional<Path>(std::move(p)) : std::nullopt;
    }
    const auto at_u = b.mark();
    if (cfg_.replay_before_connect) {
      if (replay_backward(bid, b, p)) {
        side.bump(side.by_replay);
        return p;
      }
      b.rewind(at_u);
    }
    if constexpr (ConnectingModel<M>) {
      if (targets.empty()) {  // not probed (the start, or replay first): every target
        uint32_t w = bid;
        for (int up = 0; up <= cfg_.max_join_ancestors && w != kNoVertex; ++up, w = backward_->pool()[w].parent) {
          targets.push_back(w);
        }
      }
      for (const uint32_t w : targets) {
        // What the connection may cost: the rest of the budget once both branches are paid for (the
        // replayed Backward branch costs what the tree says up to rounding; the final test is exact).
        const double room = best - p.cost - backward_->g_of(w);
        const auto c = model_.connect(u, backward_->state_of(w), Direction::kForward, room + 1e-9 * std::max(1.0, best));
        if (!c) continue;
        b.append_connection(*c);
        if (replay_backward(w, b, p)) {
          p.meet_backward = backward_->state_of(w);
          return p;
        }
        b.rewind(at_u);
      }
    }
    return std::nullopt;  // (a model without connect only joins coinciding states)
  }

  bool bridge_free(const State& a, const State& b) const {
    if constexpr (requires { model_.straight_line_free(a, b); }) {
      return model_.straight_line_free(a, b);
    } else {
      return model_.is_valid(a) && model_.is_valid(b);
    }
  }

  // Offers a path to the incumbent at its own cost, or (a warm start) at a lower pruning bound.
  bool offer(Path&& path) {
    const double cost = path.cost;
    return offer(std::move(path), cost);
  }
  bool offer(Path&& path, double cost) {
    return incumbent_.offer(cost, std::move(path), [this](double, const Path& accepted) {
      const uint32_t seq = sequence_++;
      if (!on_solution_) return;
      on_solution_(BiSolutionEvent<M>{seq, &accepted, forward_ ? forward_->level() : 0, backward_ ? backward_->level() : 0,
                                      expansions_forward(), expansions_backward(), vertices_forward(),
                                      vertices_backward(), joins(), ms_since_start()});
    });
  }

  // Tries one pair once: a failure (or a path that cannot beat the incumbent, which only falls) is
  // remembered, so the pair is not tried again; new vertices make new pairs.
  bool try_join(uint32_t fid, uint32_t bid, Side& side, const Igha<M>& own) {
    const uint64_t key = (static_cast<uint64_t>(fid) << 32) | bid;
    if (side.failed.count(key)) {
      side.bump(side.cached);
      return false;
    }
    if (!join_budget_left(side, own)) {
      side.bump(side.over_budget);
      return false;
    }
    side.bump(side.attempts);
    const double best = incumbent_.cost();
    const uint64_t work_before = connect_work_steps;
    std::optional<Path> p = join(fid, bid, best, side);
    side.work += connect_work_steps - work_before;
    if (p) side.bump(side.successes);
    if (!p || !(p->cost < best)) {
      side.failed.insert(key);
      return false;
    }
    return offer(std::move(*p));
  }

  bool join_budget_left(const Side& side, const Igha<M>& own) const {
    const double budget =
        (cfg_.join_work_base_expansions + cfg_.join_work_share * static_cast<double>(own.expansions())) * steps_per_expansion_;
    return static_cast<double>(side.work) < budget;
  }

  bool on_forward_target(uint32_t id) {
    std::optional<Path> p = forward_path(id);
    if (!p || !model_.in_target(p->states.back(), Direction::kForward)) return false;
    return offer(std::move(*p));
  }

  // The start region, or close enough to the start for a near-meet with it.
  static bool is_backward_target(const void* self, const State& s) {
    const BiIgha& bi = *static_cast<const BiIgha*>(self);
    if (bi.model_.in_target(s, Direction::kBackward)) return true;
    const State& start = bi.model_.start();
    for (int i = 0; i < N; ++i) {
      const double d = M::kPeriodic[i] ? std::abs(angle_diff(s[i], start[i])) : std::abs(s[i] - start[i]);
      if (!(d < bi.cfg_.lcr[i])) return false;
    }
    return true;
  }

  bool on_backward_target(uint32_t id) {
    Side& side = side_[static_cast<int>(Direction::kBackward)];
    side.bump(side.candidates);
    return try_join(kStart, id, side, *backward_);
  }

  static void on_generated_forward(void* self, uint32_t id) {
    static_cast<BiIgha*>(self)->on_generated(Direction::kForward, id);
  }
  static void on_generated_backward(void* self, uint32_t id) {
    static_cast<BiIgha*>(self)->on_generated(Direction::kBackward, id);
  }

  // Near-meet: index the new vertex, then try its partners, cheapest rank first, while they can
  // beat the incumbent.
  void on_generated(Direction d, uint32_t id) {
    const int me = static_cast<int>(d);
    Side& side = side_[me];
    const Igha<M>& own = d == Direction::kForward ? *forward_ : *backward_;
    const State s = own.state_of(id);
    const double g = own.g_of(id);
    index_[me]->insert(s, g, id);
    if (!join_budget_left(side, own)) {  // nothing could be tried: save the look-up
      side.bump(side.over_budget);
      return;
    }
    const double best = incumbent_.cost();
    auto& cands = side.buffer;
    cands.clear();
    index_[1 - me]->for_each_near(s, g, best, [&](const typename NearMeetIndex<N>::Entry& e) {
      State o;
      for (int i = 0; i < N; ++i) o[i] = e.state[i];
      const double rank = g + e.g + (d == Direction::kForward ? model_.cost_lower_bound(s, o) : model_.cost_lower_bound(o, s));
      if (rank < best) cands.push_back({rank, e.id});
    });
    if (cands.empty()) return;
    // Only the first few are ever tried: order those (a look-up can return hundreds of candidates,
    // e.g. the hovercraft's near rest), then the rest only if every one of them was a cached failure.
    const auto by_rank = [](const auto& a, const auto& b) { return a.rank != b.rank ? a.rank < b.rank : a.id < b.id; };
    const std::size_t head = std::min<std::size_t>(cands.size(), 4 * static_cast<std::size_t>(cfg_.max_join_attempts_per_vertex));
    std::partial_sort(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(head), cands.end(), by_rank);
    int tried = 0;
    for (std::size_t k = 0; k < cands.size(); ++k) {
      if (k == head) std::sort(cands.begin() + static_cast<std::ptrdiff_t>(head), cands.end(), by_rank);
      const auto& c = cands[k];
      if (!(c.rank < incumbent_.cost()) || tried >= cfg_.max_join_attempts_per_vertex) return;
      uint32_t fid = d == Direction::kForward ? id : c.id;
      const uint32_t bid = d == Direction::kForward ? c.id : id;
      if (forward_->pool()[fid].parent == kNoVertex) fid = kStart;  // the Forward root is the start
      side.bump(side.candidates);
      const uint64_t attempts_before = side.attempts.load(std::memory_order_relaxed);
      if (try_join(fid, bid, side, own)) return;
      tried += side.attempts.load(std::memory_order_relaxed) != attempts_before;
    }
  }

  const M& model_;
  BiIghaConfig<M> cfg_;
  Incumbent<Path> incumbent_;
  std::atomic<bool> stop_all_{false};  // the total budget is spent, or a direction is exhausted
  std::atomic<bool> exhausted_{false};
  std::unique_ptr<Igha<M>> forward_, backward_;
  std::unique_ptr<NearMeetIndex<N>> index_[2];
  Side side_[2];
  std::vector<State> backward_roots_;
  double steps_per_expansion_ = 1;
  SolutionCallback on_solution_;
  std::optional<Path> previous_;  // set_previous(): offered when run() begins
  double previous_bound_ = 0;
  uint32_t sequence_ = 0;  // changed under the incumbent's lock only
  std::chrono::steady_clock::time_point t0_;
  double elapsed_ms_ = 0;
};

}  // namespace bigha
