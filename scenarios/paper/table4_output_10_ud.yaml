# The seed paper's Table 4 (sensor output at 10% of the nominal) flown on the up-down flight at 1.5 m/s
# (scenarios/paper/up_down.yaml) instead of in hover: the 12 channels the paper monitors, the fault
# starting during the collective 3211 at 7.5 s, in the steady 1.5 m/s climb, two banks compared on the same seeds: the hover-only OKID bank
# (banks/okid.yaml, identified on hover data) and the envelope bank (banks/okid_envelope.yaml,
# identified on forward-backward and up-down flights), each with thresholds calibrated on fault-free
# runs of this flight with seeds of their own.
#   helisim campaign scenarios/paper/table4_output_10_ud.yaml --out out/paper/table4_ud --jobs 2
format_version: 1
name: paper-table4-ud
scenario: up_down.yaml
seed: 124
duration: 35
parameters:
  wind.w20: {dist: uniform, min: 5, max: 15.433}
  faults[0].start: {dist: uniform, min: 8, max: 10.3}
faults:
  channels: [gps_x, gps_y, gps_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gyro_x, gyro_y, gyro_z]
  start: 9
  duration: 15
  types:
    - {type: multiplicative, magnitudes: [0.1]}
  runs_per_cell: 10
fault_free_runs: 20
calibration: {runs: 20, false_alarms_per_hour: 0.1, margin: 1.2}
methods:
  - {name: hover bank, bank: ../banks/okid.yaml, set: {fdi.thresholds: ../banks/okid.thresholds.yaml}}
  - {name: envelope bank, bank: ../banks/okid_envelope.yaml, set: {fdi.thresholds: ../banks/okid_envelope.thresholds.yaml}}
