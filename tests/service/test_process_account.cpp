// Limits count processes, not participants (wire::process_account): the layout of the GUID prefix
// it relies on, checked against participants Fast DDS really makes (not enabled, so nothing is sent).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantFactoryQos.hpp>

#include "bigha/wire/identity.hpp"

namespace fdds = eprosima::fastdds::dds;
using bigha::wire::GuidPrefix;
using bigha::wire::participant_identity;
using bigha::wire::process_account;

namespace {

GuidPrefix prefix(std::initializer_list<int> bytes) {
  GuidPrefix p;
  int i = 0;
  for (int b : bytes) p.value[i++] = static_cast<uint8_t>(b);
  return p;
}

}  // namespace

TEST(ProcessAccount, ParticipantsOfOneFastDdsProcessShareOneAccount) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantFactoryQos qos;
  qos.entity_factory().autoenable_created_entities = false;  // a GUID, and no traffic
  ASSERT_EQ(factory->set_qos(qos), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  std::vector<fdds::DomainParticipant*> participants;
  for (int i = 0; i < 8; ++i) {
    participants.push_back(factory->create_participant(231, fdds::PARTICIPANT_QOS_DEFAULT));
    ASSERT_NE(participants.back(), nullptr);
  }
  const GuidPrefix first = participants[0]->guid().guidPrefix;
  for (auto* p : participants) {
    const GuidPrefix g = p->guid().guidPrefix;
    EXPECT_EQ(process_account(g), process_account(first)) << participant_identity(g);
    if (p != participants[0]) {
      EXPECT_NE(participant_identity(g), participant_identity(first)) << "participants differ";
    }
  }
  EXPECT_EQ(process_account(first).size(), std::string("process:").size() + 16) << "vendor, host and process bytes";
  for (auto* p : participants) EXPECT_EQ(factory->delete_participant(p), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
}

TEST(ProcessAccount, FastDdsProcessesOnOneHostDiffer) {
  // Same vendor and host id, another process value (bytes 4-7): another account.
  const GuidPrefix a = prefix({0x01, 0x0f, 0x12, 0x34, 0x01, 0x02, 0x03, 0x04, 0x01, 0, 0, 0});
  const GuidPrefix a2 = prefix({0x01, 0x0f, 0x12, 0x34, 0x01, 0x02, 0x03, 0x04, 0x02, 0, 0, 0});
  const GuidPrefix b = prefix({0x01, 0x0f, 0x12, 0x34, 0x01, 0x02, 0x03, 0x05, 0x01, 0, 0, 0});
  EXPECT_EQ(process_account(a), "process:010f123401020304");
  EXPECT_EQ(process_account(a), process_account(a2));
  EXPECT_NE(process_account(a), process_account(b));
}

TEST(ProcessAccount, CycloneKeepsItsDomainInstanceBytesOtherVendorsTheParticipant) {
  // Cyclone DDS: vendor 01.10 and two bytes of its per-process hash; the rest counts participants.
  const GuidPrefix c1 = prefix({0x01, 0x10, 0xab, 0xcd, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x01});
  const GuidPrefix c2 = prefix({0x01, 0x10, 0xab, 0xcd, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x02});
  EXPECT_EQ(process_account(c1), "process:0110abcd");
  EXPECT_EQ(process_account(c1), process_account(c2));
  // An unknown vendor's layout says nothing about processes: each participant is its own account.
  const GuidPrefix o1 = prefix({0x01, 0x01, 0xab, 0xcd, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x01});
  const GuidPrefix o2 = prefix({0x01, 0x01, 0xab, 0xcd, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x02});
  EXPECT_NE(process_account(o1), process_account(o2));
  EXPECT_EQ(process_account(o1), "process:0101abcd1122334455667701");
}
