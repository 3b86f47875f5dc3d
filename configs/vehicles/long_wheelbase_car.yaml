# A different car: twice the default wheelbase, so twice the turning radius (5.2 / tan(25 deg) =
# 11.15 m against the default's 5.58 m), a longer body, slower and penalised in reverse. Keys not given
# keep their defaults (docs/VEHICLES.md).
name: long_wheelbase_car
model: kinematic_car
footprint:
  length_m: 6.5
  width_m: 2.2
wheelbase_m: 5.2
speeds_mps: [-2, 4]                    # slower in reverse
reverse_penalty: 2.0                   # reversing costs twice its length
