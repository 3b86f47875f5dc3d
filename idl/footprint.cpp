#include "bigha/wire/footprint.hpp"

namespace bigha::wire {

static_assert(BIGHA_MAX_FOOTPRINT_VERTICES == kMaxFootprintVertices, "bigha.idl and collision.hpp bound polygons alike");

VehicleFootprint to_wire(const Footprint& f) {
  VehicleFootprint w;
  if (f.is_polygon()) {  // the vertices alone: length_m and width_m stay 0 (bigha.idl)
    for (const auto& [u, v] : f.polygon_m) {
      FootprintVertex vertex;
      vertex.x_m(u);
      vertex.y_m(v);
      w.polygon().push_back(vertex);
    }
    return w;
  }
  w.length_m(f.length_m);
  w.width_m(f.width_m);
  return w;
}

std::optional<Footprint> from_wire(const VehicleFootprint& w) {
  if (w.length_m() == 0 && w.width_m() == 0 && w.polygon().empty()) return std::nullopt;
  Footprint f;
  f.length_m = w.length_m();
  f.width_m = w.width_m();
  for (const FootprintVertex& vertex : w.polygon()) f.polygon_m.push_back({vertex.x_m(), vertex.y_m()});
  // A valid polygon gets its counter-clockwise order and bounding-box extents; an invalid one stays
  // as sent, for validate_problem to refuse naming the field.
  if (f.is_polygon()) (void)normalize_footprint(f);
  return f;
}

}  // namespace bigha::wire
