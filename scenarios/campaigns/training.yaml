# Labelled training data: every fault type on the 12 channels the seed paper monitors, random
# onsets, residuals included. Run with --export-training DIR2 to get DIR2/training.h5.
#   helisim campaign scenarios/campaigns/training.yaml --out out/train-campaign --jobs 2 --export-training out/train
format_version: 1
name: training
scenario: ../examples/fdi.yaml
seed: 99
duration: 30
parameters:
  wind.w20: {dist: uniform, min: 0, max: 15.433}
  faults[0].start: {dist: uniform, min: 5, max: 25}
  faults[0].duration: {dist: uniform, min: 1, max: 5}
faults:
  channels: [gyro_x, gyro_y, gyro_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gps_x, gps_y, gps_z]
  start: 10
  duration: 3
  types:
    - {type: stuck}
    - {type: stuck, value: 0, label: stuck_zero}
    - {type: drift, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.5, 0.25, 0.1]}
    - {type: multiplicative, magnitudes: [0.5, 0.1]}
    - {type: noise, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.2]}
  runs_per_cell: 3
fault_free_runs: 30
calibration: {runs: 10}
outputs: {residuals: true, plots: false}
