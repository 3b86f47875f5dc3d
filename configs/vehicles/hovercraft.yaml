# The paper's hovercraft (slides freely; thrust along the heading and yaw torque): every key written
# out with its default. Keys and units: docs/VEHICLES.md.
name: hovercraft
model: hovercraft
footprint:
  length_m: 2.6
  width_m: 1.6
thrust_mps2: 2.0                       # controls thrust -a, 0, +a
torque_radps2: 1.0                     # and torque -alpha, 0, +alpha
linear_damping_per_s: 0.0
angular_damping_per_s: 0.0
max_speed_mps: 5.0
max_yaw_rate_radps: 1.5
dt_s: 0.05
steps_per_edge: 10
