// Plan pictures: trees, path, near-meet, footprints and goal region over render_map, and the legend
// panel with its scale bar.
#include "bigha/core/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace bigha {
namespace {

constexpr Rgb kForwardExpanded{20, 90, 220};
constexpr Rgb kForwardFrozen{150, 190, 250};
constexpr Rgb kBackwardExpanded{230, 120, 10};
constexpr Rgb kBackwardFrozen{250, 200, 140};
constexpr Rgb kPath{200, 0, 40};
constexpr Rgb kNearMeet{200, 0, 200};
constexpr Rgb kPartial{0, 140, 140};  // dashed: a partial path is not a solution
constexpr Rgb kStart{0, 160, 60};
constexpr Rgb kGoal{200, 20, 20};
constexpr Rgb kText{20, 20, 20};

// The corners of a box of half-sizes (half_u along theta, half_v across) centred at (x, y), in
// picture coordinates.
std::vector<double> box_px(const MapToPixel& m, double x, double y, double theta, double half_u, double half_v) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double u[4] = {half_u, half_u, -half_u, -half_u}, v[4] = {half_v, -half_v, -half_v, half_v};
  std::vector<double> xy;
  for (int i = 0; i < 4; ++i) {
    xy.push_back(m.x_px(x + c * u[i] - s * v[i]));
    xy.push_back(m.y_px(y + s * u[i] + c * v[i]));
  }
  return xy;
}

std::string scale_text(double metres) {
  char text[32];
  if (metres >= 1000) {
    std::snprintf(text, sizeof text, "%g km", metres / 1000);
  } else if (metres >= 1) {
    std::snprintf(text, sizeof text, "%g m", metres);
  } else {
    std::snprintf(text, sizeof text, "%g cm", metres * 100);
  }
  return text;
}

}  // namespace

double scale_bar_length_m(double px_per_m, double max_px) {
  if (!(px_per_m > 0) || !(max_px > 0)) return 0;
  const double max_m = max_px / px_per_m;
  double unit = std::pow(10.0, std::floor(std::log10(max_m)));
  for (const double k : {5.0, 2.0, 1.0}) {
    if (k * unit <= max_m * (1 + 1e-12)) return k * unit;
  }
  return unit;
}

void draw_footprint(RgbImage& img, double x_m, double y_m, double theta_rad, const Footprint& f, Rgb colour,
                    double width_px) {
  const MapToPixel& m = img.map_to_pixel();
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  if (f.is_polygon()) {
    std::vector<double> xy;
    for (const auto& [u, v] : f.polygon_m) {
      xy.push_back(m.x_px(x_m + c * u - s * v));
      xy.push_back(m.y_px(y_m + s * u + c * v));
    }
    img.draw_polygon(xy, colour, width_px);
  } else {
    img.draw_polygon(box_px(m, x_m, y_m, theta_rad, 0.5 * f.length_m, 0.5 * f.width_m), colour, width_px);
  }
  // Heading tick from the state's origin to the front (of the bounding box, for a polygon).
  const double hl = f.bounding_box_m().u_max_m;
  img.draw_line(m.x_px(x_m), m.y_px(y_m), m.x_px(x_m + c * hl), m.y_px(y_m + s * hl),
                colour, width_px);
}

void draw_goal_region(RgbImage& img, double x_m, double y_m, double theta_rad, const GoalTolerance& tolerance,
                      Rgb colour) {
  img.draw_polygon(box_px(img.map_to_pixel(), x_m, y_m, theta_rad, tolerance.along_track_m, tolerance.cross_track_m),
                   colour, 1.5, 0.18, true);
}

RgbImage add_legend_panel(const RgbImage& img, const std::string& title, const std::vector<std::string>& lines,
                          const std::vector<LegendItem>& items) {
  const double size = img.width() >= 800 ? 16.0 : 11.0;
  const double line_h = RgbImage::measure_text("Ag", size).height_px + 0.3 * size;
  const double pad = 0.35 * size;
  const double swatch_w = 1.2 * size, swatch_h = 0.7 * size;
  // Items flow in columns of equal width, as many per row as fit.
  double item_w = 1;
  for (const LegendItem& it : items) {
    item_w = std::max(item_w, swatch_w + 0.5 * size + RgbImage::measure_text(it.label, size).width_px + 2 * pad);
  }
  const int per_row = std::max(1, static_cast<int>((img.width() - 2 * pad) / item_w));
  const int item_rows = (static_cast<int>(items.size()) + per_row - 1) / per_row;
  const int rows = 2 + static_cast<int>(lines.size()) + item_rows;  // title, lines, scale bar, items
  const int panel_h = static_cast<int>(std::ceil(rows * line_h + 2 * pad));
  RgbImage out(img.width(), img.height() + panel_h, {255, 255, 255});
  out.paste(img, 0, 0);
  out.set_map_to_pixel(img.map_to_pixel());
  double y = img.height() + pad;
  out.draw_text(pad, y, title, kText, size);
  y += line_h;
  for (const std::string& line : lines) {
    out.draw_text(pad, y, line, kText, size);
    y += line_h;
  }
  // Scale bar at the picture's scale: a bar with end ticks, its length, and the frame in words.
  const double px_per_m = img.map_to_pixel().px_per_m;
  const double bar_m = scale_bar_length_m(px_per_m, std::min(0.3 * img.width(), 12.0 * size));
  const double bar_px = bar_m * px_per_m, bar_y = y + 0.5 * line_h;
  if (bar_px >= 1) {
    out.draw_line(pad, bar_y, pad + bar_px, bar_y, kText, 2.0);
    out.draw_line(pad, bar_y - 0.3 * size, pad, bar_y + 0.3 * size, kText, 2.0);
    out.draw_line(pad + bar_px, bar_y - 0.3 * size, pad + bar_px, bar_y + 0.3 * size, kText, 2.0);
    out.draw_text(pad + bar_px + 0.5 * size, y, scale_text(bar_m) + "    north up: x east, y north, headings counter-clockwise",
                  kText, size);
  }
  y += line_h;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const double x = pad + static_cast<double>(i % per_row) * item_w;
    const double yy = y + static_cast<double>(i / per_row) * line_h;
    out.fill_rect(x, yy + 0.25 * size, swatch_w, swatch_h, items[i].colour);
    out.draw_text(x + swatch_w + 0.5 * size, yy, items[i].label, kText, size);
  }
  return out;
}

RgbImage render_plan(const MapSnapshot& map, const PlanProblem& problem, const PlanResult& result,
                     const std::string& title, int max_side_px) {
  RgbImage img = render_map(map.grid, max_side_px);
  const MapToPixel& m = img.map_to_pixel();

  // Frozen / unexpanded first, expanded on top; one stroke per kind of edge.
  std::vector<double> edges[4];  // forward frozen, backward frozen, forward expanded, backward expanded
  for (const TreeVertex& v : result.tree) {
    std::vector<double>& e = edges[(v.expanded ? 2 : 0) + (v.direction == 0 ? 0 : 1)];
    e.insert(e.end(), {m.x_px(v.parent_x), m.y_px(v.parent_y), m.x_px(v.x), m.y_px(v.y)});
  }
  const Rgb edge_colours[4] = {kForwardFrozen, kBackwardFrozen, kForwardExpanded, kBackwardExpanded};
  for (int k = 0; k < 4; ++k) img.draw_segments(edges[k], edge_colours[k], 1.0);
  const bool has_heading = problem.goal.size() >= 3;
  if (problem.goal.size() >= 2) {
    if (has_heading) {
      draw_goal_region(img, problem.goal[0], problem.goal[1], problem.goal[2], problem.tolerance, kGoal);
    } else {  // point2d: a disc of radius along_track_m
      img.fill_circle(m.x_px(problem.goal[0]), m.y_px(problem.goal[1]), m.length_px(problem.tolerance.along_track_m), kGoal,
                      0.18);
    }
  }
  if (result.best) {
    const auto& path = result.best->path;
    for (std::size_t i = 1; i < path.size(); ++i) {
      img.draw_line(m.x_px(path[i - 1][0]), m.y_px(path[i - 1][1]), m.x_px(path[i][0]), m.y_px(path[i][1]), kPath, 3.0);
    }
  }
  if (result.partial) {  // dashes of 8 px along the path, whatever its integration steps
    const auto& path = result.partial->path;
    double along_px = 0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const double x0 = m.x_px(path[i - 1][0]), y0 = m.y_px(path[i - 1][1]), x1 = m.x_px(path[i][0]), y1 = m.y_px(path[i][1]);
      if (std::fmod(along_px, 16.0) < 8.0) img.draw_line(x0, y0, x1, y1, kPartial, 3.0);
      along_px += std::hypot(x1 - x0, y1 - y0);
    }
  }
  for (const auto& s : result.near_meet) {
    if (s.size() >= 2) img.fill_circle(m.x_px(s[0]), m.y_px(s[1]), 6, kNearMeet);
  }
  auto footprint_at = [&](const std::vector<double>& s, Rgb colour) {
    if (s.size() >= 2) draw_footprint(img, s[0], s[1], s.size() >= 3 ? s[2] : 0.0, problem.footprint, colour);
  };
  footprint_at(problem.start, kStart);
  footprint_at(problem.goal, kGoal);

  // Legend in a panel below the map, so it never hides the start or goal.
  char stats[256];
  if (result.best) {
    std::snprintf(stats, sizeof stats, "cost %.2f  solutions %u  expansions F %llu B %llu  %.1f ms", result.best->cost,
                  result.solutions, static_cast<unsigned long long>(result.expansions_forward),
                  static_cast<unsigned long long>(result.expansions_backward), result.elapsed_ms);
  } else {
    std::snprintf(stats, sizeof stats, "no path (%s)%s  expansions F %llu B %llu  %.1f ms",
                  std::string(to_string(result.status)).c_str(), result.partial ? ", a partial path" : "",
                  static_cast<unsigned long long>(result.expansions_forward),
                  static_cast<unsigned long long>(result.expansions_backward), result.elapsed_ms);
  }
  // Only what the picture shows (a plan received from the daemon carries no tree).
  std::vector<LegendItem> items;
  if (!result.tree.empty()) {
    items.insert(items.end(), {{kForwardExpanded, "forward expanded"}, {kForwardFrozen, "forward frozen/open"},
                               {kBackwardExpanded, "backward expanded"}, {kBackwardFrozen, "backward frozen/open"}});
  }
  if (result.best) items.push_back({kPath, "best path"});
  if (result.partial) items.push_back({kPartial, "partial (not a solution)"});
  if (!result.near_meet.empty()) items.push_back({kNearMeet, "near-meet"});
  items.insert(items.end(), {{kStart, "start"}, {kGoal, "goal and goal region"}, {kMapObstacleColour, "obstacle"}});
  if (map.grid.has_unknown()) {
    items.push_back({kMapUnknownColour, map.grid.allow_unknown ? "unknown (allowed)" : "unknown (treated as obstacle)"});
  }
  return add_legend_panel(img, title, {stats}, items);
}

void write_plan_png(const std::string& path, const MapSnapshot& map, const PlanProblem& problem,
                    const PlanResult& result, const std::string& title, int max_side_px) {
  render_plan(map, problem, result, title, max_side_px).write_png(path);
}

}  // namespace bigha
