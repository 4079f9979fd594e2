# helisim default scenario: hover at 20 m in moderate Dryden turbulence and fly a 3211 on each of the
# four channels in turn, twice, for OKID identification (the seed paper flew one 3211 per channel,
# the other channels held nearly constant). Copy it and edit; `helisim check FILE` validates it.
format_version: 1
name: default
seed: 1
duration: 200            # s of flight
control_rate: 100        # Hz
vehicle: vehicles/xcell60.yaml
initial:
  north: 0               # m
  east: 0                # m
  altitude: 20           # m above the ground
  heading_deg: 0
integrator:
  method: dopri5         # see docs/model.md "Integrator choice" for the measurement behind this
  rtol: 1.0e-4          # Dormand-Prince 5(4): one step per tick, see docs/model.md
  atol: 1.0e-6
wind:
  mean_speed: 3.0        # m/s
  mean_direction: 4.71238898  # rad, blowing FROM the west
  turbulence_enabled: 1
  w20: 15.433            # m/s = 30 kt: MIL-F-8785C "moderate"
manoeuvres:              # added to the controller's output; amplitudes in rad at the rotor
  - {type: "3211", channel: col, start: 20,  amplitude: 0.010, unit_time: 0.5}
  - {type: "3211", channel: lat, start: 40,  amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 60,  amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 80,  amplitude: 0.030, unit_time: 0.4}
  - {type: "3211", channel: col, start: 100, amplitude: -0.010, unit_time: 0.5}
  - {type: "3211", channel: lat, start: 120, amplitude: -0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 140, amplitude: -0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 160, amplitude: -0.030, unit_time: 0.4}
safety:
  max_tilt_deg: 60
  max_rate: 6            # rad/s
  max_speed: 40          # m/s
