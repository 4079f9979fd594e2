# The seed paper's Table 2 (drift of 10% of the maximum, 10 runs per channel) with the kinematic
# parity residuals (fdi/kinematic.h) beside the OKID bank, and the false-alarm rate proven rather
# than assumed: thresholds at 0.1 false alarms per hour calibrated on 2700 fault-free runs of 40 s
# (30 h), validated on 2700 more (30 h, seeds disjoint from the calibration's and the faults').
# tables.md says per channel whether the measured rate is at or below 0.1 per hour and the 95 %
# upper bound (Poisson) at or below 0.3 per hour.
#   helisim campaign scenarios/paper/table2_kinematic_30h.yaml --out out/paper/table2_kinematic_30h --jobs 2
format_version: 1
name: paper-table2-kinematic-30h
scenario: ../examples/fdi.yaml
seed: 102
duration: 40
parameters:
  wind.w20: {dist: uniform, min: 5, max: 15.433}
  faults[0].start: {dist: uniform, min: 20.5, max: 23}     # during the collective 3211 at 20 s
faults:
  channels: [gps_x, gps_y, gps_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gyro_x, gyro_y, gyro_z]
  start: 21
  duration: 15
  types:
    - {type: drift, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.1]}
  runs_per_cell: 10
fault_free_runs: 2700
calibration: {runs: 2700, false_alarms_per_hour: 0.1, margin: 1.2}
methods:
  - name: OKID+kinematic
    bank: ../banks/okid.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
outputs: {plots: false, false_alarm_bound: 0.3}
