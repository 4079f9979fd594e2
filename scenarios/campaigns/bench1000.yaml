# The performance benchmark: 1000 runs of 30 s of flight with the full loop (sensors with noise and
# faults, the navigation filter, the OKID bank of 12 observers at 100 Hz), plus 20 calibration runs.
#   /usr/bin/time -v helisim campaign scenarios/campaigns/bench1000.yaml --out out/bench --jobs 2 --no-plots
#   mpirun --allow-run-as-root -np 2 helisim campaign scenarios/campaigns/bench1000.yaml --out out/bench-mpi --no-plots
format_version: 1
name: bench1000
scenario: ../examples/fdi.yaml
seed: 1000
duration: 30
parameters:
  navigation.source: filter                                 # the full loop: the EKF in the loop
  wind.w20: {dist: uniform, min: 5, max: 15.433}
  faults[0].start: {dist: uniform, min: 20.5, max: 23}
faults:
  channels: [gps_x, gps_y, gps_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gyro_x, gyro_y, gyro_z]
  start: 21
  types:
    - {type: stuck}
    - {type: drift, fraction: true, reference_from: ../banks/okid.yaml, magnitudes: [0.5]}
  runs_per_cell: 40
fault_free_runs: 40
calibration: {runs: 20, false_alarms_per_hour: 1}
outputs: {plots: false}
