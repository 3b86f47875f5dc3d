#pragma once
// The real maps the core tests plan on, read once per test binary from BIGHA_DATA_DIR (never copied
// into the repository; see ../shared/data/README.md for their sources and licences).
#include <string>

#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"

namespace bigha::testing {

// Built in place: GCC 12 warns falsely (-Warray-bounds) on BIGHA_DATA_DIR + "/maps/" + rel inlined.
inline std::string data(const std::string& rel) {
  std::string path(BIGHA_DATA_DIR);
  path += "/maps/";
  path += rel;
  return path;
}

inline const MapSnapshotPtr& berlin() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(data("street/Berlin_0_1024.map"), 0.1), "berlin");
  return m;
}
inline const MapSnapshotPtr& race2() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(data("offroad/race-2.npy"), 0.1), "race-2");
  return m;
}

}  // namespace bigha::testing
