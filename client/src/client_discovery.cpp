#include <algorithm>

#include "client_impl.hpp"
#include "wire_messages.hpp"

// Discovery and liveness: the daemons this client hears, which of them are usable, and the one a
// request goes to.
namespace bigha {

using namespace client_detail;

void Client::Impl::on_daemon_status(const wire::DaemonStatus& s, const Info& info) {
  daemons->heard(from_wire(s), wire::participant_of(info.publication_handle), s.status_period_s());
}

// A daemon is usable once its request reader matched this client's writer (what a request needs
// to reach it) and this client's answer readers matched its writers. The daemon holds a request's
// answers until its writers matched this client's readers; with both sides matched before the
// request leaves, no answer is written before this client can take it (a reader not yet matched
// drops it, and the writer's keep-last history may not keep it until the reader asks again).
bool Client::Impl::usable(const DaemonDirectory::Seen& d) const {
  return request_listener.peers.has(d.participant) && status_listener && status_listener->peers.has(d.participant) &&
         solution_listener && solution_listener->peers.has(d.participant);
}

std::vector<DaemonInfo> Client::Impl::live_infos() const {
  std::vector<DaemonInfo> out;
  for (auto& d : daemons->live()) out.push_back(d.info);
  return out;
}

// Waits until a live daemon (the named one, if any) is there and, with `matched`, usable.
std::vector<DaemonDirectory::Seen> Client::Impl::wait_daemons(double timeout_s, const std::string& wanted, bool matched) const {
  const auto until = Clock::now() + seconds(timeout_s);
  while (true) {
    auto live = daemons->live();
    const bool ok = std::any_of(live.begin(), live.end(), [&](const DaemonDirectory::Seen& d) {
      return (wanted.empty() || d.info.name == wanted) && (!matched || usable(d));
    });
    if (ok || Clock::now() >= until) return live;
    daemons->wait_until(std::min(until, Clock::now() + std::chrono::milliseconds(20)));
  }
}

std::string Client::Impl::no_daemon_message(const std::string& wanted) const {
  return "no bighad" + (wanted.empty() ? std::string() : " named '" + wanted + "'") + " answered on DDS domain " +
         std::to_string(domain_id) + ", pool '" + options.pool + "' within " +
         std::to_string(options.discovery_timeout_s) + " s; start one (`bighad --domain-id " + std::to_string(domain_id) +
         "`) or check --domain-id / BIGHA_DOMAIN_ID" +
         (security_subject.empty()
              ? "; a daemon in secure mode (bighad --security) only talks to clients with a certificate (--security)"
              : "; in secure mode only daemons whose certificates this identity CA signed are seen");
}

// The daemon to send a request to: the named one, or the least loaded of the pool, among those
// whose request reader matched this client's writer.
DaemonDirectory::Seen Client::Impl::pick_daemon() {
  auto live = wait_daemons(options.discovery_timeout_s, options.daemon, true);
  std::vector<DaemonDirectory::Seen> candidates;
  for (auto& d : live) {
    if ((options.daemon.empty() || d.info.name == options.daemon) && usable(d)) candidates.push_back(std::move(d));
  }
  if (candidates.empty()) {
    const bool seen = std::any_of(live.begin(), live.end(), [&](const auto& d) { return options.daemon.empty() || d.info.name == options.daemon; });
    if (seen) {
      throw ClientError("daemon" + (options.daemon.empty() ? std::string("s of pool '") + options.pool + "'" : " '" + options.daemon + "'") +
                        " publish a status, but none has a request reader and answer writers that matched this client within " +
                        std::to_string(options.discovery_timeout_s) + " s (an impostor status, or a daemon still starting)");
    }
    throw ClientError(no_daemon_message(options.daemon));
  }
  auto load = [](const DaemonInfo& d) {
    return static_cast<double>(d.active_requests + d.queued_requests) / std::max<uint32_t>(d.slots, 1);
  };
  return *std::min_element(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) {
    return load(a.info) != load(b.info) ? load(a.info) < load(b.info) : a.info.name < b.info.name;
  });
}

// A reliable volatile writer delivers only to readers it matched when it writes: wait (bounded)
// until `writer`'s peers include every live daemon, or the one given.
void Client::Impl::wait_for_writer_match(const wire::MatchedPeers& peers, const std::vector<wire::GuidPrefix>& participants) const {
  const auto until = Clock::now() + seconds(options.discovery_timeout_s);
  for (const auto& p : participants) peers.wait_for(p, until);
}

std::vector<DaemonInfo> Client::daemons(double timeout_s) const {
  impl_->wait_daemons(timeout_s, "", false);
  return impl_->live_infos();
}

}  // namespace bigha
