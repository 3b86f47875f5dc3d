#include "bigha/core/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace bigha {
namespace {

constexpr Rgb kForwardExpanded{20, 90, 220};
constexpr Rgb kForwardFrozen{150, 190, 250};
constexpr Rgb kBackwardExpanded{230, 120, 10};
constexpr Rgb kBackwardFrozen{250, 200, 140};
constexpr Rgb kPath{200, 0, 40};
constexpr Rgb kNearMeet{200, 0, 200};
constexpr Rgb kStart{0, 160, 60};
constexpr Rgb kGoal{200, 20, 20};
constexpr Rgb kText{20, 20, 20};

}  // namespace

void draw_footprint(RgbImage& img, double x_m, double y_m, double theta_rad, const Footprint& f, Rgb colour,
                    int thickness_px) {
  const MapToPixel& m = img.map_to_pixel();
  const double c = std::cos(theta_rad), sn = std::sin(theta_rad);
  const double hl = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  const double u[4] = {hl, hl, -hl, -hl}, v[4] = {hw, -hw, -hw, hw};
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const double x0 = x_m + c * u[i] - sn * v[i], y0 = y_m + sn * u[i] + c * v[i];
    const double x1 = x_m + c * u[j] - sn * v[j], y1 = y_m + sn * u[j] + c * v[j];
    img.draw_line(static_cast<int>(m.x_px(x0)), static_cast<int>(m.y_px(y0)), static_cast<int>(m.x_px(x1)),
                  static_cast<int>(m.y_px(y1)), colour, thickness_px);
  }
  // Heading tick from the centre to the front.
  img.draw_line(static_cast<int>(m.x_px(x_m)), static_cast<int>(m.y_px(y_m)), static_cast<int>(m.x_px(x_m + c * hl)),
                static_cast<int>(m.y_px(y_m + sn * hl)), colour, thickness_px);
}

RgbImage add_legend_panel(const RgbImage& img, const std::string& title, const std::vector<std::string>& lines,
                          const std::vector<LegendItem>& items) {
  const int scale = img.width() >= 800 ? 2 : 1;
  const int line_h = RgbImage::text_height("A", scale) + 4 * scale;
  const int pad = 4 * scale;
  // Items flow in columns of equal width, as many per row as fit.
  int item_w = 1;
  for (const LegendItem& it : items) item_w = std::max(item_w, 14 * scale + RgbImage::text_width(it.label, scale) + 3 * pad);
  const int per_row = std::max(1, (img.width() - 2 * pad) / item_w);
  const int item_rows = (static_cast<int>(items.size()) + per_row - 1) / per_row;
  const int panel_h = (1 + static_cast<int>(lines.size()) + item_rows) * line_h + 2 * pad;
  RgbImage out(img.width(), img.height() + panel_h, {255, 255, 255});
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) out.set(x, y, img.get(x, y));
  out.set_map_to_pixel(img.map_to_pixel());
  int y = img.height() + pad;
  out.draw_text(pad, y, title, kText, scale);
  y += line_h;
  for (const std::string& line : lines) {
    out.draw_text(pad, y, line, kText, scale);
    y += line_h;
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int x = pad + static_cast<int>(i % per_row) * item_w;
    const int yy = y + static_cast<int>(i / per_row) * line_h;
    out.fill_rect(x, yy, 10 * scale, 7 * scale, items[i].colour);
    out.draw_text(x + 14 * scale, yy, items[i].label, kText, scale);
  }
  return out;
}

RgbImage render_plan(const MapSnapshot& map, const PlanProblem& problem, const PlanResult& result,
                     const std::string& title, int max_side_px) {
  RgbImage img = render_map(map.grid, max_side_px);
  const MapToPixel& m = img.map_to_pixel();
  auto px = [&](double x) { return static_cast<int>(std::lround(m.x_px(x))); };
  auto py = [&](double y) { return static_cast<int>(std::lround(m.y_px(y))); };

  // Frozen / unexpanded first, expanded on top.
  for (int pass = 0; pass < 2; ++pass) {
    for (const TreeVertex& v : result.tree) {
      if (v.expanded != (pass == 1)) continue;
      const bool fwd = v.direction == 0;
      const Rgb colour = fwd ? (v.expanded ? kForwardExpanded : kForwardFrozen)
                             : (v.expanded ? kBackwardExpanded : kBackwardFrozen);
      img.draw_line(px(v.parent_x), py(v.parent_y), px(v.x), py(v.y), colour, 1);
    }
  }
  if (result.best) {
    const auto& path = result.best->path;
    for (std::size_t i = 1; i < path.size(); ++i) {
      img.draw_line(px(path[i - 1][0]), py(path[i - 1][1]), px(path[i][0]), py(path[i][1]), kPath, 3);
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
    std::snprintf(stats, sizeof stats, "no path (%s)  expansions F %llu B %llu  %.1f ms",
                  std::string(to_string(result.status)).c_str(),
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
  if (!result.near_meet.empty()) items.push_back({kNearMeet, "near-meet"});
  items.insert(items.end(), {{kStart, "start"}, {kGoal, "goal"}});
  return add_legend_panel(img, title, {stats}, items);
}

void write_plan_png(const std::string& path, const MapSnapshot& map, const PlanProblem& problem,
                    const PlanResult& result, const std::string& title, int max_side_px) {
  render_plan(map, problem, result, title, max_side_px).write_png(path);
}

}  // namespace bigha
