# The paper's kinodynamic car (speed in the state, terrain limits): every key written out with its
# default. Keys and units: docs/VEHICLES.md.
name: kinodynamic_car
model: kinodynamic_car
footprint:
  length_m: 2.6
  width_m: 1.6
wheelbase_m: 2.6
steering_deg: [-25, -10, 0, 10, 25]
accelerations_mps2: [-5, 0, 5]
max_speed_mps: 10.0                    # |v| stays strictly below
dt_s: 0.05
steps_per_edge: 10
max_roll_deg: 30
max_pitch_deg: 30
max_rollover_index: 0.8                # |lateral / vertical acceleration|
max_vertical_accel_dev_mps2: 3.0       # |vertical acceleration - gravity|
gravity_mps2: 9.81
reversal_penalty_s: 1.0                # added to an edge whose speed changes sign
