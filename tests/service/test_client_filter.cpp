// The requester content filter reads the requester straight from serialized samples: check it
// against what the generated type support writes for both filtered topics.
#include "bigha/wire/client_filter.hpp"

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "bigha/wire/bighaPubSubTypes.h"

namespace {

using namespace bigha;

template <class PubSub, class Sample>
eprosima::fastrtps::rtps::SerializedPayload_t serialized(Sample sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload;
}

TEST(ClientFilter, ReadsTheRequesterOfStatusesAndSolutions) {
  wire::PlanStatus status;
  status.request_id("vehicle-7-1234");
  status.requester("vehicle-7");
  status.message("a message that follows");
  auto p = serialized<wire::PlanStatusPubSubType>(status);
  std::string_view id;
  ASSERT_TRUE(wire::second_cdr_string(p.data, p.length, id));
  EXPECT_EQ(id, "vehicle-7");

  wire::PlanSolution solution;
  solution.request_id("r");  // 1 + NUL bytes: the requester's length starts after padding
  solution.requester("another client");
  solution.path().resize(3);
  auto q = serialized<wire::PlanSolutionPubSubType>(solution);
  ASSERT_TRUE(wire::second_cdr_string(q.data, q.length, id));
  EXPECT_EQ(id, "another client");
}

TEST(ClientFilter, RefusesMalformedPayloads) {
  wire::PlanStatus status;
  status.request_id("request");
  status.requester("client");
  auto p = serialized<wire::PlanStatusPubSubType>(status);
  std::string_view id;
  for (uint32_t cut = 0; cut < 4 + 4 + 8 + 4 + 6; ++cut) {
    EXPECT_FALSE(wire::second_cdr_string(p.data, cut, id)) << "truncated to " << cut << " bytes";
  }
  EXPECT_FALSE(wire::second_cdr_string(nullptr, 100, id));
  p.data[0] = 0x7f;  // not a CDR encapsulation
  EXPECT_FALSE(wire::second_cdr_string(p.data, p.length, id));
}

}  // namespace
