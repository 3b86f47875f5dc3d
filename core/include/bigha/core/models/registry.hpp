#pragma once
// The model registry: the one list of the models the planner knows. Adding a model is one header
// (a SearchModel with the registry facts below) plus one line in BuiltinModels.
//
//   for_model<BuiltinModels>("hovercraft", [&]<class M>() { ... BiIgha<M> ... });
//
// visits the type of the named model (nullopt or false for an unknown name). A test may extend the
// list (WithModels<BuiltinModels, Toy>) and dispatch through the same mechanism.
#include <array>
#include <concepts>
#include <cstddef>
#include <optional>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/hovercraft.hpp"
#include "bigha/core/models/kinematic_car.hpp"
#include "bigha/core/models/kinodynamic_car.hpp"
#include "bigha/core/models/model.hpp"
#include "bigha/core/models/model_info.hpp"
#include "bigha/core/models/point2d.hpp"

namespace bigha {

template <class... Ms>
struct ModelList {};

// The production list: one line per model.
using BuiltinModels = ModelList<
    Point2D,
    KinematicCar,
    KinodynamicCar,
    Hovercraft>;

template <class List, class... More>
struct WithModelsT;
template <class... Ms, class... More>
struct WithModelsT<ModelList<Ms...>, More...> {
  using type = ModelList<Ms..., More...>;
};
// A list with more models appended (tests, experiments).
template <class List, class... More>
using WithModels = typename WithModelsT<List, More...>::type;

// A model the registry can carry: the search's concept plus the facts of model_info.hpp.
template <class M>
concept RegisteredModel = SearchModel<M> && requires {
  requires std::same_as<std::remove_cv_t<decltype(M::kStateNames)>, std::array<std::string_view, M::kDim>>;
  requires std::same_as<std::remove_cv_t<decltype(M::kStateUnits)>, std::array<std::string_view, M::kDim>>;
  requires std::same_as<std::remove_cv_t<decltype(M::kDefaultLcr)>, std::array<double, M::kDim>>;
  { M::kCostUnit } -> std::convertible_to<std::string_view>;
  { M::kUsesFootprint } -> std::convertible_to<bool>;
  { M::kPlanBytesPerVertex } -> std::convertible_to<std::size_t>;
  { std::declval<const M&>().abs_limits() } -> std::same_as<typename M::State>;
  // Every model is built from the same problem description (planner.cpp, sst_dispatch.cpp).
  requires std::constructible_from<M, MapSnapshotPtr, Footprint, typename M::State, typename M::State, GoalTolerance>;
};

template <RegisteredModel M>
constexpr ModelInfo model_info() {
  ModelInfo i{M::kName, M::kDim, M::kStateNames, M::kStateUnits, M::kCostUnit, M::kDefaultLcr, M::kUsesFootprint};
  i.plan_bytes_per_vertex = M::kPlanBytesPerVertex;
  i.sampled_speed_index = M::kDim;
  if constexpr (requires { M::kSampledSpeedIndex; }) {
    i.sampled_speed_index = M::kSampledSpeedIndex;
    i.sampled_speed_mps = M::kSampledSpeedMps;
  }
  return i;
}

template <class List>
struct Registry;
template <RegisteredModel... Ms>
struct Registry<ModelList<Ms...>> {
  static constexpr std::array<ModelInfo, sizeof...(Ms)> kModels = {model_info<Ms>()...};

  static constexpr bool names_unique() {
    for (std::size_t i = 0; i < kModels.size(); ++i)
      for (std::size_t j = i + 1; j < kModels.size(); ++j)
        if (kModels[i].name == kModels[j].name) return false;
    return true;
  }
  static_assert(names_unique(), "two registered models share a name");

  static constexpr const ModelInfo* find(std::string_view name) {
    for (const ModelInfo& m : kModels)
      if (m.name == name) return &m;
    return nullptr;
  }
};

// Calls f.template operator()<M>() for the model M named `name`. Returns whether one matched when f
// returns void, else its result (nullopt for an unknown name).
template <class... Ms, class F>
auto for_model_in(ModelList<Ms...>, std::string_view name, F&& f) {
  using First = std::tuple_element_t<0, std::tuple<Ms...>>;
  using R = decltype(f.template operator()<First>());
  if constexpr (std::is_void_v<R>) {
    return ((name == Ms::kName ? (f.template operator()<Ms>(), true) : false) || ...);
  } else {
    std::optional<R> out;
    (void)((name == Ms::kName ? (out.emplace(f.template operator()<Ms>()), true) : false) || ...);
    return out;
  }
}
template <class List = BuiltinModels, class F>
auto for_model(std::string_view name, F&& f) {
  return for_model_in(List{}, name, std::forward<F>(f));
}

// Builds model M for a problem given as vectors of the right size (checked by the caller).
template <class M>
typename M::State to_model_state(const std::vector<double>& v) {
  typename M::State s{};
  for (std::size_t i = 0; i < s.size() && i < v.size(); ++i) s[i] = v[i];
  return s;
}

// The near-meet radius a plan uses when its options give none: the built model's default_lcr(),
// derived from its parameters (e.g. the kinodynamic car's speed entry follows its top speed), for a
// model that has one; else its kDefaultLcr.
template <RegisteredModel M>
std::array<double, M::kDim> model_default_lcr(const M& model) {
  if constexpr (requires { { model.default_lcr() } -> std::convertible_to<std::array<double, M::kDim>>; }) {
    return model.default_lcr();
  } else {
    return M::kDefaultLcr;
  }
}

// The state space of a model on a map: x, y over the map, the others within +-abs_limits().
template <RegisteredModel M>
void state_bounds(const M& model, const GridMap& g, typename M::State& lo, typename M::State& hi) {
  hi = model.abs_limits();
  for (std::size_t i = 0; i < M::kDim; ++i) lo[i] = -hi[i];
  lo[0] = g.origin_x_m;
  hi[0] = g.origin_x_m + g.width_m();
  lo[1] = g.origin_y_m;
  hi[1] = g.origin_y_m + g.height_m();
}

}  // namespace bigha
