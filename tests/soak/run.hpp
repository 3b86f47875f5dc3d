#pragma once
// The soak's phases: start the daemon and the monitor, publish the map, run the clients while the
// daemon's memory is sampled, drain, judge and print the figures (the last line is what ctest and
// scripts/test.sh parse). 0: every check passed, 1: one failed.
#include "soak_options.hpp"

namespace bigha::soak {

int run(const Options& o);

}  // namespace bigha::soak
