// libFuzzer target: the bounds check of serialized samples (bigha::wire::check_payload) and the
// guarded decoding every bigha participant registers (GuardedType), on arbitrary bytes as a peer
// could send them. Neither may crash or read past the payload (ASan), and a payload the guard
// accepts must decode to a sample within every bound of bigha.idl.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/guarded_type.hpp"
#include "bigha/wire/wire_schemas.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace bigha;
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

template <class Generated, class Sample>
void decode(const wire::WireSchema& schema, Payload& payload, void (*check)(const Sample&)) {
  auto log = std::make_shared<wire::RefusalLog>();
  wire::GuardedType<Generated> type(schema, log);
  Sample sample;
  const bool accepted = type.deserialize(&payload, &sample);
  if (accepted) check(sample);
  if (accepted == (log->count() > 0)) bigha::fuzz::bug(schema.name + ": accepted and refused the same sample");
}

void within(std::size_t n, uint32_t bound, const char* what) {
  if (n > bound) bigha::fuzz::bug(std::string(what) + " decoded beyond its bound");
}

void check_request(const wire::PlanRequest& r) {
  within(r.start().size(), BIGHA_MAX_STATE_DIM, "PlanRequest.start");
  within(r.goal().size(), BIGHA_MAX_STATE_DIM, "PlanRequest.goal");
  within(r.options().lcr().size(), BIGHA_MAX_STATE_DIM, "PlanRequest.options.lcr");
}
void check_map(const wire::MapUpdate& m) {
  within(m.traversability().size(), BIGHA_MAX_MAP_CELLS, "MapUpdate.traversability");
  within(m.elevation_m().size(), BIGHA_MAX_MAP_CELLS, "MapUpdate.elevation_m");
}
void check_solution(const wire::PlanSolution& s) {
  within(s.path().size(), BIGHA_MAX_PATH_STATES, "PlanSolution.path");
  for (const auto& p : s.path()) within(p.state().size(), BIGHA_MAX_STATE_DIM, "PathState.state");
}
void check_daemon(const wire::DaemonStatus& d) {
  within(d.maps().size(), BIGHA_MAX_MAPS_LISTED, "DaemonStatus.maps");
  within(d.map_rejections().size(), BIGHA_MAX_REFUSALS_LISTED, "DaemonStatus.map_rejections");
  within(d.refusals().size(), BIGHA_MAX_REFUSALS_LISTED, "DaemonStatus.refusals");
}
template <class T>
void nothing(const T&) {}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const uint8_t which = data[0] % 8;  // 7: PathValidity (issue 24), after the first seven
  Payload payload(static_cast<uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<uint32_t>(size - 1);
  switch (which) {
    case 0: decode<wire::PlanRequestPubSubType, wire::PlanRequest>(wire::plan_request_schema(), payload, check_request); break;
    case 1: decode<wire::PlanCancelPubSubType, wire::PlanCancel>(wire::plan_cancel_schema(), payload, nothing<wire::PlanCancel>); break;
    case 2: decode<wire::MapUpdatePubSubType, wire::MapUpdate>(wire::map_update_schema(), payload, check_map); break;
    case 3: {
      // As a daemon with a lowered cell limit decodes maps: possibly without their layers.
      const wire::WireSchema lowered =
          wire::map_update_schema_within(64);
      decode<wire::MapUpdatePubSubType, wire::MapUpdate>(lowered, payload, check_map);
      break;
    }
    case 4: decode<wire::PlanSolutionPubSubType, wire::PlanSolution>(wire::plan_solution_schema(), payload, check_solution); break;
    case 5: decode<wire::PlanStatusPubSubType, wire::PlanStatus>(wire::plan_status_schema(), payload, nothing<wire::PlanStatus>); break;
    case 6: decode<wire::DaemonStatusPubSubType, wire::DaemonStatus>(wire::daemon_status_schema(), payload, check_daemon); break;
    default: decode<wire::PathValidityPubSubType, wire::PathValidity>(wire::path_validity_schema(), payload, nothing<wire::PathValidity>); break;
  }
  return 0;
}
