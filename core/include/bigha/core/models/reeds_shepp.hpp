#pragma once
// Shortest Reeds-Shepp paths: a car with a minimum turning radius that drives forwards and backwards
// (Reeds & Shepp 1990; the word formulas in the form of Soueres & Laumond). The car models call the
// length in their heuristic on every generated vertex, so it allocates nothing and prunes words whose
// length cannot beat the best one found so far.
//
// The result is the optimum over all 48 words (families CSC, CCC, CCCC, CCSC and CCSCC under
// time-flip, reflection and backwards symmetries). It is a metric on poses: symmetric, zero for
// identical poses, at least the Euclidean distance, invariant under rigid motions of both poses and
// under mirroring the plane (so the y-down map frame needs no special case).
//
// Units: metres and radians; poses follow the models' convention x += cos(theta) ds,
// y += sin(theta) ds, theta += curvature * ds.
#include <limits>
#include <vector>

namespace bigha {

// Shortest path length (metres) from pose (x0, y0, th0) to pose (x1, y1, th1) for turning radius
// radius_m > 0. +infinity for non-finite input.
double reeds_shepp_length(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m);

// The same for unit radius with the goal expressed in the start's frame: goal position (x, y) and
// heading change phi (any finite value).
double reeds_shepp_length_unit(double x, double y, double phi);

// For heuristics that only need the length where it exceeds a threshold: exact when the optimum is
// above floor_m; otherwise it may stop at the first path it finds no longer than floor_m and return
// that path's length (<= floor_m, >= the optimum). Far cheaper than the full minimum when many paths
// beat the floor.
double reeds_shepp_length_above(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m,
                                double floor_m);
double reeds_shepp_length_unit_above(double x, double y, double phi, double floor);

// An upper bound, metres, of the Reeds-Shepp distance from a reference pose to any pose of the box
// |along| <= along_m, |cross| <= cross_m, |heading| <= heading_rad in the reference's frame. The car
// models subtract it from RS(s, goal) for a heuristic that is admissible for the whole goal region
// (triangle inequality: RS(s, g') >= RS(s, goal) - RS(g', goal)). Dense sampling plus a margin that
// provably covers the poses between samples (see the .cpp); about max_samples RS evaluations.
double reeds_shepp_box_bound(double along_m, double cross_m, double heading_rad, double radius_m,
                             int max_samples = 40000);
// The same, memoised per (tolerances, radius, samples) for the whole process (thread safe).
double reeds_shepp_box_bound_cached(double along_m, double cross_m, double heading_rad, double radius_m,
                                    int max_samples);

// One shortest path, for rendering, analytic connections and tests.
struct ReedsSheppPath {
  double length_m = std::numeric_limits<double>::infinity();
  int num_segments = 0;
  // 'L': curvature +1/r (theta grows), 'S': straight, 'R': curvature -1/r.
  char type[5] = {};
  // Signed arc length of each segment, metres: > 0 driven forwards, < 0 backwards.
  double segment_m[5] = {};
};
ReedsSheppPath reeds_shepp_path(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m);
// Every candidate word's path (each one really ends at the goal), shortest first: the kinematic car's
// connection tries them in this order until one is free. Empty for non-finite input.
std::vector<ReedsSheppPath> reeds_shepp_paths(double x0, double y0, double th0, double x1, double y1, double th1,
                                              double radius_m);

}  // namespace bigha
