#pragma once
// The load: replanning clients (valid, invalid and cancelled requests) and the map publisher.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bigha/client/client.hpp"
#include "bigha/wire/bigha.h"
#include "moving_map.hpp"
#include "soak_options.hpp"
#include "tracker.hpp"

namespace bigha::soak {

// Requests.
struct Pose {
  double x, y, theta;
};


// Street intersections free for the default car on the base map and away from the moving obstacle.
std::vector<Pose> sample_poses(const MovingMap& m);

// The invalid requests, one per check of the validator, with the code it must answer.
struct InvalidKind {
  const char* name;
  wire::ErrorCode code;
  std::function<void(PlanRequest&)> spoil;
};

std::vector<InvalidKind> invalid_kinds(const MovingMap& m);

struct Shared {
  const Options& options;
  const MovingMap& map;
  const std::vector<Pose>& poses;
  const std::vector<InvalidKind>& invalid;
  Tracker& tracker;
  int domain;
  Clock::time_point end;
  std::atomic<uint64_t> sent{0}, cancels{0}, invalid_sent{0}, client_errors{0};
  std::atomic<int> clients_ready{0};
};

// One replanning client at 10-25 Hz until sh.end; then waits for its open requests to end.
void client_loop(Shared& sh, int index);
// Publishes the full map, then patches at 10 Hz and a full map at 1 Hz until `stop`.
void publisher_loop(Shared& sh, VersionStore& versions, std::atomic<bool>& stop, std::atomic<uint64_t>& published,
                    std::atomic<uint64_t>& publish_errors);

}  // namespace bigha::soak
