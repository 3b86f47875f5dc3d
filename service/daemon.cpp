#include "daemon.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "bigha/wire/bigha.h"
#include "bigha/wire/identity.hpp"
#include "bigha/wire/topics.hpp"
#include "builtin_maps.hpp"
#include "client_rate_limiter.hpp"
#include "config_loader.hpp"
#include "daemon_endpoints.hpp"
#include "map_store.hpp"
#include "memory_budget.hpp"
#include "peer_registry.hpp"
#include "pool_membership.hpp"
#include "reply_outbox.hpp"
#include "request_validation.hpp"
#include "session_pool.hpp"
#include "vehicle_profiles.hpp"
#include "watch_checker.hpp"
#include "wire_convert.hpp"

namespace bigha::service {

using Clock = std::chrono::steady_clock;
using Info = EndpointsCallbacks::Info;

namespace {

DaemonOptions with_default_limits(DaemonOptions o) {
  apply_default_limits(o.config);
  return o;
}

MapStoreLimits map_limits(const DaemonConfig& c, const MemoryBudget& memory) {
  MapStoreLimits l;
  l.max_maps = c.limits().max_maps();
  l.max_map_cells = c.limits().max_map_cells();
  l.max_maps_per_owner = c.limits().max_maps_per_owner();
  l.max_charged_bytes = memory.maps_bytes;
  l.max_queued_bytes = memory.intake_queue_bytes;
  for (const MapOwner& o : c.map_owners()) l.reserved_owners[o.map_id()] = o.owner();
  return l;
}

}  // namespace

struct Daemon::Impl : SessionSink, ReplyWriters {
  DaemonOptions options;
  const std::string name;
  const bool secure;
  const Clock::time_point started = Clock::now();
  const MemoryBudget memory;

  std::shared_ptr<wire::RefusalLog> wire_refusals = std::make_shared<wire::RefusalLog>();  // samples beyond a bound
  wire::RefusalLog refusals;  // requests, cancels and claims refused for who sent them
  MapStore maps;
  // Obstacle-aware heuristics kept across requests (limits.obstacle_heuristic_cache_mb), at most 64.
  const std::shared_ptr<ObstacleHeuristicCache> obstacle_heuristics;
  const VehicleProfiles vehicles;  // read-only after start: every thread looks them up without a lock
  PoolMembership membership;
  ClientRateLimiter rate_limiter;
  PeerRegistry peers;
  std::unique_ptr<ReplyOutbox> outbox;
  std::unique_ptr<SessionPool> pool;
  std::unique_ptr<WatchChecker> watch_checker;  // re-validates watched paths on every map version
  std::unique_ptr<DaemonEndpoints> endpoints;  // made last: its listeners use everything above
  // The endpoints for the other threads (the outbox's, DDS's): null until they are made (DDS calls
  // back while they are being made) and after they are closed.
  std::atomic<DaemonEndpoints*> live{nullptr};

  std::mutex rate_log_mutex;
  std::map<std::string, uint64_t> rate_limited;  // refused by the rate limit since the last summary, per account

  std::mutex status_mutex;
  std::condition_variable status_cv;
  bool status_now = false;
  bool stopping = false;
  std::thread status_thread;
  std::once_flag shutdown_once;

  explicit Impl(DaemonOptions opts)
      : options(with_default_limits(std::move(opts))),
        name(options.config.name()),
        secure(!options.security_dir.empty()),
        memory(plan_memory(options.config, secure)),
        maps(map_limits(options.config, memory)),
        obstacle_heuristics(std::make_shared<ObstacleHeuristicCache>(memory.obstacle_cache_bytes, 64)),
        vehicles(options.config, options.config_dir, options.config_source),
        membership(options.config.name(), options.config.status_period_s()),
        rate_limiter(options.config.limits().max_requests_per_s_per_client(),
                     options.config.limits().max_request_burst_per_client()),
        peers(secure, options.config.pool()) {
    for (auto& snapshot : load_builtin_maps(options.config, options.config_dir)) maps.install(std::move(snapshot));
    ReplyOutbox::Options outbox_options;
    outbox_options.match_timeout = std::chrono::milliseconds(
        static_cast<int64_t>(1000 * options.config.limits().reply_match_timeout_s()));
    const wire::SolutionPace pace = wire::solution_pace(secure);
    outbox_options.solutions_per_s = pace.rate_per_s;
    outbox_options.solution_burst = pace.burst;
    outbox_options.writer_per_identity = secure;
    outbox = std::make_unique<ReplyOutbox>(
        *this, outbox_options, [this](const ReplyRoute& r) { on_unmatched(r); },
        [this, per_account = outbox_options.max_outboxes_per_account, all = outbox_options.max_outboxes](
            const std::string& identity, uint64_t n) {
          const std::string why = std::to_string(n) + " answer(s) to your requests not sent: the daemon holds answers of " +
                                  std::to_string(per_account) + " requests per process (" + std::to_string(all) +
                                  " in all) while their readers have not taken them; read your answers";
          refusals.refused(wire::kPlanStatusTopic, why, identity);
          spdlog::warn("{}: {}", identity, why);
        });
    pool = std::make_unique<SessionPool>(options.config.slots(), options.config.queue_bound(), *this, PlanFunction{},
                                         options.config.limits().max_queued_per_client(),
                                         options.config.limits().max_running_per_client());
    pool->set_map_version_lookup([this](const std::string& map_id) -> uint64_t {
      const MapSnapshotPtr current = maps.get(map_id);
      return current ? current->version : 0;
    });
    pool->watches().set_limits(options.config.limits().max_watches(), options.config.limits().max_watches_per_client());
    watch_checker = std::make_unique<WatchChecker>(name, *pool, [this](const ReplyRoute& r, wire::PathValidity& s) {
      DaemonEndpoints* e = live.load();
      return e && e->write_validity(r, s);
    });
    maps.set_on_installed([this](const MapInfo& info) {
      const auto at = Clock::now();
      // On the store's worker, right after it installed this version: the current snapshot is it.
      MapSnapshotPtr current = maps.get(info.id);
      obstacle_heuristics->keep_only_snapshot(info.id, current.get());  // bounds on older versions are of no more use
      if (current && current->version == info.version) watch_checker->installed(std::move(current), at);
      request_status_now();
    });
    maps.set_on_rejected([this](const MapRejection&) { request_status_now(); });
    endpoints = std::make_unique<DaemonEndpoints>(endpoints_config(), callbacks(), peers, wire_refusals);
    live = endpoints.get();
    outbox->wake();  // answers that came while the endpoints were being made
    status_thread = std::thread([this] { status_loop(); });
    spdlog::info("bighad '{}' serving pool '{}' on DDS domain {}: {} slot(s), queue bound {}, {} map(s); memory {} MB: "
                 "{} MB reserved, {} MB for map samples in flight, {} MB per plan, {} MB for maps; vehicles: {}",
                 name, options.config.pool(), options.domain_id, options.config.slots(), options.config.queue_bound(),
                 maps.list().size(), memory.total_bytes / kMiB, memory.reserve_bytes / kMiB, memory.intake_bytes / kMiB,
                 memory.plan_bytes / kMiB, memory.maps_bytes / kMiB, vehicles.names());
  }

  ~Impl() override { shutdown("the daemon is shutting down"); }

  EndpointsConfig endpoints_config() const {
    EndpointsConfig c;
    c.domain_id = options.domain_id;
    c.name = name;
    c.pool = options.config.pool();
    c.udp_interface = options.udp_interface;
    c.security_dir = options.security_dir;
    c.lease_s = options.config.participant_lease_s();
    c.max_map_cells = static_cast<uint32_t>(options.config.limits().max_map_cells());
    c.max_maps = options.config.limits().max_maps();
    return c;
  }

  EndpointsCallbacks callbacks() {
    EndpointsCallbacks cb;
    cb.on_request = [this](wire::PlanRequest&& r, const Info& info) { on_request(r, info); };
    cb.on_cancel = [this](wire::PlanCancel&& c, const Info& info) { on_cancel(c, info); };
    cb.on_map = [this](wire::MapUpdate&& m, const Info& info) { on_map(std::move(m), info); };
    cb.on_daemon_status = [this](wire::DaemonStatus&& s, const Info& info) { on_daemon_status(s, info); };
    cb.on_participant_gone = [this](const wire::GuidPrefix& p, const std::string& why, const std::vector<std::string>& lost) {
      on_participant_gone(p, why, lost);
    };
    cb.on_match_change = [this] { outbox->wake(); };
    cb.on_identity_reader = [this](const std::string& identity) {
      outbox->post([this, identity] {
        if (DaemonEndpoints* e = live.load()) e->prepare_identity(identity);
      });
    };
    cb.on_incompatible_writer = [this](const std::string& topic, const std::string& policy) {
      refusals.refused(topic, "a writer's QoS cannot match this daemon's reader (" + policy + "; docs/WIRE.md lists the QoS)");
      spdlog::warn("{}: a writer with incompatible {} QoS was found; it cannot match (docs/WIRE.md)", topic, policy);
    };
    cb.on_error = [](const std::string& topic, const std::string& what) { spdlog::error("{}: {}", topic, what); };
    return cb;
  }

  // ---- input (DDS listener threads): never a DDS write here, answers go to the outbox ----------

  std::optional<ReplyRoute> sender(const Info& info, const std::string& request_id, const char* topic) {
    std::string why;
    auto route = peers.route_of(info.publication_handle, request_id, &why);
    if (!route) {
      refusals.refused(topic, "sample refused: " + why, wire::participant_identity(wire::participant_of(info.publication_handle)));
      spdlog::warn("{}: a sample from {} refused: {}", topic, wire::participant_identity(wire::participant_of(info.publication_handle)), why);
    }
    return route;
  }

  void on_request(const wire::PlanRequest& r, const Info& info) {
    if (!membership.should_take(r.target_daemon().to_string())) return;
    auto route = sender(info, r.request_id().to_string(), wire::kPlanRequestTopic);
    if (!route) return;
    const auto received = Clock::now();
    // First, before any other work: a flooding identity costs one table lookup per request.
    if (!rate_limiter.admit(route->account, received)) {
      std::ostringstream why;
      why << "'" << route->account << "' sends more than limits.max_requests_per_s_per_client = "
          << rate_limiter.rate_per_s() << " requests/s (burst " << rate_limiter.burst()
          << "; counted per process in plain mode, per subject in secure mode); slow down, or supersede "
             "requests with `replaces`";
      // Logged as a summary by the status thread: a flood must not flood the log too.
      pool->reject(*route, wire::OVER_CAPACITY, why.str(), /*log=*/false);
      std::lock_guard lock(rate_log_mutex);
      // Bounded: identities beyond the first 64 of a period are counted together.
      ++rate_limited[rate_limited.size() < 64 || rate_limited.count(route->account) ? route->account : "<others>"];
      return;
    }
    auto checked = validate_request(r, maps, vehicles, options.config);
    if (auto* rejection = std::get_if<Rejection>(&checked)) {
      pool->reject(*route, rejection->code, rejection->message);
      return;
    }
    PoolJob job;
    job.route = std::move(*route);
    job.replaces = r.replaces().to_string();
    job.warm_start = r.warm_start();
    job.watch = r.watch();
    job.request = std::move(std::get<ValidatedRequest>(checked));
    job.request.options.max_vertices = vertex_cap(memory, job.request.problem.model);
    if (job.request.options.heuristic == HeuristicKind::kObstacle) job.request.options.obstacle_heuristic_cache = obstacle_heuristics;
    job.received = received;
    const ReplyRoute route_copy = job.route;
    if (!pool->submit(std::move(job))) {
      refusals.refused(wire::kPlanRequestTopic,
                       "request '" + route_copy.request_id + "' ignored: you already have an active request of this id",
                       route_copy.identity);
    }
  }

  void on_cancel(const wire::PlanCancel& c, const Info& info) {
    auto route = sender(info, c.request_id().to_string(), wire::kPlanCancelTopic);
    if (!route || pool->cancel(route->identity, route->request_id)) return;
    if (pool->active_for_another(route->identity, route->request_id)) {
      refusals.refused(wire::kPlanCancelTopic, "cancel of request '" + route->request_id + "' refused: it is another identity's",
                       route->identity);
      spdlog::warn("cancel of request {} from {} refused: the request is another identity's", route->request_id, route->identity);
    } else {
      spdlog::debug("cancel of request {} from {}: no such active request", route->request_id, route->identity);
    }
  }

  void on_map(wire::MapUpdate&& m, const Info& info) {
    auto route = sender(info, "", wire::kMapUpdateTopic);
    if (!route) return;
    spdlog::debug("map '{}' epoch {} version {} from {} ({})", m.map_id().c_str(), m.epoch(), m.version(), route->identity,
                  m.kind() == wire::MAP_PATCH ? "patch" : "full");
    maps.submit(to_map_update(std::move(m), route->identity));
  }

  void on_daemon_status(const wire::DaemonStatus& s, const Info& info) {
    const std::string writer = wire::participant_identity(wire::participant_of(info.publication_handle));
    if (membership.heard_from(s.daemon().to_string(), writer)) return;
    const std::string who = std::string(s.daemon().c_str()) == name ? "this daemon's own name" : "daemon name '" + std::string(s.daemon()) + "'";
    refusals.refused(wire::kDaemonStatusTopic, who + " is claimed by a second participant; its statuses are ignored", writer);
    spdlog::error("{} is claimed by a second participant {}; its statuses are ignored", who, writer);
  }

  // A participant left or its lease expired: its requests end at once instead of running to their budget.
  void on_participant_gone(const wire::GuidPrefix& participant, const std::string& why, const std::vector<std::string>& lost) {
    const std::string identity = wire::participant_identity(participant);
    const std::size_t n = pool->cancel_from(participant, "the client that sent it is gone (" + why + "); ended by the daemon");
    outbox->forget(participant);
    if (n > 0) {
      spdlog::warn("{}: its client is gone ({}): {} request(s) canceled", identity, why, n);
    } else {
      spdlog::debug("{}: gone ({})", identity, why);
    }
    if (!secure) maps.release_owner(identity);
    for (const auto& gone : lost) {
      outbox->post([this, gone] {
        if (DaemonEndpoints* e = live.load()) e->release_identity(gone);
      });
    }
  }

  void on_unmatched(const ReplyRoute& r) {
    std::ostringstream why;
    why << "no plan_status reader of the requesting participant (" << r.requester << ") matched this daemon's writer within "
        << options.config.limits().reply_match_timeout_s() << " s, so no answer could reach it; make the readers before "
        << "sending requests (docs/WIRE.md)";
    // Logged as a warning when it ends an active request; a peer that reads no answers at all (a
    // flood's thousands of REJECTED) would otherwise flood the log too.
    if (pool->cancel(r.identity, r.request_id, why.str())) {
      spdlog::warn("request {} of {}: {}", r.request_id, r.identity, why.str());
    } else {
      spdlog::debug("request {} of {}: {}", r.request_id, r.identity, why.str());
    }
  }

  // ---- answers: SessionSink (pool and search threads) into the outbox ----------------------------

  void on_status(const StatusEvent& event) override { outbox->status(event.route, to_wire_status(name, event)); }

  void on_solution(const ReplyRoute& route, uint32_t sequence, uint64_t map_version, const PlanSolutionEvent& solution) override {
    outbox->solution(route, to_wire_solution(name, route, sequence, map_version, solution, options.config.limits().max_path_states()));
  }
  void on_partial(const ReplyRoute& route, uint32_t sequence, uint64_t map_version, const PlanPartialPath& partial) override {
    outbox->solution(route, to_wire_partial(name, route, sequence, map_version, partial, options.config.limits().max_path_states()));
  }

  // ReplyWriters: the outbox's thread writes through the endpoints (absent only while starting).
  std::optional<Clock::time_point> status_matched(const ReplyRoute& r) override {
    DaemonEndpoints* e = live.load();
    return e ? e->status_matched(r) : std::nullopt;
  }
  std::optional<Clock::time_point> solution_matched(const ReplyRoute& r) override {
    DaemonEndpoints* e = live.load();
    return e ? e->solution_matched(r) : std::nullopt;
  }
  bool write_status(const ReplyRoute& r, wire::PlanStatus& s) override {
    DaemonEndpoints* e = live.load();
    return e && e->write_status(r, s);
  }
  bool write_solution(const ReplyRoute& r, wire::PlanSolution& s) override {
    DaemonEndpoints* e = live.load();
    return e && e->write_solution(r, s);
  }

  // ---- the daemon's status (its own thread) ------------------------------------------------------

  void request_status_now() {
    {
      std::lock_guard lock(status_mutex);
      status_now = true;
    }
    status_cv.notify_all();
  }

  uint64_t charged_bytes(const PoolStats& stats, uint64_t maps_bytes) const {
    return memory.reserve_bytes + memory.intake_bytes + maps_bytes + uint64_t{stats.active} * memory.plan_bytes;
  }

  void publish_daemon_status(double expansions_per_s) {
    const PoolStats stats = pool->stats();
    wire::DaemonStatus s;
    s.daemon(name);
    s.pool(options.config.pool());
    s.uptime_s(std::chrono::duration<double>(Clock::now() - started).count());
    s.slots(stats.slots);
    s.active_requests(stats.active);
    s.queued_requests(stats.queued);
    s.requests_total(stats.requests_total);
    for (const auto& m : maps.list()) {
      if (s.maps().size() >= BIGHA_MAX_MAPS_LISTED) break;
      wire::MapVersion v;
      v.map_id(m.id);
      v.epoch(m.epoch);
      v.version(m.version);
      v.width(static_cast<uint32_t>(m.width));
      v.height(static_cast<uint32_t>(m.height));
      v.owner(bounded_text(m.owner, BIGHA_MAX_IDENTITY_LENGTH));
      s.maps().push_back(std::move(v));
    }
    s.expansions_per_s(expansions_per_s);
    s.status_period_s(options.config.status_period_s());
    for (const auto& r : maps.recent_rejections()) {
      wire::MapRejection w;
      w.map_id(r.map_id);
      w.epoch(r.epoch);
      w.version(r.version);
      w.publisher(bounded_text(r.publisher, BIGHA_MAX_IDENTITY_LENGTH));
      w.reason(bounded_text(r.reason, BIGHA_MAX_MESSAGE_LENGTH));
      s.map_rejections().push_back(std::move(w));
    }
    const uint64_t maps_bytes = maps.charged_bytes();
    s.memory_budget_bytes(memory.total_bytes);
    s.memory_charged_bytes(charged_bytes(stats, maps_bytes));
    s.maps_charged_bytes(maps_bytes);
    s.samples_refused(wire_refusals->count());
    s.solutions_dropped(outbox->solutions_dropped());
    s.max_map_cells(options.config.limits().max_map_cells());
    for (const auto& [vehicle_name, profile] : vehicles.all()) s.vehicles().push_back(to_wire_vehicle_info(vehicle_name, profile));
    // The most recent refusals of both logs, oldest first.
    std::vector<wire::RefusalLog::Entry> recent = wire_refusals->recent();
    for (auto& e : refusals.recent()) recent.push_back(std::move(e));
    const std::size_t first = recent.size() > BIGHA_MAX_REFUSALS_LISTED ? recent.size() - BIGHA_MAX_REFUSALS_LISTED : 0;
    for (std::size_t i = first; i < recent.size(); ++i) {
      wire::PeerRefusal w;
      w.peer(bounded_text(recent[i].peer, BIGHA_MAX_IDENTITY_LENGTH));
      w.topic(bounded_text(recent[i].what, BIGHA_MAX_ID_LENGTH));
      w.reason(bounded_text(recent[i].reason, BIGHA_MAX_MESSAGE_LENGTH));
      s.refusals().push_back(std::move(w));
    }
    if (!endpoints->write_daemon_status(s)) spdlog::error("the daemon status could not be written");
  }

  void log_rate_limited() {
    std::map<std::string, uint64_t> counts;
    {
      std::lock_guard lock(rate_log_mutex);
      counts.swap(rate_limited);
    }
    for (const auto& [identity, n] : counts) {
      spdlog::warn("{}: {} request(s) REJECTED (OVER_CAPACITY) by limits.max_requests_per_s_per_client = {}/s", identity, n,
                   rate_limiter.rate_per_s());
    }
  }

  // Publishes the daemon's status every period and at once after a map was installed or refused.
  void status_loop() {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.config.status_period_s()));
    const auto tick = std::min<Clock::duration>(period, std::chrono::milliseconds(250));
    uint64_t last_expansions = 0;
    Clock::time_point last_time = Clock::now() - period;  // publish at once
    double expansions_per_s = 0;
    std::unique_lock lock(status_mutex);
    while (!stopping) {
      const bool now_requested = status_now;
      status_now = false;
      lock.unlock();
      const auto now = Clock::now();
      if (now_requested || now - last_time >= period) {
        const double dt = std::chrono::duration<double>(now - last_time).count();
        if (now - last_time >= period) {
          const uint64_t total = pool->stats().expansions_total;
          expansions_per_s = static_cast<double>(total - last_expansions) / dt;
          last_expansions = total;
          last_time = now;
        }
        try {
          publish_daemon_status(expansions_per_s);
        } catch (const std::exception& e) {
          spdlog::error("daemon status: {}", e.what());
        }
      }
      log_rate_limited();
      lock.lock();
      status_cv.wait_for(lock, tick, [&] { return stopping || status_now; });
    }
  }

  void shutdown(const std::string& message) {
    std::call_once(shutdown_once, [&] {
      spdlog::info("bighad '{}' shutting down: {}", name, message);
      // Stop taking input first, so nothing new starts while running requests are aborted.
      endpoints->stop_input();
      maps.stop();
      watch_checker->stop();
      pool->shutdown(message);
      {
        std::lock_guard lock(status_mutex);
        stopping = true;
      }
      status_cv.notify_all();
      if (status_thread.joinable()) status_thread.join();
      // Let the final statuses reach the clients before the writers go away.
      outbox->drain(std::chrono::seconds(1));
      endpoints->wait_for_acknowledgments(1.0);
      outbox->stop();
      live = nullptr;
      endpoints->close();
      spdlog::info("bighad '{}' stopped", name);
    });
  }
};

Daemon::Daemon(DaemonOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Daemon::~Daemon() = default;
void Daemon::shutdown(const std::string& message) { impl_->shutdown(message); }

}  // namespace bigha::service
