# table5_methods with the kinematic parity residuals (fdi/kinematic.h) beside each method's bank (the
# same residuals for every method; they need no model):
#   helisim campaign scenarios/paper/table5_methods_kinematic.yaml --out out/paper/table5_kinematic --jobs 2
# The seed paper's Table 5 on the simulated helicopter: a drift of 25% of the maximum sensor value
# on each of the 12 channels, mean detection time for OKID, ARX, a correctly tuned Kalman filter and
# one with every parameter 20% off. Each method is calibrated on its own fault-free runs and flies
# the same seeds (a paired comparison). tables.md's last table is Table 5 ('-' where some faults
# went undetected, as in the paper).
# Needs the four banks of scripts/make_banks.sh in scenarios/banks/.
format_version: 1
name: paper-table5-kinematic
scenario: ../examples/fdi.yaml
seed: 105
duration: 40
parameters:
  wind.w20: {dist: uniform, min: 5, max: 15.433}
  faults[0].start: {dist: uniform, min: 20.5, max: 23}
faults:
  channels: [gps_x, gps_y, gps_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gyro_x, gyro_y, gyro_z]
  start: 21
  duration: 15
  types:
    - {type: drift, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.25]}
  runs_per_cell: 10
fault_free_runs: 20
calibration: {runs: 20, false_alarms_per_hour: 0.1, margin: 1.2}
methods:
  - name: OKID+kinematic
    bank: ../banks/okid.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
  - name: ARX+kinematic
    bank: ../banks/arx.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
  - name: Kalman+kinematic
    bank: ../banks/kalman.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
  - name: Kalman-20%+kinematic
    bank: ../banks/kalman_error20.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
outputs: {table5: true}
