# table3_output_50 with the kinematic parity residuals (fdi/kinematic.h) beside the OKID bank, both methods on the same runs:
#   helisim campaign scenarios/paper/table3_output_50_kinematic.yaml --out out/paper/table3_output_50_kinematic --jobs 2
# The seed paper's Table 3 on the simulated helicopter: sensor output at 50% of the nominal output,
# on each of the 12 channels the paper monitors (GPS, accelerometer, magnetometer, gyro; x, y, z),
# the fault starting during a 3211 manoeuvre, OKID bank, thresholds calibrated on fault-free runs
# with other seeds (the paper set them "to not get false positives": here 0.1 false alarm per hour).
# tables.md "Table 1" has the paper's shape (mean detection time, undetected faults, false alarms).
# Needs scenarios/banks/okid.yaml (scripts/make_banks.sh).
format_version: 1
name: paper-table3-kinematic
scenario: ../examples/fdi.yaml
seed: 103
duration: 40
parameters:
  wind.w20: {dist: uniform, min: 5, max: 15.433}
  faults[0].start: {dist: uniform, min: 20.5, max: 23}     # during the collective 3211 at 20 s
faults:
  channels: [gps_x, gps_y, gps_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gyro_x, gyro_y, gyro_z]
  start: 21
  duration: 15
  types:
    - {type: multiplicative, magnitudes: [0.5]}
  runs_per_cell: 10
fault_free_runs: 20
calibration: {runs: 20, false_alarms_per_hour: 0.1, margin: 1.2}
methods:
  - {name: OKID, bank: ../banks/okid.yaml}
  - name: OKID+kinematic
    bank: ../banks/okid.yaml
    set:
      fdi.kinematic: {channels: [gps_x, gps_y, gps_z, acc_z, mag_x, mag_y, mag_z, gyro_z], latency: 0.1, declination: -0.0122, window: {mag: 2}}
