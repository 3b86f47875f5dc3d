#include "builtin_maps.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "bigha/core/map_generator.hpp"
#include "bigha/core/map_io.hpp"

namespace bigha::service {

std::string expand_config_path(const std::string& path, const std::string& base_dir) {
  std::string out;
  for (std::size_t i = 0; i < path.size();) {
    if (path.compare(i, 2, "${") == 0) {
      const std::size_t end = path.find('}', i + 2);
      if (end == std::string::npos) throw std::runtime_error("path '" + path + "': '${' without a closing '}'");
      const std::string name = path.substr(i + 2, end - i - 2);
      const char* value = std::getenv(name.c_str());
      if (value == nullptr) {
        throw std::runtime_error("path '" + path + "' uses ${" + name + "}, but the environment does not set " + name);
      }
      out += value;
      i = end + 1;
    } else {
      out += path[i++];
    }
  }
  std::filesystem::path p(out);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  return p.lexically_normal().string();
}

std::vector<MapSnapshotPtr> load_builtin_maps(const DaemonConfig& config, const std::string& base_dir) {
  std::vector<MapSnapshotPtr> maps;
  for (const BuiltinMap& m : config.builtin_maps()) {
    const double resolution = m.resolution_m() > 0 ? m.resolution_m() : 0.1;
    GridMap grid;
    try {
      if (m.source_case() == BuiltinMap::kPath) {
        grid = load_map(expand_config_path(m.path(), base_dir), resolution);
      } else if (m.generated() == "city") {
        grid = m.width() > 0 && m.height() > 0
                   ? generate_city_map(m.seed(), static_cast<int>(m.width()), static_cast<int>(m.height()), resolution)
                   : generate_city_map(m.seed(), 600, 600, resolution);
      } else {
        grid = m.width() > 0 && m.height() > 0
                   ? generate_terrain_map(m.seed(), static_cast<int>(m.width()), static_cast<int>(m.height()), resolution)
                   : generate_terrain_map(m.seed(), 400, 400, resolution);
      }
      maps.push_back(MapSnapshot::build(std::move(grid), m.id(), 1));
    } catch (const std::exception& e) {
      throw std::runtime_error("built-in map '" + m.id() + "': " + e.what());
    }
    spdlog::info("built-in map '{}' loaded: {} x {} cells at {} m", m.id(), maps.back()->grid.width,
                 maps.back()->grid.height, maps.back()->grid.resolution_m);
  }
  return maps;
}

}  // namespace bigha::service
