# A waypoint mission: a square of four 60 m legs at 10 m/s at 20 m, the nose along each leg (the
# heading changes in hover at the corners), in moderate Dryden turbulence and a 3 m/s westerly, on
# the navigation filter. The reference (sim/reference.h) is jerk-limited; the controller is the LQR
# gain-scheduled over the reference's velocity (docs/model.md "Flying the envelope").
#   helisim run scenarios/examples/square.yaml --out out/square     (mission.png: plan view, speed, altitude)
format_version: 1
name: square
duration: 70
vehicle: ../vehicles/xcell60.yaml
initial: {north: 0, east: 0, altitude: 20, heading_deg: 0}
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
reference: {max_acceleration: 3, max_jerk: 4}   # m/s^2 (17 deg of tilt), m/s^3
mission:
  start: 3
  items:
    - {type: waypoint, north: 60, east: 0, altitude: 20, speed: 10, hold: 2}
    - {type: waypoint, north: 60, east: 60, altitude: 20, speed: 10, hold: 2}
    - {type: waypoint, north: 0, east: 60, altitude: 20, speed: 10, hold: 2}
    - {type: waypoint, north: 0, east: 0, altitude: 20, speed: 10, hold: 2}
