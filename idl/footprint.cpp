#include "bigha/wire/footprint.hpp"

namespace bigha::wire {

VehicleFootprint to_wire(const Footprint& f) {
  VehicleFootprint w;
  w.length_m(f.length_m);
  w.width_m(f.width_m);
  return w;
}

std::optional<Footprint> from_wire(const VehicleFootprint& w) {
  if (w.length_m() == 0 && w.width_m() == 0 && w.polygon().empty()) return std::nullopt;
  Footprint f;
  f.length_m = w.length_m();
  f.width_m = w.width_m();
  return f;
}

}  // namespace bigha::wire
