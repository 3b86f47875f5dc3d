#pragma once
// Pictures of a plan: the map, the forward and backward trees (expanded vertices strong, frozen or
// unexpanded ones lighter), the best path, the near-meet, start and goal footprints, and a legend.
#include <string>
#include <vector>

#include "bigha/core/collision.hpp"
#include "bigha/core/image.hpp"
#include "bigha/core/map_snapshot.hpp"
#include "bigha/core/planner.hpp"

namespace bigha {

// The outline of a footprint centred at (x, y) metres with heading theta (radians), plus a tick from
// the centre to the front, drawn through img.map_to_pixel().
void draw_footprint(RgbImage& img, double x_m, double y_m, double theta_rad, const Footprint& footprint, Rgb colour,
                    int thickness_px = 2);

struct LegendItem {
  Rgb colour;
  std::string label;
};

// `picture` with a white panel below it holding the title, one line per entry of `lines`, and the
// items as colour swatches with labels, flowing in columns as many per row as fit. Text is twice as
// large on pictures at least 800 pixels wide. The result keeps picture's map_to_pixel().
RgbImage add_legend_panel(const RgbImage& picture, const std::string& title, const std::vector<std::string>& lines,
                          const std::vector<LegendItem>& items);

RgbImage render_plan(const MapSnapshot& map, const PlanProblem& problem, const PlanResult& result,
                     const std::string& title, int max_side_px = 1024);

// Renders and writes a PNG; throws std::runtime_error naming the path on failure.
void write_plan_png(const std::string& path, const MapSnapshot& map, const PlanProblem& problem,
                    const PlanResult& result, const std::string& title, int max_side_px = 1024);

}  // namespace bigha
