# The paper's kinematic car (bigha's default vehicle for --model kinematic_car): every key written out
# with its default. Keys and units: docs/VEHICLES.md.
name: kinematic_car
model: kinematic_car
footprint:
  length_m: 2.6   # along the heading
  width_m: 1.6    # across the heading
wheelbase_m: 2.6                       # minimum turning radius = wheelbase_m / tan(25 deg) = 5.58 m
steering_deg: [-25, -10, 0, 10, 25]    # + turns left
speeds_mps: [-5, 5]                    # signed: < 0 drives in reverse
dt_s: 0.05                             # integration step
steps_per_edge: 10                     # an edge lasts dt_s * steps_per_edge = 0.5 s (2.5 m at 5 m/s)
reverse_penalty: 1.0                   # cost factor of reverse edges, >= 1
