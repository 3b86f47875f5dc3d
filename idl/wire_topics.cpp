#include "bigha/wire/wire_topics.hpp"

#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "bigha/wire/bighaPubSubTypes.h"
#include "bigha/wire/guarded_type.hpp"
#include "bigha/wire/topics.hpp"
#include "bigha/wire/wire_schemas.hpp"

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;

namespace {

template <class Generated>
dds::Topic* make_topic(dds::DomainParticipant* participant, const char* name, WireSchema schema,
                       std::shared_ptr<RefusalLog> log) {
  dds::TypeSupport type(new GuardedType<Generated>(std::move(schema), std::move(log)));
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("cannot register the type of ") + name);
  }
  dds::Topic* topic = participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error(std::string("cannot create DDS topic ") + name);
  return topic;
}

}  // namespace

WireTopics make_wire_topics(dds::DomainParticipant* participant, std::shared_ptr<RefusalLog> log, const TypeBounds& bounds) {
  WireSchema maps = map_update_schema_within(bounds.max_map_cells);
  WireTopics t;
  t.request = make_topic<PlanRequestPubSubType>(participant, kPlanRequestTopic, plan_request_schema(), log);
  t.cancel = make_topic<PlanCancelPubSubType>(participant, kPlanCancelTopic, plan_cancel_schema(), log);
  t.map = make_topic<MapUpdatePubSubType>(participant, kMapUpdateTopic, std::move(maps), log);
  t.solution = make_topic<PlanSolutionPubSubType>(participant, kPlanSolutionTopic, plan_solution_schema(), log);
  t.status = make_topic<PlanStatusPubSubType>(participant, kPlanStatusTopic, plan_status_schema(), log);
  t.daemon_status = make_topic<DaemonStatusPubSubType>(participant, kDaemonStatusTopic, daemon_status_schema(), log);
  t.validity = make_topic<PathValidityPubSubType>(participant, kPathValidityTopic, path_validity_schema(), log);
  return t;
}

}  // namespace bigha::wire
