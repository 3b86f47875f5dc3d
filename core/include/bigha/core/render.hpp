#pragma once
// Pictures of maps and plans, north up (REP 103: +x to the right, +y up, headings counter-clockwise):
// the map with unknown cells in their own colour and the world axes' origin marked; on plans the
// forward and backward trees (expanded vertices strong, frozen or unexpanded ones lighter), the best
// path, the near-meet, the start and goal footprints and the goal region; below, a legend panel with
// a scale bar in metres. Drawn with cairo (image.hpp).
#include <string>
#include <vector>

#include "bigha/core/collision.hpp"
#include "bigha/core/image.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/models/goal_tolerance.hpp"
#include "bigha/core/planner.hpp"

namespace bigha {

// Colours of the map picture, for legends.
inline constexpr Rgb kMapObstacleColour{35, 35, 40};
inline constexpr Rgb kMapUnknownColour{125, 140, 185};

// A picture of the map whose longer side is at most max_side_px: an integer number of pixels per cell
// when the map is smaller, otherwise each pixel shows the cells it covers (an obstacle among them
// wins, then an unknown cell, else the least traversable). Obstacles are dark, unknown cells
// slate blue, free cells light, intermediate traversability darker grey; with an elevation layer,
// free ground is tinted from green (low) to tan (high) and hill-shaded with light from the
// north-west. The world origin (0, 0), or the map's lower-left corner when (0, 0) lies outside,
// is marked with x and y arrows. The result's map_to_pixel() converts world metres to its pixels.
RgbImage render_map(const GridMap& map, int max_side_px = 1024);

// The outline of a footprint (the rectangle, or the polygon) at the state (x, y) metres with heading
// theta (radians), plus a tick from the state to the front (of a polygon's bounding box), drawn
// through img.map_to_pixel().
void draw_footprint(RgbImage& img, double x_m, double y_m, double theta_rad, const Footprint& footprint, Rgb colour,
                    double width_px = 2.0);
// The goal region of a car (a box along_track_m x cross_track_m each side of the goal, turned by its
// heading), translucent and dashed.
void draw_goal_region(RgbImage& img, double x_m, double y_m, double theta_rad, const GoalTolerance& tolerance,
                      Rgb colour);

struct LegendItem {
  Rgb colour;
  std::string label;
};

// `picture` with a white panel below it holding the title, one line per entry of `lines`, a scale
// bar in metres at the picture's map_to_pixel() scale with "north up", and the items as colour
// swatches with labels, flowing in columns as many per row as fit. Text is larger on pictures at
// least 800 pixels wide. The result keeps picture's map_to_pixel().
RgbImage add_legend_panel(const RgbImage& picture, const std::string& title, const std::vector<std::string>& lines,
                          const std::vector<LegendItem>& items);

// The length of a scale bar for a picture: 1, 2 or 5 times a power of ten metres, the largest that
// is at most max_px long at px_per_m.
double scale_bar_length_m(double px_per_m, double max_px);

RgbImage render_plan(const MapSnapshot& map, const PlanProblem& problem, const PlanResult& result,
                     const std::string& title, int max_side_px = 1024);

// Renders and writes a PNG; throws std::runtime_error naming the path on failure.
void write_plan_png(const std::string& path, const MapSnapshot& map, const PlanProblem& problem,
                    const PlanResult& result, const std::string& title, int max_side_px = 1024);

}  // namespace bigha
