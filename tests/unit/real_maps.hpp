#pragma once
// The real maps the core tests plan on, read once per test binary from BIGHA_DATA_DIR (never copied
// into the repository; see ../shared/data/README.md for their sources and licences).
#include <string>

#include "bigha/core/map_io.hpp"
#include "bigha/core/map_snapshot.hpp"

namespace bigha::testing {

inline std::string data(const std::string& rel) { return std::string(BIGHA_DATA_DIR) + "/maps/" + rel; }

inline const MapSnapshotPtr& berlin() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(data("street/Berlin_0_1024.map"), 0.1), "berlin");
  return m;
}
inline const MapSnapshotPtr& race2() {
  static const MapSnapshotPtr m = MapSnapshot::build(load_map(data("offroad/race-2.npy"), 0.1), "race-2");
  return m;
}

}  // namespace bigha::testing
