#include "vehicle_profiles.hpp"

#include <algorithm>

#include "bigha/wire/footprint.hpp"
#include "builtin_maps.hpp"
#include "config_loader.hpp"

namespace bigha::service {

namespace {

std::string_view builtin_text(std::string_view name) {
  for (const auto& [n, text] : builtin_vehicle_texts()) {
    if (n == name) return text;
  }
  return {};
}

std::string builtin_names() {
  std::string out;
  for (const auto& entry : builtin_vehicle_texts()) {
    if (!out.empty()) out += ", ";
    out += entry.first;
  }
  return out;
}

}  // namespace

VehicleProfiles::VehicleProfiles(const DaemonConfig& config, const std::string& base_dir, const std::string& source) {
  for (int i = 0; i < config.vehicles_size(); ++i) {
    const VehicleProfileSource& v = config.vehicles(i);
    std::string field = "vehicles[";
    field += std::to_string(i);
    field += "]";
    auto fail = [&](const std::string& where, const std::string& why) {
      throw ConfigError(source + ": field '" + field + where + "': " + why);
    };
    VehicleProfile profile;
    try {
      if (v.source_case() == VehicleProfileSource::kPath) {
        profile = load_vehicle_profile(expand_config_path(v.path(), base_dir));
      } else if (v.source_case() == VehicleProfileSource::kBuiltin) {
        const std::string_view text = builtin_text(v.builtin());
        if (text.empty()) fail(".builtin", "no shipped profile '" + v.builtin() + "' (shipped: " + builtin_names() + ")");
        profile = parse_vehicle_profile(text, "configs/vehicles/" + v.builtin() + ".yaml (built in)");
      } else {
        fail("", "needs a path or builtin");
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      fail(v.source_case() == VehicleProfileSource::kPath ? ".path" : ".builtin", e.what());
    }
    const std::string name = v.name().empty() ? profile.name : v.name();
    const uint32_t max_id = std::min<uint32_t>(config.limits().max_id_length(), BIGHA_MAX_ID_LENGTH);
    if (name.empty() || name.size() > max_id) {
      fail(".name", "'" + name + "' must have 1.." + std::to_string(max_id) + " characters (limits.max_id_length)");
    }
    if (profile.model.size() > BIGHA_MAX_MODEL_LENGTH) fail(".model", "longer than the wire's model names");
    if (!by_name_.emplace(name, std::move(profile)).second) fail(".name", "'" + name + "' names two profiles");
  }
}

const VehicleProfile* VehicleProfiles::find(std::string_view name) const {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : &it->second;
}

std::string VehicleProfiles::names() const {
  std::string out;
  for (const auto& entry : by_name_) {
    if (!out.empty()) out += ", ";
    out += entry.first;
  }
  return out.empty() ? "none" : out;
}

wire::VehicleInfo to_wire_vehicle_info(const std::string& name, const VehicleProfile& profile) {
  wire::VehicleInfo w;
  w.name(name);
  w.model(profile.model);
  w.footprint(wire::to_wire(profile.footprint));
  w.min_turning_radius_m(min_turning_radius_m(profile.params));
  w.max_speed_mps(top_speed_mps(profile.params));
  return w;
}

}  // namespace bigha::service
