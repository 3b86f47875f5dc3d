#pragma once
// The wire's VehicleFootprint and the core's Footprint, both ways: the one conversion the client (a
// request) and the daemon (a request, its status's vehicles) share. Values are copied, never checked
// here: validate_problem checks them, with the same messages offline and on the wire.
#include <optional>

#include "bigha/core/collision.hpp"
#include "bigha/wire/bigha.h"

namespace bigha::wire {

// A polygon travels as its vertices alone (length_m and width_m 0), a rectangle as its two sides.
VehicleFootprint to_wire(const Footprint& footprint);
// nullopt for the all-zero footprint (bigha.idl: the vehicle profile's, else the model's default). A
// valid polygon comes back normalised (normalize_footprint: counter-clockwise, its bounding box's
// extents in length_m and width_m).
std::optional<Footprint> from_wire(const VehicleFootprint& footprint);

}  // namespace bigha::wire
