#pragma once
// Vehicle profiles: the user's vehicle (model, footprint, the model's parameters) read from a YAML
// file, so that plan() plans for that vehicle rather than the built-in defaults. The keys carry their
// units (wheelbase_m, steering_deg, max_speed_mps, ...); every key is optional and defaults to the
// model's parameter struct (models/vehicle_params.hpp); an unknown key is an error. docs/VEHICLES.md
// lists every key with its unit and default.
//
//   model: kinematic_car           # kinematic_car (default) | kinodynamic_car | hovercraft
//   footprint: {length_m: 4.8, width_m: 1.9}   # or {polygon_m: [[-1, -0.9], [3.6, -0.9], [4.1, 0], ...]}
//   wheelbase_m: 4.0
//   steering_deg: [-25, -10, 0, 10, 25]
//
// Errors are std::invalid_argument with a message naming the source (file), the line where yaml-cpp
// gives one, and the key.
#include <optional>
#include <string>
#include <string_view>

#include "bigha/core/collision.hpp"
#include "bigha/core/models/vehicle_params.hpp"
#include "bigha/core/planner.hpp"

namespace bigha {

struct VehicleProfile {
  std::string name;                    // `name`; default: the file's name without its extension
  std::string model = "kinematic_car"; // `model`; the alternative held by params
  Footprint footprint;                 // `footprint: {length_m, width_m}` or `{polygon_m: [[u, v], ...]}`, metres
  VehicleParams params;                // the model's parameters
};

// The model the parameters are for: "kinematic_car", "kinodynamic_car" or "hovercraft".
std::string_view vehicle_model(const VehicleParams& params);
// A model's default parameters by name; nullopt for a model without any (point2d) or an unknown name.
std::optional<VehicleParams> default_vehicle_params(std::string_view model);

// The vehicle's smallest turning radius, metres: wheelbase / tan(largest |steering|) for the cars
// (infinity for a control set that only drives straight), 0 for the hovercraft (it turns on the spot).
double min_turning_radius_m(const VehicleParams& params);
// The largest speed the vehicle may reach, m/s: the kinematic car's largest |speed| of its control
// set, the others' max_speed_mps.
double top_speed_mps(const VehicleParams& params);

// A refused parameter: the profile key (e.g. "steering_deg", "footprint.length_m") and why, with units.
struct VehicleParamError {
  std::string field;
  std::string message;
};
// Checks what the models' constructors check and what makes a vehicle unable to drive: finite,
// positive lengths and times; non-empty control sets without repeats; |steering| below 89 degrees (at
// 90 the curvature tan(steer) / wheelbase is infinite); a top speed that one edge of the control set
// from standstill stays within (else the vehicle could never start moving). nullopt when fine.
std::optional<VehicleParamError> check_vehicle_params(const VehicleParams& params);
// The same for a whole profile: its footprint (footprint_problem, collision.hpp; the field named
// footprint.length_m, footprint.polygon_m[2], ...), then its parameters.
std::optional<VehicleParamError> check_vehicle_profile(const VehicleProfile& profile);

// Parses and checks a profile given as YAML text; `source` names it in error messages and is the
// default name.
VehicleProfile parse_vehicle_profile(std::string_view yaml, const std::string& source);
// Reads, parses and checks a profile file (at most 1 MiB).
VehicleProfile load_vehicle_profile(const std::string& path);

// Throws std::invalid_argument when a profile of `profile_model` meets a plan of another model
// (e.g. --vehicle car.yaml --model hovercraft).
void check_profile_model(const VehicleProfile& profile, std::string_view plan_model);

// Plans for this vehicle: sets the problem's model, footprint and vehicle parameters.
void apply_vehicle_profile(const VehicleProfile& profile, PlanProblem& problem);

}  // namespace bigha
