// The model registry (models/registry.hpp): its facts match the models, dispatch by name reaches the
// right type, and a new model is one header (toy_manhattan.hpp) plus one line of registration,
// planned by the same BiIgha template as the production models.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <type_traits>

#include "bigha/core/models/registry.hpp"
#include "bigha/core/planner.hpp"
#include "bigha/core/search/bi_igha.hpp"
#include "model_fixtures.hpp"
#include "toy_manhattan.hpp"

namespace bigha {
namespace {

// The one line that registers the toy (a test-only extension: the production list stays fixed).
using TestModels = WithModels<BuiltinModels, test::ToyManhattan>;

TEST(ModelRegistry, ListsTheProductionModelsInOrder) {
  const std::vector<std::string> expected = {"point2d", "kinematic_car", "kinodynamic_car", "hovercraft"};
  EXPECT_EQ(model_names(), expected);
  ASSERT_EQ(builtin_models().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(builtin_models()[i].name, expected[i]);
}

TEST(ModelRegistry, FactsComeFromTheModels) {
  const ModelInfo* car = find_model("kinodynamic_car");
  ASSERT_NE(car, nullptr);
  EXPECT_EQ(car->dim, KinodynamicCar::kDim);
  EXPECT_EQ(model_state_dim("kinodynamic_car"), 4);
  EXPECT_EQ(std::vector<std::string_view>(car->state_names.begin(), car->state_names.end()),
            (std::vector<std::string_view>{"x", "y", "theta", "v"}));
  EXPECT_EQ(car->state_units[3], "m/s");
  EXPECT_EQ(car->cost_unit, "s");
  EXPECT_DOUBLE_EQ(car->default_lcr[2], kPi / 2);
  EXPECT_EQ(car->sampled_speed_index, 3u);
  const ModelInfo* point = find_model("point2d");
  ASSERT_NE(point, nullptr);
  EXPECT_FALSE(point->uses_footprint);
  EXPECT_EQ(point->sampled_speed_index, point->dim);  // none
  EXPECT_EQ(find_model("hovercraft")->state_units[5], "rad/s");
  EXPECT_EQ(find_model("kinematic_car")->cost_unit, "m");
  for (const ModelInfo& m : builtin_models()) {
    EXPECT_EQ(m.state_names.size(), m.dim) << m.name;
    EXPECT_EQ(m.state_units.size(), m.dim) << m.name;
    EXPECT_EQ(m.default_lcr.size(), m.dim) << m.name;
  }
}

TEST(ModelRegistry, UnknownNamesAreRefused) {
  EXPECT_EQ(find_model("toy_manhattan"), nullptr);  // not in the production list
  EXPECT_EQ(find_model(""), nullptr);
  EXPECT_EQ(model_state_dim("bicycle"), 0);
  EXPECT_FALSE(for_model("bicycle", []<class M>() {}));
  EXPECT_FALSE(for_model("bicycle", []<class M>() { return M::kDim; }).has_value());
}

TEST(ModelRegistry, DispatchReachesTheNamedType) {
  for (const ModelInfo& info : builtin_models()) {
    const auto name = for_model(info.name, []<class M>() { return std::string(M::kName); });
    ASSERT_TRUE(name.has_value());
    EXPECT_EQ(*name, info.name);
  }
  EXPECT_EQ(for_model("hovercraft", []<class M>() { return std::is_same_v<M, Hovercraft>; }), true);
}

TEST(ModelRegistry, StateBoundsSpanTheMapAndTheModelsLimits) {
  const MapSnapshotPtr map = model_test::make_map(20, 10, 0.1, {});
  const Hovercraft h(map, Footprint{}, {5, 5, 0, 0, 0, 0}, {10, 5, 0, 0, 0, 0}, GoalTolerance{});
  Hovercraft::State lo{}, hi{};
  state_bounds(h, map->grid, lo, hi);
  EXPECT_DOUBLE_EQ(lo[0], 0);
  EXPECT_DOUBLE_EQ(hi[0], 20);
  EXPECT_DOUBLE_EQ(hi[1], 10);
  EXPECT_DOUBLE_EQ(lo[2], -kPi);
  EXPECT_DOUBLE_EQ(hi[3], h.params().max_speed_mps);
  EXPECT_DOUBLE_EQ(lo[5], -h.params().max_yaw_rate_radps);
}

TEST(ModelRegistry, EnumNamesRoundTrip) {
  for (PlannerKind k : {PlannerKind::kForward, PlannerKind::kBackward, PlannerKind::kBidirectional})
    EXPECT_EQ(parse_planner_kind(to_string(k)), k);
  for (Schedule s : {Schedule::kLockstep, Schedule::kThreads}) EXPECT_EQ(parse_schedule(to_string(s)), s);
  for (SearchVariant v : {SearchVariant::kIgha, SearchVariant::kHybridAStar, SearchVariant::kRestartPerLevel})
    EXPECT_EQ(parse_search_variant(to_string(v)), v);
  for (NearMeetMode m : {NearMeetMode::kExact, NearMeetMode::kPaper}) EXPECT_EQ(parse_near_meet_mode(to_string(m)), m);
  EXPECT_FALSE(parse_search_variant("astar").has_value());
}

// 20 m x 20 m, free but for a wall at x in [8, 9) m from y = 0 to 15 m: from (2, 2) to (15, 2) the
// walker must go round it, at least 13 + 13 + 13 = 39 m.
MapSnapshotPtr walled_map() { return model_test::make_map(20, 20, 0.1, {{8.0, 0.0, 9.0, 15.0}}); }

struct ToyPlan {
  bool solved = false;
  double cost = 0;
  std::vector<std::vector<double>> states;
};

ToyPlan plan_toy(const MapSnapshotPtr& map, PlannerKind planner) {
  GoalTolerance tolerance;
  tolerance.along_track_m = 0.25;  // the goal cell of the lattice only
  // The lambda is compiled for every model of the list; the name picks the toy at run time.
  auto plan = for_model<TestModels>("toy_manhattan", [&]<class M>() {
    const M model(map, Footprint{}, {2.0, 2.0}, {15.0, 2.0}, tolerance, {}, StartTolerance{});
    BiIghaConfig<M> cfg;
    cfg.planner = planner;
    cfg.max_expansions_per_direction = 50000;
    for (std::size_t i = 0; i < M::kDim; ++i) cfg.lcr[i] = M::kDefaultLcr[i];
    BiIgha<M> bi(model, cfg);
    ToyPlan out;
    out.solved = bi.run();
    if (out.solved) {
      const auto [cost, path] = bi.best();
      out.cost = path.cost;
      for (const auto& st : path.states) out.states.emplace_back(st.begin(), st.end());
    }
    return out;
  });
  EXPECT_TRUE(plan.has_value()) << "the toy is not reachable through the registry";
  return plan.value_or(ToyPlan{});
}

void expect_walk_round_the_wall(const ToyPlan& p) {
  ASSERT_TRUE(p.solved);
  ASSERT_GE(p.states.size(), 2u);
  EXPECT_EQ(p.states.front(), (std::vector<double>{2.0, 2.0}));
  EXPECT_LE(std::abs(p.states.back()[0] - 15.0) + std::abs(p.states.back()[1] - 2.0), 0.25);
  double walked = 0;
  for (std::size_t i = 1; i < p.states.size(); ++i) {
    const double dx = std::abs(p.states[i][0] - p.states[i - 1][0]), dy = std::abs(p.states[i][1] - p.states[i - 1][1]);
    EXPECT_TRUE((dx == 0.5 && dy == 0) || (dx == 0 && dy == 0.5)) << "step " << i << " is not one move of the toy";
    EXPECT_FALSE(p.states[i][0] >= 8.0 && p.states[i][0] < 9.0 && p.states[i][1] < 15.0) << "state " << i << " is in the wall";
    walked += dx + dy;
  }
  EXPECT_NEAR(p.cost, walked, 1e-9);
  EXPECT_GE(p.cost, 39.0 - 1e-9);
}

TEST(ModelRegistry, ToyModelPlansForwardWithTheSameSearch) { expect_walk_round_the_wall(plan_toy(walled_map(), PlannerKind::kForward)); }

TEST(ModelRegistry, ToyModelPlansBidirectionallyWithTheSameSearch) {
  expect_walk_round_the_wall(plan_toy(walled_map(), PlannerKind::kBidirectional));
}

}  // namespace
}  // namespace bigha
