// The daemon's vehicle profiles (service/vehicle_profiles.hpp, issue 27): every profile shipped in
// configs/vehicles/ is compiled in and loads; a configuration's bad profile stops the daemon with the
// field and the profile's own message; the status lists each profile with what a client needs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "config_loader.hpp"
#include "vehicle_profiles.hpp"

namespace bigha::service {
namespace {

using ::testing::HasSubstr;

std::string error_of(const DaemonConfig& config, const std::string& base_dir = "") {
  try {
    VehicleProfiles v(config, base_dir, "test.pbtxt");
    return "loaded " + v.names();
  } catch (const ConfigError& e) {
    return e.what();
  }
}

DaemonConfig with_vehicles(const std::string& vehicles) {
  std::string text(default_config_text());
  // The embedded configuration without its vehicles, then these.
  DaemonConfig c = parse_config(text, "<embedded>");
  c.clear_vehicles();
  DaemonConfig extra;
  EXPECT_NO_THROW(extra = parse_config("name: \"x\" pool: \"p\" slots: 1 limits { max_map_cells: 1000000 max_maps: 1 "
                                       "max_path_states: 10 max_expansions: 10 max_deadline_ms: 10 max_id_length: 64 } "
                                       "status_period_s: 1 " + vehicles,
                                       "test.pbtxt"));
  *c.mutable_vehicles() = extra.vehicles();
  return c;
}

TEST(VehicleProfiles, EveryShippedProfileIsBuiltInAndTheDefaultConfigurationHoldsThem) {
  ASSERT_GE(builtin_vehicle_texts().size(), 5u);
  for (const auto& [name, text] : builtin_vehicle_texts()) {
    const VehicleProfile p = parse_vehicle_profile(text, std::string(name));
    EXPECT_EQ(p.name, name) << "a shipped profile's name is its file's";
  }
  const VehicleProfiles v(parse_config(default_config_text(), "<embedded>"), "", "<embedded>");
  for (const char* name : {"kinematic_car", "kinodynamic_car", "hovercraft", "long_wheelbase_car", "tapered_nose_car"}) {
    EXPECT_NE(v.find(name), nullptr) << name;
  }
  // A polygon profile is listed with its outline.
  const wire::VehicleInfo tapered = to_wire_vehicle_info("tapered_nose_car", *v.find("tapered_nose_car"));
  EXPECT_EQ(tapered.footprint().polygon().size(), 6u);
  EXPECT_EQ(tapered.footprint().length_m(), 0.0);  // a polygon travels as its vertices alone
  EXPECT_EQ(v.find("submarine"), nullptr);
}

TEST(VehicleProfiles, StatusListsTurningRadiusAndTopSpeedFromTheParameters) {
  const VehicleProfiles v(parse_config(default_config_text(), "<embedded>"), "", "<embedded>");
  const wire::VehicleInfo car = to_wire_vehicle_info("kinematic_car", *v.find("kinematic_car"));
  EXPECT_EQ(car.model(), "kinematic_car");
  EXPECT_NEAR(car.min_turning_radius_m(), 2.6 / std::tan(25.0 * M_PI / 180.0), 1e-9);  // 5.58 m
  EXPECT_EQ(car.max_speed_mps(), 5.0);
  EXPECT_EQ(car.footprint().length_m(), 2.6);
  const wire::VehicleInfo long_car = to_wire_vehicle_info("long_wheelbase_car", *v.find("long_wheelbase_car"));
  EXPECT_NEAR(long_car.min_turning_radius_m(), 2 * car.min_turning_radius_m(), 1e-9);
  EXPECT_EQ(long_car.max_speed_mps(), 4.0);
  EXPECT_EQ(long_car.footprint().length_m(), 6.5);
  const wire::VehicleInfo hover = to_wire_vehicle_info("hovercraft", *v.find("hovercraft"));
  EXPECT_EQ(hover.min_turning_radius_m(), 0.0);
  EXPECT_EQ(hover.max_speed_mps(), 5.0);
  EXPECT_EQ(to_wire_vehicle_info("kinodynamic_car", *v.find("kinodynamic_car")).max_speed_mps(), 10.0);
}

TEST(VehicleProfiles, ABadProfileIsRefusedNamingTheFieldAndTheProfilesKey) {
  EXPECT_THAT(error_of(with_vehicles("vehicles { builtin: \"submarine\" }")),
              HasSubstr("test.pbtxt: field 'vehicles[0].builtin': no shipped profile 'submarine' (shipped: hovercraft"));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bigha_vp_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "model: kinematic_car\nwheelbase_m: 2.6\nsteering_deg: [-95, 0, 95]\n";
  std::ofstream(dir / "typo.yaml") << "model: kinematic_car\nwheelbase: 2.6\n";
  std::ofstream(dir / "van.yaml") << "name: van\nmodel: kinematic_car\nfootprint: {length_m: 5, width_m: 2}\n";
  EXPECT_THAT(error_of(with_vehicles("vehicles { path: \"bad.yaml\" }"), dir.string()),
              HasSubstr("field 'vehicles[0].path': "));
  EXPECT_THAT(error_of(with_vehicles("vehicles { path: \"bad.yaml\" }"), dir.string()), HasSubstr("steering_deg"));
  EXPECT_THAT(error_of(with_vehicles("vehicles { builtin: \"kinematic_car\" } vehicles { path: \"typo.yaml\" }"), dir.string()),
              HasSubstr("field 'vehicles[1].path': "));
  EXPECT_THAT(error_of(with_vehicles("vehicles { path: \"typo.yaml\" }"), dir.string()), HasSubstr("wheelbase: unknown key"));
  EXPECT_THAT(error_of(with_vehicles("vehicles { path: \"missing.yaml\" }"), dir.string()), HasSubstr("missing.yaml"));
  EXPECT_THAT(error_of(with_vehicles("vehicles { path: \"van.yaml\" } vehicles { name: \"van\" builtin: \"kinematic_car\" }"),
                       dir.string()),
              HasSubstr("field 'vehicles[1].name': 'van' names two profiles"));
  // A name of its own, and the file's otherwise.
  EXPECT_EQ(error_of(with_vehicles("vehicles { path: \"van.yaml\" } vehicles { name: \"car\" builtin: \"kinematic_car\" }"),
                     dir.string()),
            "loaded car, van");
  std::filesystem::remove_all(dir);
}

TEST(VehicleProfiles, TheConfigurationBoundsTheirNumberAndNeedsASource) {
  std::string many;
  for (int i = 0; i < 33; ++i) many += "vehicles { name: \"v" + std::to_string(i) + "\" builtin: \"kinematic_car\" } ";
  std::string text(default_config_text());
  EXPECT_THROW(
      {
        try {
          parse_config(text + many, "test.pbtxt");
        } catch (const ConfigError& e) {
          EXPECT_THAT(e.what(), HasSubstr("field 'vehicles': holds 38 profiles, more than the 32"));
          throw;
        }
      },
      ConfigError);
  EXPECT_THROW(
      {
        try {
          parse_config(text + "vehicles { name: \"empty\" }", "test.pbtxt");
        } catch (const ConfigError& e) {
          EXPECT_THAT(e.what(), HasSubstr("field 'vehicles[5]': needs a path or builtin"));
          throw;
        }
      },
      ConfigError);
}

}  // namespace
}  // namespace bigha::service
