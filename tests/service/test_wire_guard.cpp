// The bounds checks on serialized samples (wire_guard.hpp) against what fastddsgen's encoders write:
// every type filled to its bounds is accepted and read to its last byte (so the schemas follow the
// IDL's layout), the schemas' largest sizes agree with the generated ones (so their bounds are the
// IDL's), and what a hostile peer sends (the 300-character map id and 256-character daemon name that
// aborted bighad, a sequence past its bound, another encoding, a cut payload) is refused whole.
#include "bigha/wire/wire_guard.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/guarded_type.hpp"
#include "bigha/wire/wire_schemas.hpp"

namespace {

using namespace bigha;
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSub, class Sample>
Payload serialized(Sample& sample) {
  PubSub type;
  Payload payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload;
}

template <std::size_t N>
eprosima::fastrtps::fixed_string<N> full_string(char c) {
  return std::string(N, c);
}

std::vector<double> doubles(std::size_t n) { return std::vector<double>(n, 1.5); }

// Accepted, read to its end, and no larger than the schema's maximum.
template <class PubSub, class Sample>
void expect_read_whole(Sample& sample, const wire::WireSchema& schema) {
  const Payload p = serialized<PubSub>(sample);
  const wire::PayloadCheck check = wire::check_payload(schema, p.data, p.length);
  EXPECT_EQ(check.refusal, "") << schema.name;
  EXPECT_EQ(check.body_bytes + 4, p.length) << schema.name << ": the schema's fields do not follow the IDL's layout";
  EXPECT_LE(p.length, wire::max_payload_bytes(schema)) << schema.name;
  // Every cut of it is refused, and nothing is read past the cut.
  for (uint32_t cut = 0; cut < p.length; cut += std::max<uint32_t>(1, p.length / 97)) {
    EXPECT_NE(wire::check_payload(schema, p.data, cut).refusal, "") << schema.name << " cut to " << cut << " bytes";
  }
}

TEST(WireGuard, EveryTypeAtItsBoundsIsReadWhole) {
  wire::PlanRequest r;
  r.request_id(full_string<BIGHA_MAX_ID_LENGTH>('r'));
  r.target_daemon(full_string<BIGHA_MAX_ID_LENGTH>('d'));
  r.model(full_string<BIGHA_MAX_MODEL_LENGTH>('m'));
  r.start(doubles(BIGHA_MAX_STATE_DIM));
  r.goal(doubles(BIGHA_MAX_STATE_DIM));
  r.map_id(full_string<BIGHA_MAX_ID_LENGTH>('i'));
  r.options().lcr(doubles(BIGHA_MAX_STATE_DIM));
  r.options().planner(wire::PLANNER_BIDIRECTIONAL);
  r.options().goal_samples(3);  // a 4-byte field before an 8-byte one (seed): alignment matters
  r.options().seed(7);
  r.replaces(full_string<BIGHA_MAX_ID_LENGTH>('p'));
  expect_read_whole<wire::PlanRequestPubSubType>(r, wire::plan_request_schema());

  wire::PlanCancel c;
  c.request_id(full_string<BIGHA_MAX_ID_LENGTH>('c'));
  expect_read_whole<wire::PlanCancelPubSubType>(c, wire::plan_cancel_schema());

  wire::MapUpdate m;
  m.map_id(full_string<BIGHA_MAX_ID_LENGTH>('x'));
  m.traversability(std::vector<uint8_t>(1001, 255));  // odd: the floats after it are aligned
  m.elevation_m(std::vector<float>(1001, 2.0f));
  expect_read_whole<wire::MapUpdatePubSubType>(m, wire::map_update_schema());

  wire::PlanSolution s;
  s.request_id(full_string<BIGHA_MAX_ID_LENGTH>('r'));
  s.requester(full_string<BIGHA_MAX_IDENTITY_LENGTH>('q'));
  s.daemon(full_string<BIGHA_MAX_ID_LENGTH>('d'));
  wire::PathState state;
  state.state(doubles(BIGHA_MAX_STATE_DIM));
  s.path().assign(BIGHA_MAX_PATH_STATES, state);
  expect_read_whole<wire::PlanSolutionPubSubType>(s, wire::plan_solution_schema());

  wire::PlanStatus st;
  st.request_id(full_string<BIGHA_MAX_ID_LENGTH>('r'));
  st.requester(full_string<BIGHA_MAX_IDENTITY_LENGTH>('q'));
  st.daemon(full_string<BIGHA_MAX_ID_LENGTH>('d'));
  st.message(full_string<BIGHA_MAX_MESSAGE_LENGTH>('w'));
  st.tree_xy_m(std::vector<float>(BIGHA_MAX_TREE_COORDS, 1.5f));
  st.tree_flags(std::vector<uint8_t>(BIGHA_MAX_TREE_EDGES, 3));
  expect_read_whole<wire::PlanStatusPubSubType>(st, wire::plan_status_schema());

  wire::DaemonStatus d;
  d.daemon(full_string<BIGHA_MAX_ID_LENGTH>('d'));
  d.pool(full_string<BIGHA_MAX_ID_LENGTH>('p'));
  wire::MapVersion v;
  v.map_id(full_string<BIGHA_MAX_ID_LENGTH>('m'));
  v.owner(full_string<BIGHA_MAX_IDENTITY_LENGTH>('o'));
  d.maps().assign(BIGHA_MAX_MAPS_LISTED, v);
  wire::MapRejection j;
  j.map_id(full_string<BIGHA_MAX_ID_LENGTH>('m'));
  j.publisher(full_string<BIGHA_MAX_IDENTITY_LENGTH>('p'));
  j.reason(full_string<BIGHA_MAX_MESSAGE_LENGTH>('r'));
  d.map_rejections().assign(BIGHA_MAX_REFUSALS_LISTED, j);
  wire::PeerRefusal f;
  f.peer(full_string<BIGHA_MAX_IDENTITY_LENGTH>('p'));
  f.topic(full_string<BIGHA_MAX_ID_LENGTH>('t'));
  f.reason(full_string<BIGHA_MAX_MESSAGE_LENGTH>('r'));
  d.refusals().assign(BIGHA_MAX_REFUSALS_LISTED, f);
  expect_read_whole<wire::DaemonStatusPubSubType>(d, wire::daemon_status_schema());
}

// The schemas' largest sizes are the generated ones to the byte: a bound or a field other than the
// IDL's would change them.
template <class Sample>
void expect_max_size_matches(const wire::WireSchema& schema) {
  EXPECT_EQ(wire::max_payload_bytes(schema), Sample::getMaxCdrSerializedSize() + 4) << schema.name;
}

TEST(WireGuard, SchemaBoundsAreTheIdlBounds) {
  expect_max_size_matches<wire::PlanRequest>(wire::plan_request_schema());
  expect_max_size_matches<wire::PlanCancel>(wire::plan_cancel_schema());
  expect_max_size_matches<wire::MapUpdate>(wire::map_update_schema());
  expect_max_size_matches<wire::PlanStatus>(wire::plan_status_schema());
  expect_max_size_matches<wire::PlanSolution>(wire::plan_solution_schema());
  expect_max_size_matches<wire::DaemonStatus>(wire::daemon_status_schema());
}

// A hand-made little-endian XCDR1 payload that starts with one string of `length` characters.
Payload string_first(std::size_t length, const std::vector<uint8_t>& rest = {}) {
  Payload p(static_cast<uint32_t>(4 + 4 + length + 1 + 3 + rest.size()));
  uint8_t* d = p.data;
  d[0] = 0, d[1] = 1, d[2] = d[3] = 0;
  const uint32_t n = static_cast<uint32_t>(length + 1);
  std::memcpy(d + 4, &n, 4);
  std::memset(d + 8, 'a', length);
  d[8 + length] = 0;
  std::size_t at = (4 + length + 1 + 3) / 4 * 4 + 4;
  if (!rest.empty()) std::memcpy(d + at, rest.data(), rest.size());  // memcpy of a null vector's data is undefined
  p.length = static_cast<uint32_t>(at + rest.size());
  return p;
}

TEST(WireGuard, LongKeysAndStringsAreRefusedNamingTheField) {
  const Payload map_id = string_first(300, std::vector<uint8_t>(200, 0));
  const std::string why = wire::check_payload(wire::map_update_schema(), map_id.data, map_id.length).refusal;
  EXPECT_NE(why.find("MapUpdate.map_id: 300 characters, more than the bound 64"), std::string::npos) << why;
  const Payload name = string_first(256, std::vector<uint8_t>(400, 0));
  EXPECT_NE(wire::check_payload(wire::daemon_status_schema(), name.data, name.length).refusal.find("DaemonStatus.daemon"),
            std::string::npos);
  const Payload at_bound = string_first(BIGHA_MAX_ID_LENGTH);
  EXPECT_EQ(wire::check_payload(wire::plan_cancel_schema(), at_bound.data, at_bound.length).refusal, "");
  const Payload past = string_first(BIGHA_MAX_ID_LENGTH + 1);
  EXPECT_NE(wire::check_payload(wire::plan_cancel_schema(), past.data, past.length).refusal, "");
}

TEST(WireGuard, OtherEncodingsAndLongSequencesAreRefused) {
  wire::PlanRequest r;
  r.start(doubles(BIGHA_MAX_STATE_DIM));
  Payload p = serialized<wire::PlanRequestPubSubType>(r);
  p.data[1] = 0x07;  // PLAIN_CDR2 little endian
  EXPECT_NE(wire::check_payload(wire::plan_request_schema(), p.data, p.length).refusal.find("not XCDR1"), std::string::npos);
  // A sequence beyond its bound: the generated encoder writes it, the guard refuses it.
  r.start(doubles(BIGHA_MAX_STATE_DIM + 1));
  Payload q = serialized<wire::PlanRequestPubSubType>(r);
  EXPECT_NE(wire::check_payload(wire::plan_request_schema(), q.data, q.length).refusal.find("PlanRequest.start: 9 elements"),
            std::string::npos);
}

TEST(WireGuard, GuardedTypeRefusesOnBothWaysAndCounts) {
  auto log = std::make_shared<wire::RefusalLog>();
  wire::GuardedType<wire::PlanRequestPubSubType> guarded(wire::plan_request_schema(), log);
  wire::PlanRequest r;
  r.start(doubles(BIGHA_MAX_STATE_DIM + 1));
  Payload out(guarded.getSerializedSizeProvider(&r)());
  EXPECT_FALSE(guarded.serialize(&r, &out)) << "this process never sends what peers must refuse";
  Payload in = serialized<wire::PlanRequestPubSubType>(r);
  wire::PlanRequest decoded;
  EXPECT_FALSE(guarded.deserialize(&in, &decoded));
  EXPECT_EQ(log->count(), 2u);
  ASSERT_EQ(log->recent().size(), 2u);
  EXPECT_NE(log->recent().back().reason.find("PlanRequest.start"), std::string::npos);
  EXPECT_EQ(guarded.m_typeSize, wire::accepted_payload_bytes(wire::plan_request_schema()));
  EXPECT_LE(guarded.m_typeSize, 2 * wire::max_payload_bytes(wire::plan_request_schema()) + 4);
}

TEST(WireGuard, AMapBeyondALoweredBoundIsDecodedWithoutItsLayers) {
  auto log = std::make_shared<wire::RefusalLog>();
  const wire::WireSchema lowered =
      wire::map_update_schema_within(100);
  wire::GuardedType<wire::MapUpdatePubSubType> guarded(lowered, log);
  wire::MapUpdate m;
  m.map_id("big");
  m.version(3);
  m.width(20);
  m.height(20);
  m.traversability(std::vector<uint8_t>(400, 255));
  Payload p = serialized<wire::MapUpdatePubSubType>(m);
  wire::MapUpdate decoded;
  ASSERT_TRUE(guarded.deserialize(&p, &decoded));
  EXPECT_EQ(decoded.map_id(), "big");
  EXPECT_EQ(decoded.version(), 3u);
  EXPECT_EQ(decoded.width() * decoded.height(), 400u) << "the header says what the daemon refuses";
  EXPECT_TRUE(decoded.traversability().empty()) << "the layers beyond the lowered bound are never decoded";
  EXPECT_EQ(log->count(), 0u);
  // Beyond the wire's own bound it is refused whole.
  EXPECT_LT(guarded.m_typeSize, wire::max_payload_bytes(wire::map_update_schema()));
}

}  // namespace
