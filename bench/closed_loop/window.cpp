#include "window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bigha/core/angles.hpp"

namespace bigha::closed_loop {

GridMap robot_window(const GridMap& full, double x_m, double y_m, double side_m) {
  if (!(side_m > 0) || !std::isfinite(side_m)) throw std::invalid_argument("the window side must be a positive number of metres");
  const int side = std::max(1, static_cast<int>(std::lround(side_m / full.resolution_m)));
  const int col0 = full.col_of(x_m) - side / 2, row0 = full.row_of(y_m) - side / 2;
  GridMap w;
  w.width = w.height = side;
  w.resolution_m = full.resolution_m;
  w.origin_x_m = full.origin_x_m + col0 * full.resolution_m;
  w.origin_y_m = full.origin_y_m + row0 * full.resolution_m;
  w.traversability.assign(static_cast<std::size_t>(side) * side, 0);
  if (full.has_elevation()) w.elevation_m.resize(w.traversability.size());
  for (int r = 0; r < side; ++r) {
    const int fr = row0 + r;
    const int cr = std::clamp(fr, 0, full.height - 1);
    for (int c = 0; c < side; ++c) {
      const int fc = col0 + c;
      const std::size_t i = static_cast<std::size_t>(r) * side + c;
      if (full.in_bounds(fc, fr)) w.traversability[i] = full.traversability[full.index(fc, fr)];
      if (full.has_elevation()) w.elevation_m[i] = full.elevation_m[full.index(std::clamp(fc, 0, full.width - 1), cr)];
    }
  }
  return w;
}

std::optional<CarState> standing_state(const KinodynamicCar& car, double x_m, double y_m, double heading_rad,
                                       double v_mps) {
  for (double step : {0.0, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0, 4.0}) {
    const CarState s{x_m, y_m, wrap_angle(heading_rad + step * kPi / 4), v_mps};
    if (!car.is_valid(s)) continue;
    CarState before;
    for (int c = 0; c < car.num_controls(); ++c) {
      if (std::isfinite(car.propagate(s, c, Direction::kBackward, before))) return s;
    }
  }
  return std::nullopt;
}

std::optional<WindowGoal> window_goal(const KinodynamicCar& car, const GridMap& window, const CarState& vehicle,
                                      const CarState& waypoint, double margin_m, double min_goal_distance_m) {
  const double lo_x = window.origin_x_m + margin_m, hi_x = window.origin_x_m + window.width_m() - margin_m;
  const double lo_y = window.origin_y_m + margin_m, hi_y = window.origin_y_m + window.height_m() - margin_m;
  auto inside = [&](double x, double y) { return x >= lo_x && x <= hi_x && y >= lo_y && y <= hi_y; };
  if (inside(waypoint[0], waypoint[1])) return WindowGoal{waypoint, false};
  // Where the segment vehicle -> waypoint leaves the inner square (the vehicle is at its centre).
  const double dx = waypoint[0] - vehicle[0], dy = waypoint[1] - vehicle[1];
  const double length = std::hypot(dx, dy);
  double t_exit = 1.0;
  if (dx > 0) t_exit = std::min(t_exit, (hi_x - vehicle[0]) / dx);
  if (dx < 0) t_exit = std::min(t_exit, (lo_x - vehicle[0]) / dx);
  if (dy > 0) t_exit = std::min(t_exit, (hi_y - vehicle[1]) / dy);
  if (dy < 0) t_exit = std::min(t_exit, (lo_y - vehicle[1]) / dy);
  const double bearing = std::atan2(dy, dx);
  const double ux = dx / length, uy = dy / length;
  constexpr double kStepM = 0.5;
  for (double d = t_exit * length; d >= min_goal_distance_m; d -= kStepM) {
    const double x = vehicle[0] + ux * d, y = vehicle[1] + uy * d;
    if (auto s = standing_state(car, x, y, bearing, waypoint[3])) return WindowGoal{*s, true};
  }
  const double cx = vehicle[0] + ux * t_exit * length, cy = vehicle[1] + uy * t_exit * length;
  constexpr int kAngles = 16;
  for (double radius = kStepM; radius <= 5.0; radius += kStepM) {
    for (int k = 0; k < kAngles; ++k) {
      const double a = kTwoPi * k / kAngles;
      const double x = cx + radius * std::cos(a), y = cy + radius * std::sin(a);
      if (!inside(x, y) || std::hypot(x - vehicle[0], y - vehicle[1]) < min_goal_distance_m) continue;
      if (auto s = standing_state(car, x, y, std::atan2(y - vehicle[1], x - vehicle[0]), waypoint[3])) {
        return WindowGoal{*s, true};
      }
    }
  }
  return std::nullopt;
}

}  // namespace bigha::closed_loop
