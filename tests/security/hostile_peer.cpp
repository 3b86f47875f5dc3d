#include "hostile_peer.hpp"

#include <atomic>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "bigha/wire/identity.hpp"
#include "bigha/wire/topics.hpp"

namespace bigha::security_test {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::rtps::InstanceHandle_t;

// ---- CdrBuilder -------------------------------------------------------------------------------
CdrBuilder::CdrBuilder() : bytes_{0, 1, 0, 0} {}  // CDR little endian
void CdrBuilder::align(std::size_t n) {
  while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
}
CdrBuilder& CdrBuilder::u8(uint8_t v) {
  bytes_.push_back(v);
  return *this;
}
CdrBuilder& CdrBuilder::u32(uint32_t v) {
  align(4);
  for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  return *this;
}
CdrBuilder& CdrBuilder::u64(uint64_t v) {
  align(8);
  for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  return *this;
}
CdrBuilder& CdrBuilder::f64(double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  return u64(bits);
}
CdrBuilder& CdrBuilder::string(const std::string& s) {
  u32(static_cast<uint32_t>(s.size() + 1));
  bytes_.insert(bytes_.end(), s.begin(), s.end());
  bytes_.push_back(0);
  return *this;
}
CdrBuilder& CdrBuilder::doubles(const std::vector<double>& v) {
  u32(static_cast<uint32_t>(v.size()));
  for (double d : v) f64(d);
  return *this;
}
CdrBuilder& CdrBuilder::octets(uint32_t count, uint8_t value) {
  u32(count);
  bytes_.insert(bytes_.end(), count, value);
  return *this;
}
CdrBuilder& CdrBuilder::floats(uint32_t count, float value) {
  u32(count);
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  for (uint32_t i = 0; i < count; ++i) {
    for (int b = 0; b < 4; ++b) bytes_.push_back(static_cast<uint8_t>(bits >> (8 * b)));
  }
  return *this;
}

std::vector<uint8_t> RawRequest::encode() const {
  CdrBuilder b;
  b.string(request_id).string(target_daemon).string(model).doubles(start).doubles(goal);
  b.f64(1.0).f64(0.5).f64(0.3).f64(1e9);  // tolerance
  b.f64(0).f64(0).u32(0);                  // footprint: default (no polygon)
  b.string(map_id).u64(0);                 // map, min version
  b.u64(max_expansions_per_direction).u64(0).f64(0);  // budget
  // options: planner BIDIRECTIONAL, schedule DAEMON_CHOICE, variant IGHA, fixed_level 2, levels 0 (default),
  // hysteresis -1, lcr, near_meet EXACT, goal_samples 0, seed 1, no debug trees, heuristic MODEL, no partial path
  b.u32(2).u32(0).u32(0).u32(2).u32(0).u32(static_cast<uint32_t>(-1)).doubles({}).u32(0).u32(0).u64(1).u32(0).u32(0).u8(0);
  b.string(replaces);
  b.f64(0).f64(0).f64(0).f64(0);  // start_tolerance: the start itself
  b.string("");                   // vehicle: the model's defaults
  b.u8(0);                        // warm_start: no
  b.u8(0);                        // watch: no
  return b.bytes();
}

std::vector<uint8_t> RawMap::encode() const {
  CdrBuilder b;
  b.string(map_id).u32(epoch).u64(version).u32(0 /*MAP_FULL*/).u64(0);
  b.f64(0.1).f64(0).f64(0).u32(width).u32(height).u32(0).u32(0);
  b.u8(0);  // allow_unknown
  b.octets(cells, 255).floats(elevation_cells, 0.0f).octets(0, 0);  // no unknown layer
  return b.bytes();
}

std::vector<uint8_t> raw_daemon_status(const std::string& name, const std::string& pool) {
  CdrBuilder b;
  b.string(name).string(pool).f64(1.0).u32(2).u32(0).u32(0).u64(0);
  b.u32(0);                 // maps
  b.f64(0).f64(0.5);        // expansions/s, period
  b.u32(0);                 // map rejections
  b.u64(0).u64(0).u64(0).u64(0).u64(0);
  b.u32(0);                 // refusals
  b.u64(4194304);
  b.u32(0);                 // vehicles
  return b.bytes();
}

// ---- a type that sends and receives raw bytes under a bigha type's name -------------------------
namespace {

struct RawSample {
  std::vector<uint8_t> bytes;
};

class RawType : public dds::TopicDataType {
 public:
  RawType(const std::string& name, bool keyed) {
    setName(name.c_str());
    m_typeSize = 128u * 1024u * 1024u;
    m_isGetKeyDefined = keyed;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& b = static_cast<RawSample*>(data)->bytes;
    if (payload->max_size < b.size()) payload->reserve(static_cast<uint32_t>(b.size()));
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<uint32_t>(b.size());
    payload->encapsulation = b.size() > 1 && b[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    const uint32_t n = static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size());
    return [n] { return n; };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  // The instance: a hash of the payload's first string (the key of both keyed bigha types).
  bool getKey(void* data, InstanceHandle_t* handle, bool) override {
    const auto& b = static_cast<RawSample*>(data)->bytes;
    const std::string key(b.begin() + std::min<std::size_t>(b.size(), 8), b.end());
    const std::size_t first = key.find('\0');
    std::string name = key.substr(0, first);
    const std::size_t h1 = std::hash<std::string>{}(name);
    name.push_back('#');
    const std::size_t h2 = std::hash<std::string>{}(name);
    std::memcpy(handle->value, &h1, 8);
    std::memcpy(handle->value + 8, &h2, 8);
    return true;
  }
};

struct Endpoints {
  wire::TopicKind kind;
  const char* type;
  bool keyed;
};

Endpoints of(const std::string& topic) {
  if (topic == wire::kPlanRequestTopic) return {wire::TopicKind::kPlanRequest, "bigha::wire::PlanRequest", false};
  if (topic == wire::kPlanCancelTopic) return {wire::TopicKind::kPlanCancel, "bigha::wire::PlanCancel", false};
  if (topic == wire::kMapUpdateTopic) return {wire::TopicKind::kMapUpdate, "bigha::wire::MapUpdate", true};
  if (topic == wire::kPlanSolutionTopic) return {wire::TopicKind::kPlanSolution, "bigha::wire::PlanSolution", false};
  if (topic == wire::kPlanStatusTopic) return {wire::TopicKind::kPlanStatus, "bigha::wire::PlanStatus", false};
  if (topic == wire::kDaemonStatusTopic) return {wire::TopicKind::kDaemonStatus, "bigha::wire::DaemonStatus", true};
  throw std::invalid_argument("not a bigha topic: " + topic);
}

class RawListener : public dds::DataReaderListener {
 public:
  explicit RawListener(std::function<void(const std::vector<uint8_t>&, const dds::SampleInfo&)> fn) : fn_(std::move(fn)) {}
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override { matched = s.current_count; }
  std::atomic<int> matched{0};
  void on_data_available(dds::DataReader* reader) override {
    RawSample s;
    dds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) fn_(s.bytes, info);
    }
  }

 private:
  std::function<void(const std::vector<uint8_t>&, const dds::SampleInfo&)> fn_;
};

class CountingWriterListener : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override { matched = s.current_count; }
  std::atomic<int> matched{0};
};

}  // namespace

struct HostilePeer::Impl {
  std::map<std::string, std::unique_ptr<RawListener>> listeners;
  std::map<std::string, std::unique_ptr<CountingWriterListener>> writer_listeners;
  wire::ParticipantPtr participant;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::Topic*> topics;
  std::map<std::string, dds::DataWriter*> writers;
  std::mutex mutex;

  dds::Topic* topic(const std::string& name) {
    auto it = topics.find(name);
    if (it != topics.end()) return it->second;
    const Endpoints e = of(name);
    dds::TypeSupport type(new RawType(e.type, e.keyed));
    type.register_type(participant.get());
    dds::Topic* t = participant->create_topic(name, e.type, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("hostile peer: no topic " + name);
    return topics[name] = t;
  }
  dds::DataWriter* writer(const std::string& name) {
    auto it = writers.find(name);
    if (it != writers.end()) return it->second;
    auto listener = std::make_unique<CountingWriterListener>();
    dds::DataWriter* w = publisher->create_datawriter(topic(name), wire::writer_qos(of(name).kind), listener.get());
    if (w == nullptr) throw std::runtime_error("hostile peer: no writer of " + name);
    writer_listeners[name] = std::move(listener);
    return writers[name] = w;
  }
};

HostilePeer::HostilePeer(int domain, const std::string& name, const std::string& partition, const std::string& security_dir)
    : impl_(std::make_unique<Impl>()) {
  wire::ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = "hostile/" + name;
  pc.security_dir = security_dir;
  impl_->participant = wire::create_participant(pc);
  const std::string p = partition.empty() ? wire::pool_partition(wire::kDefaultPool) : partition;
  dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
  pq.partition().push_back(p.c_str());
  impl_->publisher = wire::create_publisher(impl_->participant, pq);
  dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
  sq.partition().push_back(p.c_str());
  impl_->subscriber = impl_->participant->create_subscriber(sq);
}

HostilePeer::~HostilePeer() { impl_->participant.reset(); }

bool HostilePeer::send(const std::string& topic, const std::vector<uint8_t>& payload) {
  std::lock_guard lock(impl_->mutex);
  RawSample s{payload};
  return impl_->writer(topic)->write(&s);
}

bool HostilePeer::wait_matched(const std::string& topic, int count, std::chrono::milliseconds timeout) {
  CountingWriterListener* listener;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->writer(topic);
    listener = impl_->writer_listeners[topic].get();
  }
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (listener->matched < count) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void HostilePeer::read(const std::string& topic, std::function<void(const std::vector<uint8_t>&, const Info&)> on_sample) {
  std::lock_guard lock(impl_->mutex);
  auto listener = std::make_unique<RawListener>(std::move(on_sample));
  dds::DataReaderQos qos = wire::reader_qos(of(topic).kind);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  if (impl_->subscriber->create_datareader(impl_->topic(topic), qos, listener.get()) == nullptr) {
    throw std::runtime_error("hostile peer: no reader of " + topic);
  }
  impl_->listeners[topic] = std::move(listener);
}

bool HostilePeer::wait_reading(const std::string& topic, int count, std::chrono::milliseconds timeout) {
  RawListener* listener;
  {
    std::lock_guard lock(impl_->mutex);
    auto it = impl_->listeners.find(topic);
    if (it == impl_->listeners.end()) return false;
    listener = it->second.get();
  }
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (listener->matched < count) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void HostilePeer::stall(const std::string& topic) {
  std::lock_guard lock(impl_->mutex);
  dds::DataReaderQos qos = wire::reader_qos(of(topic).kind);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = 1;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = 1;
  qos.resource_limits().allocated_samples = 1;
  if (impl_->subscriber->create_datareader(impl_->topic(topic), qos, nullptr) == nullptr) {
    throw std::runtime_error("hostile peer: no stalled reader of " + topic);
  }
}

std::string HostilePeer::identity() const { return wire::participant_identity(impl_->participant->guid().guidPrefix); }

std::string HostilePeer::account() const { return wire::process_account(impl_->participant->guid().guidPrefix); }

SeenRequest decode_request(const std::vector<uint8_t>& payload, const HostilePeer::Info& info) {
  SeenRequest r;
  r.participant = wire::participant_of(info.publication_handle);
  if (payload.size() >= 8) {
    uint32_t n;
    std::memcpy(&n, payload.data() + 4, 4);
    if (n > 0 && 8 + n <= payload.size()) r.request_id.assign(reinterpret_cast<const char*>(payload.data() + 8), n - 1);
  }
  return r;
}

RequestSpy::RequestSpy(HostilePeer& peer) {
  peer.read(wire::kPlanRequestTopic, [this](const std::vector<uint8_t>& payload, const HostilePeer::Info& info) {
    {
      std::lock_guard lock(mutex_);
      seen_.push_back(decode_request(payload, info));
    }
    arrived_.notify_all();
  });
  if (!peer.wait_reading(wire::kPlanRequestTopic, 1, std::chrono::seconds(10))) {
    throw std::runtime_error("the spy's reader matched no request writer");
  }
}

SeenRequest RequestSpy::await(const std::string& request_id, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  const auto it = [&] { return std::find_if(seen_.begin(), seen_.end(), [&](const SeenRequest& r) { return r.request_id == request_id; }); };
  if (!arrived_.wait_for(lock, timeout, [&] { return it() != seen_.end(); })) {
    throw std::runtime_error("the spy did not read request '" + request_id + "'");
  }
  return *it();
}

RssSampler::RssSampler(int pid) : pid_(pid), baseline_(rss_mib(pid)), peak_(baseline_), thread_([this] {
  while (!stop_) {
    peak_ = std::max<double>(peak_, rss_mib(pid_));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}) {}

RssSampler::~RssSampler() { stop(); }

double RssSampler::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  return peak_;
}

double rss_mib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1;
}

}  // namespace bigha::security_test
