#pragma once
// The maps a daemon holds from the start, named in its configuration.
#include <string>
#include <vector>

#include "bigha/core/map_snapshot.hpp"
#include "config.pb.h"

namespace bigha::service {

// Expands ${VAR} from the environment (an unset variable is an error naming it) and resolves a
// relative path from `base_dir` (the configuration file's folder; empty: the working directory):
// the paths of built-in maps and of vehicle profiles.
std::string expand_config_path(const std::string& path, const std::string& base_dir);

// Builds every configured map as version 1. Throws std::runtime_error naming the map id and file.
std::vector<MapSnapshotPtr> load_builtin_maps(const DaemonConfig& config, const std::string& base_dir);

}  // namespace bigha::service
