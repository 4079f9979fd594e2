# A small campaign to try the machinery in about a minute on two cores: the FDI demonstration
# scenario shortened to 30 s, wind and mass varied, stuck and drift faults on the three gyros
# during the collective 3211 (20 s), thresholds calibrated on fault-free runs of their own.
#   helisim campaign scenarios/campaigns/quick.yaml --out out/quick --jobs 2
# Needs scenarios/banks/okid.yaml (scripts/make_banks.sh).
format_version: 1
name: quick
scenario: ../examples/fdi.yaml
seed: 2024
duration: 30
parameters:
  wind.w20: {dist: uniform, min: 5, max: 15.433}          # m/s, Dryden turbulence intensity
  wind.mean_speed: {dist: normal, mean: 3, stddev: 1, min: 0, max: 6}
  vehicle.mass: {dist: normal, mean: 8.2, stddev: 0.15, min: 7.8, max: 8.6}
  faults[0].start: {dist: uniform, min: 20.5, max: 23}     # during the collective 3211
faults:
  channels: [gyro_x, gyro_y, gyro_z]
  start: 21
  types:
    - {type: stuck}
    - {type: drift, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.5, 0.1]}
  runs_per_cell: 5
fault_free_runs: 10
calibration: {runs: 10, false_alarms_per_hour: 1, margin: 1.2}
outputs: {plots: true}
