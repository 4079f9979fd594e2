# The seed paper's FDI system in the loop: the bank of OKID observers (one per sensor channel, each
# driven by the four controls and its own sensor) runs at every control tick; each channel's weighted
# squared residual is compared with its calibrated threshold. A stuck yaw gyro during the pedal 3211,
# a 50% drift on the lateral accelerometer and a magnetometer at half its output follow one another;
# the helicopter flies on the true state (navigation: truth) so the faults do not upset it and the
# detection times are those of the monitor alone. Outputs gain res_<ch>, alarm_<ch>, fdi_<ch>.png, and
# summary.json gains faults and false_alarms.
format_version: 1
name: fdi-demo
duration: 120
vehicle: ../vehicles/xcell60.yaml
initial: {altitude: 20}
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
manoeuvres:
  - {type: "3211", channel: col, start: 20, amplitude: 0.010, unit_time: 0.5}
  - {type: "3211", channel: lat, start: 40, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 60, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: ped, start: 80, amplitude: 0.030, unit_time: 0.4}
navigation: {source: truth}
faults:
  - {channel: acc_y, type: drift, start: 42, duration: 8, offset: 0.5, fraction: true, reference_from: ../banks/okid.yaml}
  - {channel: mag_x, type: multiplicative, start: 62, duration: 8, factor: 0.5}
  - {channel: gyro_z, type: stuck, start: 81, duration: 8}
fdi:
  bank: ../banks/okid.yaml                 # helisim identify --per-output (scripts/make_banks.sh)
  structure: dedicated                     # dedicated | global | generalized
  thresholds: ../banks/okid.thresholds.yaml   # helisim calibrate, 1 false alarm per hour
  collapse_window: 1.0                     # s: the frozen-sensor residuals <channel>.flat (see monitor.yaml)
  envelope: {max_horizontal_speed: 10, max_vertical_speed: 2, max_pitch_deg: 20, max_roll_deg: 10}
  warmup: 1.0                              # s: the observers start at zero
  clear: 1.0                               # s below the threshold before an alarm clears
