// libFuzzer target: the daemon's plan request check (bigha::service::validate_request) with every
// field of a wire::PlanRequest decoded from the input: ids and model names (valid ones, long ones,
// arbitrary bytes), state vectors of any length, numbers that are NaN, infinite, huge, denormal,
// negative or in the map's range, budgets around the configured limits. validate_request must
// return a ValidatedRequest or a Rejection and never throw; an accepted request must satisfy what
// the planner relies on (checked below).
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <spdlog/spdlog.h>

#include "bigha/core/collision.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/planner.hpp"
#include "config_loader.hpp"
#include "fuzz_support.hpp"
#include "map_store.hpp"
#include "request_validation.hpp"

namespace {

using namespace bigha;
using namespace bigha::service;

struct World {
  DaemonConfig config;
  std::unique_ptr<MapStore> maps;
  std::unique_ptr<VehicleProfiles> vehicles;
};

GridMap make_map(int width, int height, double resolution, double ox, double oy, bool elevation) {
  GridMap g;
  g.width = width;
  g.height = height;
  g.resolution_m = resolution;
  g.origin_x_m = ox;
  g.origin_y_m = oy;
  g.traversability.assign(static_cast<std::size_t>(width) * height, 255);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const bool wall = (c == width / 2 && r > height / 4) || r == 0 || c == 0;
      if (wall && width > 2 && height > 2) g.traversability[g.index(c, r)] = 0;
    }
  }
  if (elevation) {
    g.elevation_m.resize(g.traversability.size());
    for (std::size_t i = 0; i < g.elevation_m.size(); ++i) g.elevation_m[i] = static_cast<float>(i % 7) * 0.1f;
  }
  return g;
}

World& world() {
  static World* w = [] {
    auto* out = new World;
    out->config = parse_config(default_config_text(), "<embedded>");
    out->vehicles = std::make_unique<VehicleProfiles>(out->config, "", "<embedded>");
    MapStoreLimits limits;
    limits.max_maps = out->config.limits().max_maps();
    limits.max_map_cells = out->config.limits().max_map_cells();
    out->maps = std::make_unique<MapStore>(limits);
    out->maps->install(MapSnapshot::build(make_map(80, 60, 0.1, -2.0, 1.0, false), "m", 3));
    out->maps->install(MapSnapshot::build(make_map(1, 1, 0.5, 0.0, 0.0, false), "tiny", 1));
    out->maps->install(MapSnapshot::build(make_map(32, 32, 1000.0, 1e9, -1e9, true), "far", 7));
    // The smallest cells GridMap::validate accepts (below them cell indices overflowed int).
    out->maps->install(MapSnapshot::build(make_map(8, 8, kMinResolutionM, 0.5, 0.5, false), "fine", 2));
    return out;
  }();
  return *w;
}

std::string pick_string(FuzzedDataProvider& in, const std::vector<std::string>& usual) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return usual[in.ConsumeIntegralInRange<std::size_t>(0, usual.size() - 1)];
    case 1: return std::string(in.ConsumeIntegralInRange<std::size_t>(0, 300), static_cast<char>(in.ConsumeIntegral<uint8_t>()));
    case 2: return std::string();
    default: return in.ConsumeRandomLengthString(64);
  }
}

double pick_double(FuzzedDataProvider& in, double lo, double hi) {
  static const double kSpecial[] = {0.0,
                                    -0.0,
                                    std::numeric_limits<double>::quiet_NaN(),
                                    -std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::lowest(),
                                    std::numeric_limits<double>::min(),
                                    std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::epsilon(),
                                    1e300,
                                    -1e300,
                                    1e-300,
                                    2147483648.0,
                                    -2147483649.0,
                                    9.3e18,
                                    -1.0,
                                    1.0,
                                    100.0,
                                    100.0000001,
                                    60000.0,
                                    60000.5};
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return kSpecial[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kSpecial) - 1)];
    case 1: return in.ConsumeFloatingPoint<double>();
    case 2: {
      const uint64_t bits = in.ConsumeIntegral<uint64_t>();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    default: return in.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

uint64_t pick_count(FuzzedDataProvider& in, uint64_t limit) {
  const uint64_t usual[] = {0, 1, 100, limit - 1, limit, limit + 1, std::numeric_limits<uint64_t>::max()};
  if (in.ConsumeBool()) return usual[in.ConsumeIntegralInRange<std::size_t>(0, std::size(usual) - 1)];
  return in.ConsumeIntegral<uint64_t>();
}

std::vector<double> pick_state(FuzzedDataProvider& in, int dim, double lo, double hi) {
  const std::size_t n = in.ConsumeBool() ? static_cast<std::size_t>(dim) : in.ConsumeIntegralInRange<std::size_t>(0, 9);
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = i < 2 ? pick_double(in, lo, hi) : pick_double(in, -7.0, 7.0);
  return s;
}

}  // namespace

// With BIGHA_FUZZ_STATS set, prints at exit how many requests were accepted and rejected per code
// (to see that the fuzzer gets past the early checks).
uint64_t g_counts[16] = {};
uint64_t g_accepted = 0;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  world();
  if (std::getenv("BIGHA_FUZZ_STATS")) {
    std::atexit([] {
      std::fprintf(stderr, "fuzz_request: accepted %llu; rejected by code:", static_cast<unsigned long long>(g_accepted));
      for (int i = 0; i < 16; ++i) {
        if (g_counts[i]) std::fprintf(stderr, " %d:%llu", i, static_cast<unsigned long long>(g_counts[i]));
      }
      std::fprintf(stderr, "\n");
    });
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  World& w = world();
  const Limits& limits = w.config.limits();
  FuzzedDataProvider in(data, size);
  std::vector<std::string> models = model_names();
  models.push_back("point2d ");
  models.push_back("Kinematic_car");

  wire::PlanRequest r;
  r.request_id(pick_string(in, {"r1", "r2", std::string(limits.max_id_length() - 1, 'x'), std::string(limits.max_id_length(), 'x')}));
  r.target_daemon(pick_string(in, {"", "bighad"}));
  r.model(pick_string(in, models));
  r.map_id(pick_string(in, {"m", "tiny", "far", "fine", "none"}));
  r.replaces(pick_string(in, {"", "r1", "r0"}));
  r.warm_start(in.ConsumeBool());
  r.watch(in.ConsumeBool());
  r.vehicle(pick_string(in, {"", "kinematic_car", "kinodynamic_car", "hovercraft", "long_wheelbase_car", "none"}));
  r.min_map_version(pick_count(in, 3));
  const int dim = std::max(model_state_dim(r.model().to_string()), 2);
  // Coordinates around the map the request names, so that some requests get past the range checks.
  double lo = -3.0, hi = 7.0;
  if (r.map_id() == "far") lo = 1e9 - 1000, hi = 1e9 + 33000;
  if (r.map_id() == "fine") lo = 0.499, hi = 0.51;
  r.start(pick_state(in, dim, lo, hi));
  r.goal(pick_state(in, dim, lo, hi));
  wire::GoalTolerance tol;
  tol.along_track_m(pick_double(in, 0, 2));
  tol.cross_track_m(pick_double(in, 0, 2));
  tol.heading_rad(pick_double(in, 0, 4));
  tol.speed_mps(pick_double(in, 0, 4));
  r.tolerance(tol);
  wire::VehicleFootprint fp;
  fp.length_m(pick_double(in, 0, 5));
  fp.width_m(pick_double(in, 0, 3));
  if (in.ConsumeBool()) {  // a polygon: of any size the wire holds, any numbers, with or without length and width
    const int vertices = in.ConsumeIntegralInRange<int>(0, BIGHA_MAX_FOOTPRINT_VERTICES);
    for (int i = 0; i < vertices; ++i) {
      wire::FootprintVertex v;
      v.x_m(pick_double(in, -3, 3));
      v.y_m(pick_double(in, -2, 2));
      fp.polygon().push_back(v);
    }
    if (in.ConsumeBool()) fp.length_m(0), fp.width_m(0);
  }
  r.footprint(fp);
  wire::PlanBudget budget;
  budget.max_expansions_per_direction(pick_count(in, limits.max_expansions()));
  budget.max_expansions_total(pick_count(in, limits.max_expansions()));
  budget.deadline_ms(pick_double(in, 0, limits.max_deadline_ms()));
  r.budget(budget);
  wire::PlanRequestOptions options;
  // 3 is one past each enum: the daemon must refuse it by name.
  options.planner(static_cast<wire::PlannerKind>(in.ConsumeIntegralInRange<int32_t>(0, 3)));
  options.schedule(static_cast<wire::ScheduleKind>(in.ConsumeIntegralInRange<int32_t>(0, 3)));
  options.variant(static_cast<wire::VariantKind>(in.ConsumeIntegralInRange<int32_t>(0, 3)));
  options.levels(in.ConsumeBool() ? in.ConsumeIntegralInRange<int32_t>(-1, 18) : in.ConsumeIntegral<int32_t>());
  options.fixed_level(in.ConsumeIntegralInRange<int32_t>(-1, 18));
  options.goal_samples(in.ConsumeBool() ? in.ConsumeIntegralInRange<int32_t>(-1, 8) : in.ConsumeIntegral<int32_t>());
  options.seed(in.ConsumeIntegral<uint64_t>());
  options.hysteresis(in.ConsumeBool() ? in.ConsumeIntegralInRange<int32_t>(-2, 3) : in.ConsumeIntegral<int32_t>());
  if (in.ConsumeBool()) options.lcr(pick_state(in, dim, 0, 2));
  r.options(options);

  if (std::getenv("BIGHA_FUZZ_PRINT")) {  // what an input decodes to, for reproducing a finding
    auto list = [](const std::vector<double>& v) {
      std::string out;
      for (double d : v) out += (out.empty() ? "" : ", ") + std::to_string(d);
      return "(" + out + ")";
    };
    std::fprintf(stderr, "map '%s' model '%s' start %s goal %s footprint %g x %g tolerance %g %g %g %g\n",
                 r.map_id().c_str(), r.model().c_str(), list(r.start()).c_str(), list(r.goal()).c_str(),
                 r.footprint().length_m(), r.footprint().width_m(), r.tolerance().along_track_m(),
                 r.tolerance().cross_track_m(), r.tolerance().heading_rad(), r.tolerance().speed_mps());
  }
  const auto checked = validate_request(r, *w.maps, *w.vehicles, w.config);
  if (const auto* ok = std::get_if<ValidatedRequest>(&checked)) {
    using bigha::fuzz::bug;
    ++g_accepted;
    const int model_dim = model_state_dim(ok->problem.model);
    if (model_dim <= 0) bug("accepted an unknown model '" + ok->problem.model + "'");
    if (ok->problem.start.size() != static_cast<std::size_t>(model_dim) ||
        ok->problem.goal.size() != static_cast<std::size_t>(model_dim)) {
      bug("accepted states of the wrong size");
    }
    for (const auto* s : {&ok->problem.start, &ok->problem.goal}) {
      for (double v : *s) {
        if (!std::isfinite(v)) bug("accepted a non-finite state");
      }
    }
    if (!ok->map || ok->map->id != r.map_id()) bug("accepted request without its map");
    if (const auto problem = footprint_problem(ok->problem.footprint)) bug("accepted a bad footprint: " + problem->text());
    if (!ok->map->grid.contains(ok->problem.start[0], ok->problem.start[1]) ||
        !ok->map->grid.contains(ok->problem.goal[0], ok->problem.goal[1])) {
      bug("accepted a start or goal outside the map");
    }
    const PlanOptions& o = ok->options;
    if (o.max_expansions_per_direction > limits.max_expansions() || o.max_expansions_total > limits.max_expansions()) {
      bug("accepted a budget above limits.max_expansions");
    }
    if (!std::isfinite(o.deadline_ms) || o.deadline_ms < 0 || o.deadline_ms > limits.max_deadline_ms()) {
      bug("accepted a deadline outside 0..limits.max_deadline_ms");
    }
    if (o.max_expansions_per_direction == 0 && o.max_expansions_total == 0 && o.deadline_ms <= 0) {
      bug("accepted a request without any budget");
    }
    for (double v : o.lcr) {
      if (!std::isfinite(v) || v <= 0) bug("accepted a non-positive or non-finite lcr");
    }
    const GoalTolerance& t = ok->problem.tolerance;
    for (double v : {t.along_track_m, t.cross_track_m, t.heading_rad, t.speed_mps}) {
      if (std::isnan(v) || v <= 0) bug("accepted a NaN or non-positive tolerance");
    }
  } else {
    const Rejection& rejection = std::get<Rejection>(checked);
    ++g_counts[static_cast<unsigned>(rejection.code) & 15u];
    if (rejection.message.empty()) bigha::fuzz::bug("a rejection without a message");
  }
  return 0;
}
