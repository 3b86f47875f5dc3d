#include "bigha/wire/endpoints.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>

namespace bigha::wire {

namespace dds = eprosima::fastdds::dds;

std::string endpoint_refusal(const EndpointOwner& owner, bool writer, const std::string& topic) {
  if (owner.security_subject.empty()) {
    return std::string("cannot create a DDS ") + (writer ? "writer" : "reader") + " of " + topic;
  }
  std::string message = std::string("this participant is not permitted to ") + (writer ? "publish " : "subscribe to ") + topic +
                        " (DDS Security permissions of certificate '" + owner.security_subject + "'";
  if (!owner.security_dir.empty()) message += "; " + owner.security_dir + "/permissions.p7s must grant it";
  return message + ")";
}

dds::DataReader* create_reader(const EndpointOwner& owner, dds::Subscriber* subscriber, dds::TopicDescription* topic,
                               TopicKind kind, dds::DataReaderListener* listener, const ReaderLimits& limits) {
  dds::DataReader* reader = subscriber->create_datareader(topic, reader_qos(kind, limits), listener, dds::StatusMask::all());
  if (reader == nullptr) throw EndpointRefused(endpoint_refusal(owner, false, topic->get_name()));
  return reader;
}

dds::DataWriter* create_writer(const EndpointOwner& owner, dds::Publisher* publisher, dds::Topic* topic, TopicKind kind,
                               dds::DataWriterListener* listener, bool per_identity, std::string_view user_data) {
  dds::DataWriterQos qos = writer_qos(kind, per_identity);
  if (!user_data.empty()) qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
  dds::DataWriter* writer = publisher->create_datawriter(topic, qos, listener,
                                                         listener ? dds::StatusMask::publication_matched() : dds::StatusMask::none());
  if (writer == nullptr) throw EndpointRefused(endpoint_refusal(owner, true, topic->get_name()));
  return writer;
}

bool write_sample(dds::DataWriter* writer, void* sample) noexcept {
  if (writer == nullptr) return false;
  try {
    return writer->write(sample);
  } catch (...) {
    return false;
  }
}

}  // namespace bigha::wire
