#pragma once
// The vehicle profiles a daemon holds (its configuration's `vehicles`, config.proto), by the name
// requests use (PlanRequest.vehicle). Loaded once at start; read-only afterwards, so every thread may
// look them up without a lock.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "bigha/core/vehicle_profile.hpp"
#include "bigha/wire/bigha.h"
#include "config.pb.h"

namespace bigha::service {

// The profiles shipped in configs/vehicles/, compiled in: (file name without .yaml, YAML text),
// sorted by name.
std::span<const std::pair<std::string_view, std::string_view>> builtin_vehicle_texts();

class VehicleProfiles {
 public:
  VehicleProfiles() = default;
  // Loads and checks every profile of config.vehicles (paths expand as built-in maps' do, relative
  // to `base_dir`). Throws ConfigError "<source>: field 'vehicles[i]...': <why>", with the profile's
  // own message (its file, line and key) for a bad profile.
  VehicleProfiles(const DaemonConfig& config, const std::string& base_dir, const std::string& source);

  const VehicleProfile* find(std::string_view name) const;
  const std::map<std::string, VehicleProfile, std::less<>>& all() const { return by_name_; }
  std::string names() const;  // "a, b, c" or "none"

 private:
  std::map<std::string, VehicleProfile, std::less<>> by_name_;
};

// A profile as the daemon's status lists it.
wire::VehicleInfo to_wire_vehicle_info(const std::string& name, const VehicleProfile& profile);

}  // namespace bigha::service
