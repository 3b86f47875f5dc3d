#pragma once
// Bi-IGHA*: a Forward IGHA* from the start and a Backward IGHA* from the goal (and goal-region
// samples), sharing one Incumbent and finding each other through near-meets (DESIGN.md section 1).
//
// Every generated vertex goes into its direction's NearMeetIndex and is looked up in the other's;
// a pair within R_LCR whose straight bridge is collision free closes a path of cost
// g_f + g_b + bridge_cost. Each direction keeps its own level. Two schedules run the same code:
// lockstep (one thread alternating one expansion each: bit-reproducible) and threads (one thread per
// direction: what the daemon uses).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "bigha/core/models/model.hpp"
#include "bigha/core/search/igha.hpp"
#include "bigha/core/search/incumbent.hpp"
#include "bigha/core/search/near_meet_index.hpp"

namespace bigha {

enum class BiPlanner : uint8_t { kForward, kBackward, kBidirectional };
enum class BiSchedule : uint8_t { kLockstep, kThreads };
enum class BiSource : uint8_t { kForwardGoal, kBackwardGoal, kNearMeet };

template <SearchModel M>
struct BiPath {
  using State = typename M::State;
  std::vector<State> states;        // start to goal, every integration step
  std::vector<uint8_t> is_bridge;   // per state: 1 if the segment ending at it is a straight bridge
  double cost = 0;                  // recomputed from the path's edges and bridges
  BiSource source = BiSource::kForwardGoal;
  State meet_forward{}, meet_backward{};
};

template <SearchModel M>
struct BiSolutionEvent {
  uint32_t sequence;
  const BiPath<M>* path;
  int level_forward, level_backward;
  uint64_t expansions_forward, expansions_backward;
  double elapsed_ms;
};

template <SearchModel M>
struct BiIghaConfig {
  static constexpr int N = M::kDim;
  BiPlanner planner = BiPlanner::kBidirectional;
  BiSchedule schedule = BiSchedule::kLockstep;
  IghaConfig search;                         // levels, hysteresis, variant, deadline, stop (both directions)
  uint64_t max_expansions_per_direction = 0; // 0 = unlimited
  uint64_t max_expansions_total = 0;         // both directions together; 0 = unlimited
  uint64_t max_vertices_total = 0;           // both directions together, split evenly; 0 = unlimited
  std::array<double, N> lcr{};               // near-meet radius per dimension
  int bridge_points = 5;                     // interior states checked along every bridge
  int goal_samples = 0;                      // extra Backward roots in the goal region
  uint64_t seed = 1;
};

template <SearchModel M>
class BiIgha {
 public:
  using State = typename M::State;
  static constexpr int N = M::kDim;
  using Path = BiPath<M>;
  using SolutionCallback = std::function<void(const BiSolutionEvent<M>&)>;

  BiIgha(const M& model, BiIghaConfig<M> config) : model_(model), cfg_(std::move(config)) {
    cfg_.search.halt = &stop_all_;  // set when the total budget is spent
    IghaConfig fc = cfg_.search, bc = cfg_.search;
    fc.max_expansions = bc.max_expansions = cfg_.max_expansions_per_direction;
    // Each direction owns its share, so that the cap needs no counter shared between the threads.
    const uint64_t directions = cfg_.planner == BiPlanner::kBidirectional ? 2 : 1;
    fc.max_vertices = bc.max_vertices = cfg_.max_vertices_total == 0 ? 0 : std::max<uint64_t>(cfg_.max_vertices_total / directions, 1);
    if (cfg_.planner != BiPlanner::kBackward)
      forward_ = std::make_unique<Igha<M>>(model_, Direction::kForward, fc, &incumbent_cost());
    if (cfg_.planner != BiPlanner::kForward)
      backward_ = std::make_unique<Igha<M>>(model_, Direction::kBackward, bc, &incumbent_cost());
    if (cfg_.planner == BiPlanner::kBidirectional) {
      index_[0] = std::make_unique<NearMeetIndex<N>>(cfg_.lcr, M::kPeriodic);
      index_[1] = std::make_unique<NearMeetIndex<N>>(cfg_.lcr, M::kPeriodic);
      forward_->set_generated_hook(&BiIgha::on_generated_forward, this);
      backward_->set_generated_hook(&BiIgha::on_generated_backward, this);
    }
    if (forward_) forward_->set_target_hook([this](uint32_t id) { return on_forward_target(id); });
    if (backward_) backward_->set_target_hook([this](uint32_t id) { return on_backward_target(id); });
  }

  void set_solution_callback(SolutionCallback cb) { on_solution_ = std::move(cb); }

  // Plans to the end (budget, deadline, stop or exhaustion). Returns whether a solution exists.
  bool run() {
    t0_ = std::chrono::steady_clock::now();
    add_roots();
    if (cfg_.schedule == BiSchedule::kLockstep || !forward_ || !backward_) {
      while (running(forward_.get()) || running(backward_.get())) {
        if (running(forward_.get())) forward_->step();
        if (running(backward_.get())) backward_->step();
        enforce_total_budget();
      }
    } else {
      auto loop = [this](Igha<M>* s) {
        while (s->step()) enforce_total_budget();
      };
      std::thread tb(loop, backward_.get());
      loop(forward_.get());
      tb.join();
    }
    elapsed_ms_ = ms_since_start();
    return std::isfinite(incumbent_.cost());
  }

  double best_cost() const { return incumbent_.cost(); }
  std::pair<double, Path> best() const { return incumbent_.snapshot(); }
  unsigned solutions() const { return incumbent_.count(); }
  const Igha<M>* forward() const { return forward_.get(); }
  const Igha<M>* backward() const { return backward_.get(); }
  double elapsed_ms() const { return elapsed_ms_; }
  uint64_t expansions_forward() const { return forward_ ? forward_->expansions() : 0; }
  uint64_t expansions_backward() const { return backward_ ? backward_->expansions() : 0; }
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

  // A straight bridge a -> b is free when every interpolated state is valid. Public for tests.
  bool bridge_free(const State& a, const State& b) const {
    const int n = std::max(0, cfg_.bridge_points);
    for (int k = 1; k <= n; ++k) {
      if (!model_.is_valid(interpolate(a, b, static_cast<double>(k) / (n + 1)))) return false;
    }
    return model_.is_valid(a) && model_.is_valid(b);
  }
  static State interpolate(const State& a, const State& b, double t) {
    State s;
    for (int i = 0; i < N; ++i) {
      s[i] = M::kPeriodic[i] ? wrap_angle(a[i] + t * angle_diff(b[i], a[i])) : a[i] + t * (b[i] - a[i]);
    }
    return s;
  }

 private:
  const std::atomic<double>& incumbent_cost() const { return incumbent_.cost_atomic(); }
  static bool running(const Igha<M>* s) { return s && !s->finished(); }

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
      std::mt19937_64 rng(cfg_.seed);
      for (int i = 0; i < cfg_.goal_samples && backward_roots_.size() < 255; ++i) {
        const State s = model_.sample_goal(rng);
        if (!model_.in_target(s, Direction::kForward) || !bridge_free(s, model_.goal())) continue;
        const uint8_t index = static_cast<uint8_t>(backward_roots_.size());
        backward_roots_.push_back(s);
        backward_->add_root(s, model_.bridge_cost(s, model_.goal()), index);
      }
    }
  }

  double ms_since_start() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  }

  // --- path assembly -------------------------------------------------------------------------

  // Appends the forward branch root..id (start first).
  void append_forward_branch(const Igha<M>& s, uint32_t id, Path& p, double& cost) const {
    const std::vector<uint32_t> ids = s.branch(id);
    p.states.push_back(s.state_of(ids.front()));
    p.is_bridge.push_back(0);
    std::vector<State> samples;
    State out;
    for (std::size_t k = 1; k < ids.size(); ++k) {
      const State parent = s.state_of(ids[k - 1]);
      const int control = s.pool()[ids[k]].control;
      cost += model_.propagate(parent, control, Direction::kForward, out);
      samples.clear();
      model_.edge_samples(parent, control, Direction::kForward, samples);
      for (const State& x : samples) {
        p.states.push_back(x);
        p.is_bridge.push_back(0);
      }
    }
  }

  // Appends the backward branch from id to its root, in the order of real time (id first), then
  // the bridge of a goal-sample root to the goal.
  void append_backward_branch(const Igha<M>& s, uint32_t id, Path& p, double& cost, bool include_first) const {
    std::vector<uint32_t> ids = s.branch(id);  // root .. id
    std::reverse(ids.begin(), ids.end());      // id .. root
    if (include_first) {
      p.states.push_back(s.state_of(ids.front()));
      p.is_bridge.push_back(0);
    }
    std::vector<State> samples;
    State out;
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      const State parent = s.state_of(ids[k + 1]);  // nearer the goal
      const int control = s.pool()[ids[k]].control;
      cost += model_.propagate(parent, control, Direction::kBackward, out);
      samples.clear();
      model_.edge_samples(parent, control, Direction::kBackward, samples);  // parent -> child, back in time
      // Real time runs child -> parent: samples reversed, the child itself already emitted.
      for (int j = static_cast<int>(samples.size()) - 2; j >= 0; --j) {
        p.states.push_back(samples[j]);
        p.is_bridge.push_back(0);
      }
      p.states.push_back(parent);
      p.is_bridge.push_back(0);
    }
    const uint8_t root = s.pool()[ids.back()].root_index;
    if (root != 0) append_bridge(backward_roots_[root], model_.goal(), p, cost);
  }

  void append_bridge(const State& from, const State& to, Path& p, double& cost) const {
    const int n = std::max(0, cfg_.bridge_points);
    for (int k = 1; k <= n + 1; ++k) {
      p.states.push_back(interpolate(from, to, static_cast<double>(k) / (n + 1)));
      p.is_bridge.push_back(1);
    }
    cost += model_.bridge_cost(from, to);
  }

  bool offer(Path&& path) {
    const double cost = path.cost;
    return incumbent_.offer(cost, std::move(path), [this](double c, const Path& accepted) {
      (void)c;
      if (on_solution_) {
        on_solution_(BiSolutionEvent<M>{sequence_++, &accepted, forward_ ? forward_->level() : 0,
                                        backward_ ? backward_->level() : 0, expansions_forward(),
                                        expansions_backward(), ms_since_start()});
      } else {
        ++sequence_;
      }
    });
  }

  bool on_forward_target(uint32_t id) {
    Path p;
    double cost = 0;
    append_forward_branch(*forward_, id, p, cost);
    p.cost = cost;
    p.source = BiSource::kForwardGoal;
    p.meet_forward = p.meet_backward = p.states.back();
    return offer(std::move(p));
  }

  bool on_backward_target(uint32_t id) {
    const State v = backward_->state_of(id);
    const double bridge = model_.bridge_cost(model_.start(), v);
    if (!(backward_->g_of(id) + bridge < incumbent_.cost())) return false;
    if (!bridge_free(model_.start(), v)) return false;
    Path p;
    double cost = 0;
    p.states.push_back(model_.start());
    p.is_bridge.push_back(0);
    append_bridge(model_.start(), v, p, cost);
    append_backward_branch(*backward_, id, p, cost, /*include_first=*/false);
    p.cost = cost;
    p.source = BiSource::kBackwardGoal;
    p.meet_forward = model_.start();
    p.meet_backward = v;
    return offer(std::move(p));
  }

  static void on_generated_forward(void* self, uint32_t id) {
    static_cast<BiIgha*>(self)->on_generated(Direction::kForward, id);
  }
  static void on_generated_backward(void* self, uint32_t id) {
    static_cast<BiIgha*>(self)->on_generated(Direction::kBackward, id);
  }

  // Near-meet: index the new vertex, then look for the cheapest bridgeable partner.
  void on_generated(Direction d, uint32_t id) {
    const int me = static_cast<int>(d);
    const Igha<M>& own = d == Direction::kForward ? *forward_ : *backward_;
    const State s = own.state_of(id);
    const double g = own.g_of(id);
    index_[me]->insert(s, g, id);
    const double best = incumbent_.cost();
    candidates_[me].clear();
    index_[1 - me]->for_each_near(s, g, best, [&](const typename NearMeetIndex<N>::Entry& e) {
      State o;
      for (int i = 0; i < N; ++i) o[i] = e.state[i];
      const double c = g + e.g + model_.bridge_cost(s, o);
      if (c < best) candidates_[me].push_back({c, e.id, o});
    });
    if (candidates_[me].empty()) return;
    auto& cands = candidates_[me];
    std::sort(cands.begin(), cands.end(), [](const auto& a, const auto& b) {
      return a.cost != b.cost ? a.cost < b.cost : a.id < b.id;
    });
    for (const auto& c : cands) {
      if (!(c.cost < incumbent_.cost())) return;
      const uint32_t fid = d == Direction::kForward ? id : c.id;
      const uint32_t bid = d == Direction::kForward ? c.id : id;
      const State fs = forward_->state_of(fid);
      const State bs = backward_->state_of(bid);
      if (!bridge_free(fs, bs)) continue;
      Path p;
      double cost = 0;
      append_forward_branch(*forward_, fid, p, cost);
      append_bridge(fs, bs, p, cost);
      append_backward_branch(*backward_, bid, p, cost, /*include_first=*/false);
      p.cost = cost;
      p.source = BiSource::kNearMeet;
      p.meet_forward = fs;
      p.meet_backward = bs;
      offer(std::move(p));
      return;
    }
  }

  const M& model_;
  BiIghaConfig<M> cfg_;
  Incumbent<Path> incumbent_;
  std::atomic<bool> stop_all_{false};
  std::unique_ptr<Igha<M>> forward_, backward_;
  std::unique_ptr<NearMeetIndex<N>> index_[2];
  struct CandidateBuf {
    double cost;
    uint32_t id;
    State state;
  };
  std::vector<CandidateBuf> candidates_[2];  // per direction's thread, reused
  std::vector<State> backward_roots_;
  SolutionCallback on_solution_;
  uint32_t sequence_ = 0;
  std::chrono::steady_clock::time_point t0_;
  double elapsed_ms_ = 0;
};

}  // namespace bigha
