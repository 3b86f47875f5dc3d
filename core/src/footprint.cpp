// Footprints (collision.hpp): the rectangle's and the polygon's radii and bounding box, and the one
// check and normalisation of a footprint.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "bigha/core/angles.hpp"
#include "bigha/core/collision.hpp"

namespace bigha {
// Named, so that the unity build's batches do not mix these helpers with other files'.
namespace footprint_detail {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string vertex_field(std::size_t i) {
  std::string f = "polygon_m[";
  f += std::to_string(i);
  f += ']';
  return f;
}

std::string vertex_text(const std::array<double, 2>& p) {
  std::string t = "(";
  t += num(p[0]);
  t += ", ";
  t += num(p[1]);
  t += ") m";
  return t;
}

FootprintBox box_of(const std::vector<std::array<double, 2>>& p) {
  FootprintBox b{p[0][0], p[0][0], p[0][1], p[0][1]};
  for (const auto& [u, v] : p) {
    b.u_min_m = std::min(b.u_min_m, u), b.u_max_m = std::max(b.u_max_m, u);
    b.v_min_m = std::min(b.v_min_m, v), b.v_max_m = std::max(b.v_max_m, v);
  }
  return b;
}

// Twice the signed area (shoelace): > 0 for counter-clockwise vertices.
double twice_area(const std::vector<std::array<double, 2>>& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % n];
    a += q[0] * r[1] - q[1] * r[0];
  }
  return a;
}

// The extents' rule of both shapes: 0.01..100 m each, neither more than 100 times the other (a
// needle-thin footprint splits into billions of collision pieces). `what` names the extents for a
// polygon (whose field is polygon_m); empty for the rectangle, whose fields are the extents.
std::optional<FootprintProblem> extents_problem(double length, double width, const char* length_field,
                                                const char* width_field, const char* what) {
  auto in_range = [](double v) { return v >= kMinFootprintExtentM && v <= kMaxFootprintExtentM; };
  auto range = [&](const char* extent, double v) {
    std::string m = what;
    m += extent;
    m += "must be ";
    m += num(kMinFootprintExtentM);
    m += "..";
    m += num(kMaxFootprintExtentM);
    m += " m, got ";
    m += num(v);
    m += " m";
    return m;
  };
  const bool polygon = *what != 0;
  if (!in_range(length)) return FootprintProblem{length_field, range(polygon ? "extent along the heading (u) " : "", length)};
  if (!in_range(width)) return FootprintProblem{width_field, range(polygon ? "extent across the heading (v) " : "", width)};
  if (length > 100 * width || width > 100 * length) {
    std::string m = what;
    m += num(length);
    m += " m x ";
    m += num(width);
    m += " m: neither extent may be more than 100 times the other";
    return FootprintProblem{length_field, std::move(m)};
  }
  return std::nullopt;
}

std::optional<FootprintProblem> polygon_problem(const std::vector<std::array<double, 2>>& p) {
  const std::size_t n = p.size();
  if (n < static_cast<std::size_t>(kMinFootprintVertices) || n > static_cast<std::size_t>(kMaxFootprintVertices)) {
    return FootprintProblem{"polygon_m", "has " + std::to_string(n) + " vertices; a footprint polygon needs " +
                                             std::to_string(kMinFootprintVertices) + " to " +
                                             std::to_string(kMaxFootprintVertices) + " (u, v) vertices, metres"};
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p[i][0]) || !std::isfinite(p[i][1]))
      return FootprintProblem{vertex_field(i), vertex_text(p[i]) + " is not a pair of finite numbers"};
    if (std::abs(p[i][0]) > kMaxFootprintExtentM || std::abs(p[i][1]) > kMaxFootprintExtentM) {
      return FootprintProblem{vertex_field(i), vertex_text(p[i]) + " lies more than " + num(kMaxFootprintExtentM) +
                                                   " m from the state's origin along u or v"};
    }
  }
  const double area2 = twice_area(p);
  const FootprintBox box = box_of(p);
  const double span = std::hypot(box.u_max_m - box.u_min_m, box.v_max_m - box.v_min_m);
  if (!(std::abs(area2) > 1e-12 * span * span)) {
    return FootprintProblem{"polygon_m", "encloses no area: its vertices lie on one line (or on one point)"};
  }
  const double sign = area2 < 0 ? -1.0 : 1.0;  // clockwise input is checked as if reversed
  double turning = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& prev = p[(i + n - 1) % n];
    const auto& here = p[i];
    const auto& next = p[(i + 1) % n];
    const double ax = here[0] - prev[0], ay = here[1] - prev[1];
    const double bx = next[0] - here[0], by = next[1] - here[1];
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    if (!(lb > 0)) return FootprintProblem{vertex_field((i + 1) % n), "repeats " + vertex_field(i) + " " + vertex_text(here)};
    const double cross = sign * (ax * by - ay * bx), dot = ax * bx + ay * by;
    // Sine of the turn below 1e-9: the three vertices lie on one line (or the polygon folds back).
    if (!(cross > 1e-9 * la * lb)) {
      if (cross < -1e-9 * la * lb || dot < 0) {
        return FootprintProblem{vertex_field(i), vertex_text(here) + " makes the outline non-convex: the turn there goes "
                                                 "the other way round from the others (vertices must follow a convex outline in order)"};
      }
      return FootprintProblem{vertex_field(i), vertex_text(here) + " lies on the line through its neighbours " +
                                                   vertex_text(prev) + " and " + vertex_text(next) + ": leave it out"};
    }
    turning += std::atan2(cross, dot);
  }
  // Every turn goes one way; a convex outline goes round once (a star polygon's turns add up to 4 pi).
  if (turning > 3 * kPi) {
    return FootprintProblem{"polygon_m", "goes round more than once (it crosses itself): list the vertices in their "
                                         "order around a convex outline"};
  }
  return std::nullopt;
}


}  // namespace
}  // namespace footprint_detail
using namespace footprint_detail;

std::string FootprintProblem::text() const {
  std::string t = field;
  t += ": ";
  t += message;
  return t;
}

double Footprint::circumscribed_radius_m() const {
  if (polygon_m.empty()) return 0.5 * std::hypot(length_m, width_m);
  double r = 0;
  for (const auto& [u, v] : polygon_m) r = std::max(r, std::hypot(u, v));
  return r;
}

double Footprint::inscribed_radius_m() const {
  if (polygon_m.empty()) return 0.5 * (length_m < width_m ? length_m : width_m);
  // The origin's distance from each edge's line, on the inner side; 0 if it is outside any edge.
  const double sign = twice_area(polygon_m) < 0 ? -1.0 : 1.0;
  double r = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = polygon_m.size(); i < n; ++i) {
    const auto& a = polygon_m[i];
    const auto& b = polygon_m[(i + 1) % n];
    const double ex = b[0] - a[0], ey = b[1] - a[1], len = std::hypot(ex, ey);
    if (!(len > 0)) continue;
    // Positive when the origin lies to the inner side of edge a -> b.
    const double d = sign * (ex * (0 - a[1]) - ey * (0 - a[0])) / len;
    r = std::min(r, d);
  }
  return r > 0 && std::isfinite(r) ? r : 0.0;
}

FootprintBox Footprint::bounding_box_m() const {
  if (polygon_m.empty()) return {-0.5 * length_m, 0.5 * length_m, -0.5 * width_m, 0.5 * width_m};
  return box_of(polygon_m);
}

std::optional<FootprintProblem> footprint_problem(const Footprint& f) {
  if (f.polygon_m.empty()) {
    return extents_problem(f.length_m, f.width_m, "length_m", "width_m", "");
  }
  if (auto e = polygon_problem(f.polygon_m)) return e;
  const FootprintBox b = box_of(f.polygon_m);
  return extents_problem(b.u_max_m - b.u_min_m, b.v_max_m - b.v_min_m, "polygon_m", "polygon_m", "the bounding box's ");
}

std::optional<FootprintProblem> normalize_footprint(Footprint& f) {
  if (auto e = footprint_problem(f)) return e;
  if (f.polygon_m.empty()) return std::nullopt;
  if (twice_area(f.polygon_m) < 0) std::reverse(f.polygon_m.begin(), f.polygon_m.end());
  const FootprintBox b = box_of(f.polygon_m);
  f.length_m = b.u_max_m - b.u_min_m;
  f.width_m = b.v_max_m - b.v_min_m;
  return std::nullopt;
}

}  // namespace bigha
