#include "load.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <random>
#include <thread>

#include "bigha/core/collision.hpp"

namespace bigha::soak {

std::vector<Pose> sample_poses(const MovingMap& m) {
  const MapSnapshotPtr snap = MapSnapshot::build(m.base, "base", 0);
  const FastCollisionChecker checker(snap, Footprint{});
  std::vector<Pose> out;
  for (const auto& c : m.layout.street_cols) {
    for (const auto& r : m.layout.street_rows) {
      const int col = (c.begin + c.end) / 2, row = (r.begin + r.end) / 2;
      if (m.near_strip(col, row, 40)) continue;
      for (double theta : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
        const double x = m.base.x_of(col), y = m.base.y_of(row);
        if (checker.is_free(x, y, theta)) out.push_back({x, y, theta});
      }
    }
  }
  return out;
}

namespace {
// A cell inside a building, for start/goal-in-collision requests.
Pose building_pose(const MovingMap& m) {
  const CellRect& b = m.layout.buildings.front();
  return {m.base.x_of((b.col0 + b.col1) / 2), m.base.y_of((b.row0 + b.row1) / 2), 0.0};
}
}  // namespace

std::vector<InvalidKind> invalid_kinds(const MovingMap& m) {
  const Pose inside = building_pose(m);
  const double nan = std::nan("");
  return {
      {"start_outside_map", wire::START_OUTSIDE_MAP, [](PlanRequest& r) { r.problem.start[0] = -1000; }},
      {"goal_outside_map", wire::GOAL_OUTSIDE_MAP, [](PlanRequest& r) { r.problem.goal[1] = 1e6; }},
      {"start_in_collision", wire::START_IN_COLLISION,
       [inside](PlanRequest& r) { r.problem.start = {inside.x, inside.y, inside.theta}; }},
      {"goal_in_collision", wire::GOAL_IN_COLLISION,
       [inside](PlanRequest& r) { r.problem.goal = {inside.x, inside.y, inside.theta}; }},
      {"unknown_map", wire::UNKNOWN_MAP, [](PlanRequest& r) { r.map_id = "no-such-map"; }},
      {"stale_map", wire::STALE_MAP, [](PlanRequest& r) { r.min_map_version = 1000000000000ull; }},
      {"unknown_model", wire::UNKNOWN_MODEL, [](PlanRequest& r) { r.problem.model = "unicycle"; }},
      {"nan_start", wire::INVALID_STATE, [nan](PlanRequest& r) { r.problem.start[2] = nan; }},
      {"infinite_goal", wire::INVALID_STATE, [](PlanRequest& r) { r.problem.goal[0] = INFINITY; }},
      {"state_size", wire::INVALID_STATE, [](PlanRequest& r) { r.problem.start.push_back(1.0); }},
      {"tolerance", wire::INVALID_TOLERANCE, [](PlanRequest& r) { r.problem.tolerance.along_track_m = -1; }},
      {"footprint", wire::INVALID_FOOTPRINT, [](PlanRequest& r) { r.problem.footprint = Footprint{500, 2}; }},
      {"unknown_vehicle", wire::UNKNOWN_VEHICLE, [](PlanRequest& r) { r.vehicle = "submarine"; }},
      {"vehicle_model", wire::INVALID_VEHICLE, [](PlanRequest& r) { r.vehicle = "hovercraft"; }},
      {"polygon_not_convex", wire::INVALID_FOOTPRINT, [](PlanRequest& r) {
         r.problem.footprint = Footprint{};
         r.problem.footprint.polygon_m = {{-1, -1}, {1, -1}, {0, -0.5}, {1, 1}, {-1, 1}};  // a notch
       }},
      {"hysteresis", wire::INVALID_OPTION, [](PlanRequest& r) { r.options.hysteresis = -7; }},
      {"lcr_size", wire::INVALID_OPTION, [](PlanRequest& r) { r.options.lcr = {0.1, 0.1}; }},
      {"lcr_value", wire::INVALID_OPTION, [](PlanRequest& r) { r.options.lcr = {0.1, -0.1, 0.1}; }},
      {"expansions_over_limit", wire::INVALID_REQUEST,
       [](PlanRequest& r) { r.options.max_expansions_per_direction = 2000000; }},
      {"deadline_over_limit", wire::INVALID_REQUEST, [](PlanRequest& r) { r.options.deadline_ms = 1e9; }},
      {"negative_deadline", wire::INVALID_REQUEST, [](PlanRequest& r) { r.options.deadline_ms = -5; }},
      {"replaces_itself", wire::INVALID_REQUEST, [](PlanRequest& r) { r.replaces = r.request_id; }},
      {"empty_map_id", wire::INVALID_REQUEST, [](PlanRequest& r) { r.map_id.clear(); }},
  };
}

void client_loop(Shared& sh, int index) {
  std::mt19937_64 rng(sh.options.seed * 7919 + static_cast<uint64_t>(index));
  std::uniform_real_distribution<double> unit(0, 1);
  ClientOptions o;
  o.domain_id = sh.domain;
  o.client_id = "soak-c" + std::to_string(index);
  o.lease_s = kSoakLeaseS;
  o.discovery_timeout_s = 20;
  o.answer_timeout_s = 10;
  Client client(o);
  if (client.daemons(20).empty()) {
    std::fprintf(stderr, "client %d: no daemon\n", index);
    ++sh.client_errors;
    return;
  }
  ++sh.clients_ready;
  std::deque<PlanHandle> open;
  std::string previous;  // the last valid request, replaced by the next one
  uint64_t n = 0;
  auto next = Clock::now();
  auto reap = [&](std::chrono::milliseconds wait) {
    for (auto it = open.begin(); it != open.end();) {
      const PlanOutcome* out = it->wait_for(wait);
      if (out == nullptr) {
        ++it;
        continue;
      }
      if (out->final_status.status == RequestStatus::kTimedOut) sh.tracker.client_timed_out(it->request_id());
      if (it->request_id() == previous) previous.clear();
      it = open.erase(it);
    }
  };
  while (Clock::now() < sh.end) {
    // 10-25 Hz, and never faster: a client that fell behind (a stalled thread on a loaded or
    // sanitized host) paces on from now instead of catching up with a burst, which would exceed the
    // daemon's per-client rate limit for real and turn a lifecycle check into a timing lottery.
    next = std::max(next, Clock::now()) + std::chrono::microseconds(static_cast<int64_t>(1e6 / (10 + 15 * unit(rng))));
    reap(std::chrono::milliseconds(0));
    const double roll = unit(rng);
    if (roll < 0.05 && !previous.empty()) {
      client.cancel(previous);
      ++sh.cancels;
    } else {
      const std::size_t a = static_cast<std::size_t>(unit(rng) * static_cast<double>(sh.poses.size())) % sh.poses.size();
      std::size_t b = static_cast<std::size_t>(unit(rng) * static_cast<double>(sh.poses.size())) % sh.poses.size();
      if (b == a) b = (a + 1) % sh.poses.size();
      PlanRequest r;
      r.request_id = o.client_id + "-" + std::to_string(n++);
      r.map_id = "soak";
      r.problem.model = "kinematic_car";
      r.problem.start = {sh.poses[a].x, sh.poses[a].y, sh.poses[a].theta};
      r.problem.goal = {sh.poses[b].x, sh.poses[b].y, sh.poses[b].theta};
      r.options.max_expansions_per_direction = 20000;
      r.options.deadline_ms = 300;
      Track t;
      t.client = o.client_id;
      const bool invalid = roll >= 0.05 && roll < 0.15;
      if (invalid) {
        const InvalidKind& k = sh.invalid[(static_cast<std::size_t>(index) + n) % sh.invalid.size()];
        k.spoil(r);
        t.invalid = true;
        t.expected_code = k.code;
        t.kind = k.name;
        ++sh.invalid_sent;
      } else {
        r.replaces = previous;
      }
      t.sent = Clock::now();
      t.problem = r.problem;
      const std::string id = r.request_id;
      sh.tracker.sent(id, t);
      try {
        open.push_back(client.plan(std::move(r)));
        ++sh.sent;
        if (!invalid) previous = id;
      } catch (const ClientError& e) {
        sh.tracker.unsent(id);
        ++sh.client_errors;
        std::fprintf(stderr, "client %d: %s\n", index, e.what());
      }
    }
    std::this_thread::sleep_until(next);
  }
  // Drain: every request must end (the client's own time-out is answer_timeout_s).
  const auto until = Clock::now() + std::chrono::seconds(15);
  while (!open.empty() && Clock::now() < until) reap(std::chrono::milliseconds(20));
}

void publisher_loop(Shared& sh, VersionStore& versions, std::atomic<bool>& stop, std::atomic<uint64_t>& published,
                    std::atomic<uint64_t>& publish_errors) {
  ClientOptions o;
  o.domain_id = sh.domain;
  o.client_id = "soak-map-publisher";
  o.lease_s = kSoakLeaseS;
  o.discovery_timeout_s = 20;  // as the clients: its first map waits for the daemon (sanitized: slow to start)
  Client publisher(o);
  int pos = 0;
  uint64_t v = 0;
  try {
    v = publisher.publish_map("soak", sh.map.full(pos), 1, /*wait_for_ack=*/true);
    versions.record(v, pos);
    ++published;
  } catch (const ClientError& e) {
    std::fprintf(stderr, "map publisher: %s\n", e.what());
    ++publish_errors;
    return;
  }
  auto next = Clock::now();
  int tick = 0;
  while (!stop) {
    next += std::chrono::milliseconds(100);  // patches at 10 Hz, a full map every 10th tick (1 Hz)
    ++pos;
    try {
      if (++tick % 10 == 0) {
        // Record first: a solution on this version may come back before publish_map returns.
        versions.record(v + 1, pos);
        v = publisher.publish_map("soak", sh.map.full(pos), v + 1, /*wait_for_ack=*/false);
      } else {
        versions.record(v + 1, pos);
        v = publisher.publish_patch("soak", sh.map.strip_col0, sh.map.strip_row0, sh.map.patch(pos));
      }
      ++published;
    } catch (const ClientError& e) {
      ++publish_errors;
      std::fprintf(stderr, "map publisher: %s\n", e.what());
    }
    std::this_thread::sleep_until(next);
  }
}

}  // namespace bigha::soak
