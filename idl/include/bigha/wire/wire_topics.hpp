#pragma once
// Registers the bigha types with a participant, guarded (guarded_type.hpp), and creates the seven
// topics; and the one reader listener both sides use.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>

#include "bigha/wire/bigha.h"
#include "bigha/wire/matched_peers.hpp"
#include "bigha/wire/wire_guard.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace bigha::wire {

struct WireTopics {
  eprosima::fastdds::dds::Topic* request = nullptr;
  eprosima::fastdds::dds::Topic* cancel = nullptr;
  eprosima::fastdds::dds::Topic* map = nullptr;
  eprosima::fastdds::dds::Topic* solution = nullptr;
  eprosima::fastdds::dds::Topic* status = nullptr;
  eprosima::fastdds::dds::Topic* daemon_status = nullptr;
  eprosima::fastdds::dds::Topic* validity = nullptr;  // bigha/path_validity
};

// Bounds this participant enforces below the wire's own (a daemon's configured limits).
struct TypeBounds {
  uint32_t max_map_cells = BIGHA_MAX_MAP_CELLS;
};

// Throws std::runtime_error naming the topic that could not be made.
WireTopics make_wire_topics(eprosima::fastdds::dds::DomainParticipant* participant, std::shared_ptr<RefusalLog> log,
                            const TypeBounds& bounds = {});

// Takes every sample as it arrives and hands the valid ones, with their SampleInfo, to `on_sample`;
// tracks the matched writers' participants. Nothing escapes to the DDS thread: an exception of
// `on_sample` is passed to `on_error` with the topic's name.
template <class Sample>
class TakeListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using OnSample = std::function<void(Sample&&, const eprosima::fastdds::dds::SampleInfo&)>;
  using OnError = std::function<void(const std::string& topic, const std::string& what)>;

  TakeListener(OnSample on_sample, OnError on_error) : on_sample_(std::move(on_sample)), on_error_(std::move(on_error)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    try {
      // One sample at a time, so that a large one (a map) is moved out, not copied.
      auto sample = std::make_unique<Sample>();
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(sample.get(), &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        try {
          on_sample_(std::move(*sample), info);
        } catch (const std::exception& e) {
          report(reader, e.what());
        } catch (...) {
          report(reader, "unknown exception");
        }
        *sample = Sample();
      }
    } catch (...) {
      report(reader, "the DDS reader failed to take a sample");
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    try {
      peers.update(status.last_publication_handle, status.current_count_change);
    } catch (...) {
    }
  }

  MatchedPeers peers;  // the participants of the writers this reader matched

 private:
  void report(eprosima::fastdds::dds::DataReader* reader, const char* what) noexcept {
    try {
      if (on_error_) on_error_(reader->get_topicdescription()->get_name(), what);
    } catch (...) {
    }
  }
  OnSample on_sample_;
  OnError on_error_;
};

}  // namespace bigha::wire
