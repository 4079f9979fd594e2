# The seed paper's up-down identification flight: from 20 m, climb 15 m at 1.5 m/s and descend back,
# twice, in moderate turbulence, with a 3211 on each channel while the climb or descent is steady.
# The FDI bank in the loop is the hover one (scenarios/banks/okid.yaml), the paper's envelope.
#   helisim run scenarios/paper/up_down.yaml --out out/ud      (mission.png: path, speed, altitude)
format_version: 1
name: paper-up-down
duration: 70
vehicle: ../vehicles/xcell60.yaml
initial: {altitude: 20, heading_deg: 0}
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
mission:
  start: 5
  items:
    - {type: up_down, height: 15, climb_rate: 1.5, hold: 3, repeat: 2}
manoeuvres:              # up 5-17 s (steady 7-15), down 20-32 s (steady 22-30), again +30 s
  - {type: "3211", channel: col, start: 7.5, amplitude: 0.010, unit_time: 0.4}
  - {type: "3211", channel: lat, start: 11.5, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 22.5, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 26.5, amplitude: 0.030, unit_time: 0.4}
  - {type: "3211", channel: col, start: 37.5, amplitude: -0.010, unit_time: 0.4}
  - {type: "3211", channel: lat, start: 41.5, amplitude: -0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 52.5, amplitude: -0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 56.5, amplitude: -0.030, unit_time: 0.4}
navigation: {source: truth}
fdi:
  bank: ../banks/okid.yaml
  structure: dedicated
  thresholds: ../banks/okid.thresholds.yaml
  collapse_window: 1.0
  envelope: {max_horizontal_speed: 10, max_vertical_speed: 2, max_pitch_deg: 20, max_roll_deg: 10}
  warmup: 1.0
  clear: 1.0
