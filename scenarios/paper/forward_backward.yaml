# The seed paper's forward-backward identification flight (its Fig. 3): at 20 m, fly 120 m forward
# at 8 m/s and back (nose held: the return is backward flight), twice, in moderate turbulence, with
# a 3211 on each channel in the cruise parts of the legs (the reference is steady there). The FDI
# bank in the loop is the hover one (scenarios/banks/okid.yaml); the envelope is the paper's
# (10 m/s, 2 m/s, pitch 20 deg, roll 10 deg). The flight itself stays inside the envelope.
#   helisim run scenarios/paper/forward_backward.yaml --out out/fb      (mission.png: path, speed, altitude)
format_version: 1
name: paper-forward-backward
duration: 100
vehicle: ../vehicles/xcell60.yaml
initial: {altitude: 20, heading_deg: 0}
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
mission:
  start: 5
  items:
    - {type: forward_backward, distance: 120, speed: 8, hold: 3, repeat: 2}
manoeuvres:              # legs: forward 5-25 s (cruise 10-20), back 28-48 s (cruise 33-43), again +46 s
  - {type: "3211", channel: col, start: 11, amplitude: 0.010, unit_time: 0.4}
  - {type: "3211", channel: lat, start: 16, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 34, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 38, amplitude: 0.030, unit_time: 0.4}
  - {type: "3211", channel: col, start: 57, amplitude: -0.010, unit_time: 0.4}
  - {type: "3211", channel: lat, start: 62, amplitude: -0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 80, amplitude: -0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 84, amplitude: -0.030, unit_time: 0.4}
navigation: {source: truth}
fdi:
  bank: ../banks/okid.yaml
  structure: dedicated
  thresholds: ../banks/okid.thresholds.yaml
  collapse_window: 1.0
  envelope: {max_horizontal_speed: 10, max_vertical_speed: 2, max_pitch_deg: 20, max_roll_deg: 10}
  warmup: 1.0
  clear: 1.0
