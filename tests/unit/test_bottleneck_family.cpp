// The paper's bottleneck family P_k (Definition "Bottleneck Family", Corollary "Structural
// Separation"): k sequential bottlenecks; at each, the vertex that dominates the bottleneck's cell
// leads into M dead-end vertices, while the vertex it freezes is the only way on. Forward-only IGHA*
// must exhaust the dead ends before a finer level separates the two, so its expansions grow with M;
// Bi-IGHA*'s backward search comes through the bottlenecks from the other side and near-meets the
// frozen vertex, so its expansions to the first solution do not depend on M.
#include <gtest/gtest.h>

#include <map>

#include "bigha/core/search/bi_igha.hpp"

namespace bigha {
namespace {

// An explicit directed graph embedded in the plane: a node's state is its position. Control c
// follows the c-th outgoing edge (Forward); Backward from a node, it gives the tail of the incoming
// edge that is its tail's c-th outgoing edge (the SearchModel contract: Forward with the same control
// leads back). Every node of the family has at most one incoming edge per such position.
class GraphModel {
 public:
  using State = std::array<double, 2>;
  static constexpr int kDim = 2;
  static constexpr std::string_view kName = "graph";
  static constexpr std::array<bool, 2> kPeriodic = {false, false};

  int add_node(double x, double y) {
    pos_.push_back({x, y});
    out_.emplace_back();
    in_.emplace_back();
    index_[key({x, y})] = static_cast<int>(pos_.size()) - 1;
    return static_cast<int>(pos_.size()) - 1;
  }
  void add_edge(int a, int b, double cost) {
    out_[a].push_back({b, cost});
    in_[b].push_back({a, cost, static_cast<int>(out_[a].size()) - 1});
    max_degree_ = std::max(max_degree_, static_cast<int>(out_[a].size()));
  }
  void set_start_goal(int s, int g) {
    start_ = s;
    goal_ = g;
  }

  int num_controls() const { return max_degree_; }
  double propagate(const State& s, int control, Direction d, State& out) const {
    const int n = node(s);
    if (d == Direction::kForward) {
      if (control >= static_cast<int>(out_[n].size())) return kInf;
      out = pos_[out_[n][control].first];
      return out_[n][control].second;
    }
    for (const InEdge& e : in_[n]) {
      if (e.position != control) continue;
      out = pos_[e.tail];
      return e.cost;
    }
    return kInf;
  }
  void edge_samples(const State& s, int control, Direction d, std::vector<State>& samples) const {
    State out;
    propagate(s, control, d, out);
    samples.push_back(out);
  }
  double heuristic(const State&, Direction) const { return 0.0; }
  bool in_target(const State& s, Direction d) const { return node(s) == (d == Direction::kForward ? goal_ : start_); }
  State sample_goal(std::mt19937_64&) const { return pos_[goal_]; }
  bool is_valid(const State& s) const { return index_.count(key(s)) > 0; }
  // Bridges only between coinciding nodes (a near-meet of the same vertex from both sides).
  double cost_lower_bound(const State& a, const State& b) const { return std::hypot(a[0] - b[0], a[1] - b[1]); }
  State start() const { return pos_[start_]; }
  State goal() const { return pos_[goal_]; }
  std::array<double, 2> level0_cell() const { return {4.0, 4.0}; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static std::pair<long, long> key(const State& s) { return {std::lround(s[0] * 1000), std::lround(s[1] * 1000)}; }
  int node(const State& s) const { return index_.at(key(s)); }
  std::vector<State> pos_;
  struct InEdge {
    int tail;
    double cost;
    int position;  // among the tail's outgoing edges: the control that follows it
  };
  std::vector<std::vector<std::pair<int, double>>> out_;
  std::vector<std::vector<InEdge>> in_;
  std::map<std::pair<long, long>, int> index_;
  int max_degree_ = 1;
  int start_ = 0, goal_ = 0;
};
static_assert(SearchModel<GraphModel>);

// P_k with M dead ends per bottleneck. Bottleneck i (1-based) puts its dominating vertex A_i and the
// frozen B_i in one cell of every level below i and in different cells from level i on.
GraphModel bottleneck_family(int k, int m) {
  GraphModel g;
  int junction = g.add_node(0.5, 0.5);
  const int start = junction;
  for (int i = 1; i <= k; ++i) {
    const double x = 0.5 + 8.0 * i;  // each bottleneck in its own level-0 cell column
    const double separation = 4.0 / (1 << i);  // cell edge at level i
    const int a = g.add_node(x, 0.25 * separation);
    const int b = g.add_node(x, 1.25 * separation);
    g.add_edge(junction, a, 1.0);
    g.add_edge(junction, b, 1.001);  // a little dearer: A_i dominates the shared cell
    int prev = a;
    for (int j = 0; j < m; ++j) {  // the dead end, one vertex per cell at every level
      const int d = g.add_node(1000.0 + 5.0 * (j % 400), 1000.0 * i + 5.0 * (j / 400));
      g.add_edge(prev, d, 0.001);
      prev = d;
    }
    junction = g.add_node(x + 4.0, 0.5);
    g.add_edge(b, junction, 1.0);
  }
  const int goal = g.add_node(0.5 + 8.0 * (k + 1), 0.5);
  g.add_edge(junction, goal, 1.0);
  g.set_start_goal(start, goal);
  return g;
}

uint64_t expansions_to_first_solution(const GraphModel& g, PlannerKind planner) {
  BiIghaConfig<GraphModel> cfg;
  cfg.planner = planner;
  cfg.schedule = Schedule::kLockstep;
  cfg.lcr = {0.01, 0.01};
  uint64_t first = 0;
  bool found = false;
  BiIgha<GraphModel> bi(g, cfg);
  bi.set_solution_callback([&](const BiSolutionEvent<GraphModel>& e) {
    if (!found) first = e.expansions_forward + e.expansions_backward;
    found = true;
  });
  bi.run();
  EXPECT_TRUE(found);
  return first;
}

TEST(BottleneckFamily, ForwardGrowsWithDeadEndsBidirectionalDoesNot) {
  for (int k : {1, 2, 3}) {
    std::vector<uint64_t> forward, bi;
    for (int m : {100, 1000, 10000}) {
      const GraphModel g = bottleneck_family(k, m);
      forward.push_back(expansions_to_first_solution(g, PlannerKind::kForward));
      bi.push_back(expansions_to_first_solution(g, PlannerKind::kBidirectional));
      std::cout << "P_" << k << " M=" << m << ": forward " << forward.back() << " expansions, bi " << bi.back()
                << "\n";
      // Forward must walk every dead end of every bottleneck.
      EXPECT_GE(forward.back(), static_cast<uint64_t>(k) * m);
    }
    EXPECT_GT(forward[2], 50 * forward[0]);
    // Bidirectional: the same count for every M, and small.
    EXPECT_EQ(bi[0], bi[1]);
    EXPECT_EQ(bi[1], bi[2]);
    EXPECT_LT(bi[2], 20u * (k + 1));
  }
}

}  // namespace
}  // namespace bigha
