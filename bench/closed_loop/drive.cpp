#include "drive.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "bigha/core/models/pose_box.hpp"
#include "window.hpp"

namespace bigha::closed_loop {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMaxPlanRetries = 5;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::string state_text(const CarState& s) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << "(" << s[0] << ", " << s[1] << ", " << s[2] << ", " << s[3] << ")";
  return o.str();
}

}  // namespace

std::string PlannerConfig::name() const { return planner == PlannerKind::kForward ? "IGHA*" : "Bi-IGHA*"; }
std::string PlannerConfig::slug() const {
  return (planner == PlannerKind::kForward ? "igha_" : "bi-igha_") + std::to_string(expansions_per_plan);
}

std::string_view to_string(MissionEnd e) {
  switch (e) {
    case MissionEnd::kSuccess: return "success";
    case MissionEnd::kCollision: return "collision";
    case MissionEnd::kLimits: return "limits";
    case MissionEnd::kStall: return "stall";
    case MissionEnd::kTimeLimit: return "time_limit";
  }
  return "?";
}

uint64_t WindowPublisher::publish(const GridMap& window) {
  version_ = client_.publish_map(map_id_, window, version_ == 0 ? 0 : version_ + 1, /*wait_for_ack=*/false);
  if (!client_.wait_for_map_version(map_id_, version_, wait_s_)) {
    throw ClientError("the daemon did not report map '" + map_id_ + "' version " + std::to_string(version_) +
                      " within " + std::to_string(wait_s_) + " s");
  }
  return version_;
}

MissionResult drive_mission(Client& client, WindowPublisher& windows, const World& world, const Mission& mission,
                            const PlannerConfig& config, const SimOptions& o, const std::string& request_prefix,
                            std::ostream* trace) {
  MissionResult r;
  r.mission = mission.index;
  r.config = config;
  const GridMap& full = world.full->grid;
  Vehicle vehicle(*world.car, mission.start, o.bridges);
  r.trajectory.push_back(mission.start);

  const std::size_t n_waypoints = mission.waypoints.size();
  std::size_t wp = 0;
  auto region_of = [&](const CarState& w) {
    return PoseBox(w[0], w[1], w[2], o.tolerance.along_track_m, o.tolerance.cross_track_m, o.tolerance.heading_rad);
  };
  auto distance_to_waypoint = [&](const CarState& s) {
    return std::hypot(mission.waypoints[wp][0] - s[0], mission.waypoints[wp][1] - s[1]);
  };
  PoseBox region = region_of(mission.waypoints[0]);
  double best_distance = distance_to_waypoint(mission.start), last_progress_s = 0;
  std::string previous_request;
  double t = 0;
  auto finish = [&](MissionEnd end, std::string message) {
    r.end = end;
    r.time_s = t;
    r.end_state = vehicle.state();
    r.message = std::move(message);
    return r;
  };

  if (trace) {
    *trace << "t_s,x_m,y_m,theta_rad,v_mps,waypoint,goal_x_m,goal_y_m,goal_projected,status,solutions,best_cost_s,"
              "plan_duration_s,expansions,planning_ms\n";
  }
  for (int tick = 0;; ++tick) {
    if (t >= o.max_mission_s - 1e-9) {
      return finish(MissionEnd::kTimeLimit, "time limit of " + std::to_string(o.max_mission_s) + " s reached");
    }
    const CarState now = vehicle.state();
    const auto tick_wall = Clock::now();
    const GridMap window = robot_window(full, now[0], now[1], o.window_m);
    const std::optional<WindowGoal> goal =
        window_goal(*world.car, window, now, mission.waypoints[wp], o.goal_margin_m, o.min_goal_distance_m);
    const uint64_t version = windows.publish(window);
    if (goal) {
      PlanRequest req;
      req.request_id = request_prefix + "-" + std::to_string(tick);
      req.map_id = windows.map_id();
      req.min_map_version = version;
      req.replaces = previous_request;
      req.problem.model = "kinodynamic_car";
      req.problem.start.assign(now.begin(), now.end());
      req.problem.goal.assign(goal->state.begin(), goal->state.end());
      req.problem.tolerance = o.tolerance;
      req.problem.footprint = o.footprint;
      req.options.planner = config.planner;
      req.daemon_schedule = true;  // threads, as the study was measured (docs/CLOSED_LOOP.md)
      req.options.max_expansions_per_direction = 0;  // up to the daemon's limit
      req.options.max_expansions_total = config.expansions_per_plan;
      req.options.deadline_ms = o.plan_deadline_ms;
      req.options.near_meet = o.near_meet;
      req.options.lcr = o.lcr;
      req.options.hysteresis = o.hysteresis;
      req.options.heuristic = o.heuristic;
      req.options.partial_path = o.partial_path;
      req.warm_start = o.warm_start && !previous_request.empty();
      // A plan the daemon ended for being orphaned (on a loaded machine DDS liveliness can lapse
      // either way: CANCELED "its client is gone", or the client's time-out) says nothing about the
      // planner: it is sent again, in the same tick.
      PlanHandle handle;  // owns the outcome wait() refers to
      const std::string id = req.request_id;
      for (int attempt = 0;; ++attempt) {
        req.request_id = attempt == 0 ? id : id + "-retry" + std::to_string(attempt);
        previous_request = req.request_id;
        handle = client.plan(req);
        const StatusUpdate& end = handle.wait().final_status;
        const RequestStatus st = end.status;
        // Refused for the daemon's capacity (its queue, its rate limit): nothing about the planner
        // either. Sent again after a pause that lets the rate limit's bucket refill.
        const bool capacity = st == RequestStatus::kRejected && end.code == ErrorCode::kOverCapacity;
        if (!capacity && st != RequestStatus::kCanceled && st != RequestStatus::kTimedOut) break;
        if (attempt == kMaxPlanRetries) {
          throw ClientError("request " + id + " ended " + std::string(to_string(st)) + " " + std::to_string(attempt + 1) +
                            " times: " + handle.wait().final_status.message);
        }
        ++r.plan_retries;
        if (capacity) {
          ++r.capacity_retries;
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        req.replaces = previous_request;
      }
      const PlanOutcome& out = handle.wait();
      const StatusUpdate& fin = out.final_status;
      ++r.plans;
      r.projected_goals += goal->projected ? 1 : 0;
      r.expansions += fin.expansions_forward + fin.expansions_backward;
      r.planning_ms += fin.planning_ms;
      if (fin.status == RequestStatus::kRejected && r.plans_rejected++ == 0) {
        r.first_rejection = std::string(to_string(fin.code)) + ": " + fin.message;
      }
      // The cheapest solution the vehicle takes (with kDrivable: none whose first tick holds a jump
      // the car cannot make).
      const Solution* best = nullptr;
      Trajectory chosen;
      for (const Solution& s : out.solutions) {
        if (best && !(s.cost < best->cost)) continue;
        Trajectory traj = classify_path(*world.car, s.path, s.times_s);
        if (o.bridges == BridgePolicy::kDrivable && first_undrivable_bridge_s(*world.car, traj) < o.tick_s) {
          ++r.solutions_skipped;
          continue;
        }
        best = &s;
        chosen = std::move(traj);
      }
      if (best && best->source == SolutionSource::kPrevious) ++r.warm_solutions;
      if (!best && out.partial) {  // drivable to a stop short of the goal: better than braking blind
        const std::string err = validate_partial_path(MapSnapshot::build(window, windows.map_id(), version), req.problem,
                                                      as_partial_path(*out.partial));
        if (!err.empty() && r.plans_invalid++ == 0) r.first_invalid = "partial path of " + req.request_id + ": " + err;
        vehicle.follow(classify_path(*world.car, out.partial->path, out.partial->times_s));
        ++r.partials_driven;
        ++r.plans_without_solution;
      } else if (best) {
        // The path the vehicle takes, checked on the window the daemon planned it on (paper-mode
        // bridges excepted: they are what that mode is about).
        const std::string err = validate_solution(MapSnapshot::build(window, windows.map_id(), version), req.problem,
                                                  as_plan_event(*best), o.near_meet == NearMeetMode::kPaper);
        if (!err.empty() && r.plans_invalid++ == 0) r.first_invalid = "plan " + req.request_id + ": " + err;
        vehicle.follow(std::move(chosen));
      } else {
        ++r.plans_without_solution;
      }
      if (trace) {
        *trace << t << "," << now[0] << "," << now[1] << "," << now[2] << "," << now[3] << "," << wp + 1 << ","
               << goal->state[0] << "," << goal->state[1] << "," << goal->projected << "," << to_string(fin.status) << ","
               << out.solutions.size() << "," << (best ? best->cost : 0.0) << ","
               << (best && !best->times_s.empty() ? best->times_s.back() : 0.0) << ","
               << fin.expansions_forward + fin.expansions_backward << "," << fin.planning_ms << "\n";
      }
    } else {
      ++r.ticks_without_goal;
      if (trace) {
        *trace << t << "," << now[0] << "," << now[1] << "," << now[2] << "," << now[3] << "," << wp + 1
               << ",,,,no_goal,0,0,0,0,0\n";
      }
    }
    r.round_trip_ms += ms_since(tick_wall);

    const TickMotion m = vehicle.advance(o.tick_s);
    t += o.tick_s;
    ++r.ticks;
    r.distance_m += m.distance_m;
    r.bridge_time_s += m.bridge_time_s;
    if (m.braking) r.braking_time_s += o.tick_s;
    r.limit_breaks_between_states += m.limit_breaks_between_states;
    r.bridges += m.bridges;
    r.undrivable_bridges += m.undrivable_bridges;
    r.start_bridges += m.start_bridges;
    r.max_bridge_heading_change_rad = std::max(r.max_bridge_heading_change_rad, m.max_bridge_heading_change_rad);
    r.max_bridge_speed_change_mps = std::max(r.max_bridge_speed_change_mps, m.max_bridge_speed_change_mps);

    for (const CarState& s : m.passed) r.max_speed_mps = std::max(r.max_speed_mps, std::abs(s[3]));
    r.trajectory.push_back(vehicle.state());
    if (m.violation == Violation::kCollision) {
      return finish(MissionEnd::kCollision, "collision on the full map (" + m.violation_detail + ") at " + state_text(m.at_violation));
    }
    if (m.violation == Violation::kLimits) {
      return finish(MissionEnd::kLimits, "limit broken on the full map (" + m.violation_detail + ") at " + state_text(m.at_violation));
    }
    // Waypoints are entered in order, by any state driven through in the tick.
    for (const CarState& s : m.passed) {
      if (wp < n_waypoints && region.contains_position(s[0], s[1])) {
        ++wp;
        r.waypoints_reached = static_cast<int>(wp);
        if (wp < n_waypoints) {
          region = region_of(mission.waypoints[wp]);
          best_distance = distance_to_waypoint(s);
          last_progress_s = t;
        }
      }
    }
    if (wp == n_waypoints) return finish(MissionEnd::kSuccess, "all waypoints reached");
    const double d = distance_to_waypoint(vehicle.state());
    if (d < best_distance - o.stall_progress_m) {
      best_distance = d;
      last_progress_s = t;
    } else if (t - last_progress_s > o.stall_s + 1e-9) {
      std::ostringstream msg;
      msg << "stalled: no " << o.stall_progress_m << " m of progress towards waypoint " << wp + 1 << " for " << o.stall_s
          << " s (" << d << " m away)";
      return finish(MissionEnd::kStall, msg.str());
    }
  }
}

}  // namespace bigha::closed_loop
