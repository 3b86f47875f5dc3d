// Prints the demo problem of the daemon's generated map `city` (seed 7) as "sx sy stheta gx gy gtheta",
// for the Cyclone DDS client of the interop test.
#include <cstdio>

#include "bigha/core/map_generator.hpp"

int main() {
  const bigha::DemoProblem p = bigha::city_demo_problem(7);
  std::printf("%.6f %.6f %.6f %.6f %.6f %.6f\n", p.start[0], p.start[1], p.start[2], p.goal[0], p.goal[1], p.goal[2]);
  return 0;
}
