# The seed paper's Table 2 (drift of 10% of the maximum) with the kinematic parity residuals of
# fdi/kinematic.h beside the paper's dedicated observers: GPS position against GPS velocity, the
# magnetometer against the gyros, the accelerometers against the gyros and the GPS velocity. Both
# methods fly the same runs (paired seeds) and are calibrated on their own fault-free runs.
#   helisim campaign scenarios/paper/table2_kinematic.yaml --out out/paper/table2_kinematic --jobs 2
format_version: 1
name: paper-table2-kinematic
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
fault_free_runs: 20
calibration: {runs: 20, false_alarms_per_hour: 0.1, margin: 1.2}
methods:
  - {name: OKID, bank: ../banks/okid.yaml}
  - name: OKID+kinematic
    bank: ../banks/okid.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
