# Every distribution kind over values of the scenario, its vehicle file and its sensor file, and no
# faults: how the fault-free false-alarm rate of the calibrated bank moves with the conditions.
#   helisim campaign scenarios/campaigns/sensitivity.yaml --out out/sensitivity --jobs 2
format_version: 1
name: sensitivity
scenario: ../examples/fdi.yaml
seed: 11
duration: 30
parameters:
  wind.w20: {dist: list, values: [5, 10, 15.433, 20]}        # run s takes values[s mod 4]
  vehicle.mass: {dist: normal, mean: 8.2, stddev: 0.2, min: 7.6, max: 8.8}
  sensors.gyro.noise_density: {dist: log_uniform, min: 1.0e-4, max: 1.0e-3}
  initial.heading_deg: {dist: uniform, min: -180, max: 180}
  fdi.detector.type: {dist: choice, values: [threshold], weights: [1]}
fault_free_runs: 40
calibration: {runs: 20, false_alarms_per_hour: 1}
