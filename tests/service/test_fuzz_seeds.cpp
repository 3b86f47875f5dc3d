// The seed corpus of fuzz/fuzz_wire_guard.cpp must be samples the guarded decoders accept: a seed the
// guard refuses at its first check only makes libFuzzer start from nothing. Each seed is one byte
// naming the decoder (the fuzz target's `data[0] % 7`) and a sample serialized by the generated type.
// When bigha.idl changes, this test fails; rewrite the seeds with
//   BIGHA_WRITE_FUZZ_SEEDS=1 build/release/tests/service/bigha_service_test_fuzz_seeds
// (writes fuzz/corpus/fuzz_wire_guard/<name> in the source tree), then commit them.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/guarded_type.hpp"
#include "bigha/wire/wire_schemas.hpp"

namespace {

using namespace bigha;
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;
namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(BIGHA_SOURCE_DIR) / "fuzz" / "corpus" / "fuzz_wire_guard";

wire::PlanRequest request_sample() {
  wire::PlanRequest r;
  r.request_id("5f1e0c9d8b7a69584736251403f2e1d0");
  r.model("kinematic_car");
  r.start({5.0, 5.0, 0.0});
  r.goal({45.0, 40.0, 1.57});
  r.tolerance().along_track_m(0.5);
  r.tolerance().cross_track_m(0.5);
  r.tolerance().heading_rad(0.2);
  r.tolerance().speed_mps(1.0);
  r.map_id("city");
  r.budget().max_expansions_per_direction(20000);
  r.options().lcr({1.0, 1.0, 0.4});
  for (const auto& [x, y] : {std::pair{1.3, 0.0}, {0.9, 0.8}, {-1.3, 0.8}, {-1.3, -0.8}, {0.9, -0.8}}) {
    wire::FootprintVertex v;
    v.x_m(x), v.y_m(y);
    r.footprint().polygon().push_back(v);
  }
  r.vehicle("long_wheelbase_car");
  r.warm_start(true);
  r.watch(true);
  return r;
}

wire::MapUpdate map_sample() {
  wire::MapUpdate m;
  m.map_id("seed-map");
  m.epoch(1);
  m.version(1);
  m.kind(wire::MAP_FULL);
  m.resolution_m(0.5);
  m.width(4);
  m.height(3);
  m.traversability(std::vector<uint8_t>{255, 255, 0, 255, 255, 128, 0, 255, 255, 255, 255, 1});
  m.elevation_m(std::vector<float>(12, 0.25f));
  return m;
}

wire::PlanSolution solution_sample() {
  wire::PlanSolution s;
  s.request_id("5f1e0c9d8b7a69584736251403f2e1d0");
  s.requester("guid:010f7f01a6480f9d2d000000");
  s.daemon("bighad");
  s.cost(12.5);
  for (int i = 0; i < 3; ++i) {
    wire::PathState p;
    p.state({1.0 * i, 0.5 * i, 0.1 * i});
    p.time_s(0.5 * i);
    s.path().push_back(p);
  }
  wire::PathPiece piece;
  piece.kind(wire::PIECE_EDGE);
  piece.control(2);
  piece.first_state(0);
  piece.last_state(2);
  piece.cost(12.5);
  s.pieces().push_back(piece);
  s.executable(true);
  s.path_states_planned(3);
  return s;
}

wire::PathValidity validity_sample() {
  wire::PathValidity v;
  v.request_id("5f1e0c9d8b7a69584736251403f2e1d0");
  v.requester("guid:010f7f01a6480f9d2d000000");
  v.daemon("bighad");
  v.map_version(7);
  v.valid(false);
  v.first_invalid_index(28);
  v.reason("state 28: (12.5, 3.1, 0.2) collides (exact check)");
  v.sequence_number(3);
  v.check_ms(0.4);
  return v;
}

wire::PlanStatus status_sample() {
  wire::PlanStatus s;
  s.request_id("5f1e0c9d8b7a69584736251403f2e1d0");
  s.requester("guid:010f7f01a6480f9d2d000000");
  s.daemon("bighad");
  s.status(wire::SUCCEEDED);
  s.message("solved");
  s.statistics().solutions(2);
  s.statistics().best_cost(12.5);
  return s;
}

wire::DaemonStatus daemon_sample() {
  wire::DaemonStatus d;
  d.daemon("bighad");
  d.pool("default");
  d.slots(2);
  d.status_period_s(0.5);
  wire::MapVersion v;
  v.map_id("city");
  v.epoch(1);
  v.version(1);
  v.width(600);
  v.height(600);
  v.owner("builtin");
  d.maps().push_back(v);
  wire::PeerRefusal r;
  r.peer("guid:010f7f01a6480f9d2d000000");
  r.topic("bigha/plan_request");
  r.reason("a sample beyond a bound");
  d.refusals().push_back(r);
  d.max_map_cells(4194304);
  wire::VehicleInfo car;
  car.name("kinematic_car");
  car.model("kinematic_car");
  car.footprint().length_m(2.6);
  car.footprint().width_m(1.6);
  car.min_turning_radius_m(5.58);
  car.max_speed_mps(5.0);
  d.vehicles().push_back(car);
  return d;
}

template <class Generated, class Sample>
std::vector<uint8_t> encode(uint8_t selector, Sample sample) {
  Generated type;
  Payload payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  std::vector<uint8_t> bytes{selector};
  bytes.insert(bytes.end(), payload.data, payload.data + payload.length);
  return bytes;
}

template <class Generated, class Sample>
bool accepted(const wire::WireSchema& schema, const std::vector<uint8_t>& seed, std::string* why) {
  auto log = std::make_shared<wire::RefusalLog>();
  wire::GuardedType<Generated> type(schema, log);
  Payload payload(static_cast<uint32_t>(seed.size() - 1));
  std::copy(seed.begin() + 1, seed.end(), payload.data);
  payload.length = static_cast<uint32_t>(seed.size() - 1);
  Sample sample;
  const bool ok = type.deserialize(&payload, &sample);
  if (!ok) *why = log->count() > 0 ? "refused by the guard" : "not decoded";
  return ok;
}

struct Seed {
  std::string name;
  std::vector<uint8_t> bytes;
  std::function<bool(const std::vector<uint8_t>&, std::string*)> accepted;
};

std::vector<Seed> seeds() {
  using namespace wire;
  return {
      {"request", encode<PlanRequestPubSubType>(0, request_sample()),
       [](const auto& b, auto* w) { return accepted<PlanRequestPubSubType, PlanRequest>(plan_request_schema(), b, w); }},
      {"cancel", encode<PlanCancelPubSubType>(1, [] { PlanCancel c; c.request_id("5f1e0c9d8b7a69584736251403f2e1d0"); return c; }()),
       [](const auto& b, auto* w) { return accepted<PlanCancelPubSubType, PlanCancel>(plan_cancel_schema(), b, w); }},
      {"map", encode<MapUpdatePubSubType>(2, map_sample()),
       [](const auto& b, auto* w) { return accepted<MapUpdatePubSubType, MapUpdate>(map_update_schema(), b, w); }},
      // Decoded as a daemon whose cell limit (64) this 12-cell map is within; the fuzzer grows it past.
      {"map_lowered", encode<MapUpdatePubSubType>(3, map_sample()),
       [](const auto& b, auto* w) { return accepted<MapUpdatePubSubType, MapUpdate>(map_update_schema_within(64), b, w); }},
      {"solution", encode<PlanSolutionPubSubType>(4, solution_sample()),
       [](const auto& b, auto* w) { return accepted<PlanSolutionPubSubType, PlanSolution>(plan_solution_schema(), b, w); }},
      {"status", encode<PlanStatusPubSubType>(5, status_sample()),
       [](const auto& b, auto* w) { return accepted<PlanStatusPubSubType, PlanStatus>(plan_status_schema(), b, w); }},
      {"daemon_status", encode<DaemonStatusPubSubType>(6, daemon_sample()),
       [](const auto& b, auto* w) { return accepted<DaemonStatusPubSubType, DaemonStatus>(daemon_status_schema(), b, w); }},
      {"validity", encode<PathValidityPubSubType>(7, validity_sample()),
       [](const auto& b, auto* w) { return accepted<PathValidityPubSubType, PathValidity>(path_validity_schema(), b, w); }},
  };
}

std::vector<uint8_t> read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzSeeds, TodaysSamplesPassTheGuard) {
  for (const Seed& s : seeds()) {
    std::string why;
    EXPECT_TRUE(s.accepted(s.bytes, &why)) << s.name << ": " << why;
  }
}

TEST(FuzzSeeds, TheCommittedSeedsPassTheGuard) {
  const char* write = std::getenv("BIGHA_WRITE_FUZZ_SEEDS");
  for (const Seed& s : seeds()) {
    const fs::path file = kCorpus / s.name;
    if (write != nullptr && std::string(write) == "1") {
      std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(s.bytes.data()), static_cast<std::streamsize>(s.bytes.size()));
      std::printf("wrote %s (%zu bytes)\n", file.c_str(), s.bytes.size());
    }
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::vector<uint8_t> bytes = read(file);
    ASSERT_FALSE(bytes.empty()) << file;
    std::string why;
    EXPECT_TRUE(s.accepted(bytes, &why)) << file << " is " << why << " (stale after a bigha.idl change?): rewrite the "
                                         << "seeds with BIGHA_WRITE_FUZZ_SEEDS=1 " << "bigha_service_test_fuzz_seeds";
  }
}

}  // namespace
