# A car drawn from its rear axle, with a tapered nose: a convex polygon footprint (u metres along the
# heading, v metres to the left, the state's origin on the rear axle). 4.4 m long (1.0 m behind the
# axle, 3.4 m ahead), 1.7 m wide, the nose narrowing to 0.8 m over its last 0.7 m, so it clears
# corners that its bounding rectangle would touch. Keys not given keep their defaults
# (docs/VEHICLES.md).
name: tapered_nose_car
model: kinematic_car
footprint:
  polygon_m:                           # counter-clockwise (clockwise is accepted too)
    - [-1.0, -0.85]                    # rear right
    - [2.7, -0.85]
    - [3.4, -0.4]                      # nose, right
    - [3.4, 0.4]                       # nose, left
    - [2.7, 0.85]
    - [-1.0, 0.85]                     # rear left
wheelbase_m: 2.7
