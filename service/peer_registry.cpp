#include "peer_registry.hpp"

#include <set>

#include "bigha/wire/topics.hpp"

namespace bigha::service {

using eprosima::fastrtps::rtps::GUID_t;

PeerRegistry::PeerRegistry(bool secure, std::string pool) : secure_(secure), pool_(std::move(pool)) {}

void PeerRegistry::writer_seen(const GUID_t& writer, const std::vector<std::string>& partitions,
                               const std::vector<uint8_t>& user_data) {
  {
    std::lock_guard lock(mutex_);
    if (wire::declares_readers_first(user_data)) {
      readers_first_.insert(writer);
    } else {
      readers_first_.erase(writer);
    }
  }
  if (!secure_) return;
  std::optional<std::string> subject;
  int named = 0;
  for (const auto& p : partitions) {
    if (auto s = wire::subject_of_partition(pool_, p)) {
      subject = std::move(s);
      ++named;
    }
  }
  std::lock_guard lock(mutex_);
  // Exactly one identity partition: a writer in two would speak for two subjects.
  if (named == 1) {
    subject_of_writer_[writer] = wire::subject_identity(*subject);
  } else {
    subject_of_writer_.erase(writer);
  }
}

void PeerRegistry::writer_gone(const GUID_t& writer) {
  std::lock_guard lock(mutex_);
  subject_of_writer_.erase(writer);
  readers_first_.erase(writer);
}

std::vector<std::string> PeerRegistry::participant_gone(const wire::GuidPrefix& participant) {
  std::lock_guard lock(mutex_);
  for (auto it = readers_first_.begin(); it != readers_first_.end();) {
    it = it->guidPrefix == participant ? readers_first_.erase(it) : std::next(it);
  }
  std::set<std::string> lost;
  for (auto it = subject_of_writer_.begin(); it != subject_of_writer_.end();) {
    if (it->first.guidPrefix == participant) {
      lost.insert(it->second);
      it = subject_of_writer_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& [writer, subject] : subject_of_writer_) lost.erase(subject);
  return {lost.begin(), lost.end()};
}

std::optional<ReplyRoute> PeerRegistry::route_of(const eprosima::fastrtps::rtps::InstanceHandle_t& publication,
                                                 std::string request_id, std::string* why) const {
  const GUID_t writer = eprosima::fastrtps::rtps::iHandle2GUID(publication);
  ReplyRoute r;
  r.request_id = std::move(request_id);
  r.participant = writer.guidPrefix;
  r.requester = wire::participant_identity(writer.guidPrefix);
  {
    std::lock_guard lock(mutex_);
    r.readers_first = readers_first_.count(writer) > 0;
  }
  if (!secure_) {
    r.identity = r.requester;
    r.account = wire::process_account(writer.guidPrefix);
    return r;
  }
  std::lock_guard lock(mutex_);
  auto it = subject_of_writer_.find(writer);
  if (it == subject_of_writer_.end()) {
    if (why) *why = "its writer names no identity partition (" + wire::identity_partition(pool_, "<subject>") + ")";
    return std::nullopt;
  }
  r.identity = it->second;
  r.account = r.identity;
  return r;
}

bool PeerRegistry::identity_in_use(const std::string& identity) const {
  if (!secure_) return true;
  std::lock_guard lock(mutex_);
  for (const auto& [writer, subject] : subject_of_writer_) {
    if (subject == identity) return true;
  }
  return false;
}

std::size_t PeerRegistry::writers() const {
  std::lock_guard lock(mutex_);
  return subject_of_writer_.size();
}

}  // namespace bigha::service
