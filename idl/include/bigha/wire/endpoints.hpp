#pragma once
// The one place bigha makes DDS readers and writers: the project's QoS (topics.hpp) for each topic,
// a partition on a publisher's or subscriber's QoS, one refusal message for an endpoint Fast DDS will
// not make (in secure mode almost always the permissions), and a write that reports Fast CDR's
// exceptions as a failed write. Publishers themselves come from wire::create_publisher
// (participant.hpp), which keeps the Fast DDS 2.9.1 teardown work-around in one place.
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/status/StatusMask.hpp>

#include "bigha/wire/topics.hpp"

namespace eprosima::fastdds::dds {
class DataReader;
class DataReaderListener;
class DataWriter;
class DataWriterListener;
class Publisher;
class Subscriber;
class Topic;
class TopicDescription;
}  // namespace eprosima::fastdds::dds

namespace bigha::wire {

// Who makes the endpoints, for the refusal message: empty subject in plain mode; in secure mode the
// subject of the participant's certificate and its security folder.
struct EndpointOwner {
  std::string security_subject;
  std::string security_dir;
};

// Fast DDS refused to make an endpoint; what() is endpoint_refusal()'s message.
struct EndpointRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Plain mode: "cannot create a DDS writer of <topic>". Secure mode: "this participant is not
// permitted to publish <topic> (DDS Security permissions of certificate '<subject>'...)".
std::string endpoint_refusal(const EndpointOwner& owner, bool writer, const std::string& topic);

// `qos` with `partition` added (PublisherQos or SubscriberQos).
template <class Qos>
Qos with_partition(Qos qos, const std::string& partition) {
  qos.partition().push_back(partition.c_str());
  return qos;
}

// A reader of `topic` with reader_qos(kind, limits). Throws EndpointRefused.
eprosima::fastdds::dds::DataReader* create_reader(const EndpointOwner& owner, eprosima::fastdds::dds::Subscriber* subscriber,
                                                  eprosima::fastdds::dds::TopicDescription* topic, TopicKind kind,
                                                  eprosima::fastdds::dds::DataReaderListener* listener,
                                                  const ReaderLimits& limits = {});

// A writer of `topic` with writer_qos(kind, per_identity) and `user_data` (USER_DATA QoS, e.g.
// kReadersFirstUserData); a listener hears publication_matched only. Throws EndpointRefused.
eprosima::fastdds::dds::DataWriter* create_writer(const EndpointOwner& owner, eprosima::fastdds::dds::Publisher* publisher,
                                                  eprosima::fastdds::dds::Topic* topic, TopicKind kind,
                                                  eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
                                                  bool per_identity = false, std::string_view user_data = {});

// Writes `sample`; false when Fast DDS refuses it or Fast CDR throws (a sample that does not fit its
// buffers), and for a null writer.
bool write_sample(eprosima::fastdds::dds::DataWriter* writer, void* sample) noexcept;

}  // namespace bigha::wire
