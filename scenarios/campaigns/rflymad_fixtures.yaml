# A log campaign on the RflyMAD fixtures in tests/data (every clone has them): the fleet's way on a
# small scale. TestCases 1 and 2 identify the bank (hover, 10-14.5 s each) and calibrate the
# thresholds (14.5-18.8 s each, before the motor-fault label); TestCase 3, which neither touched, is
# the test flight: stuck and factor-0.5 faults injected into its hover, and its own motor-fault label
# scored as an event.
#   helisim campaign scenarios/campaigns/rflymad_fixtures.yaml --out out/rflymad_fixtures --jobs 2
# 8.6 s of calibration data cannot establish 1 alarm per hour (that needs 3 fault-free hours for
# zero alarms, Poisson 95 %): the thresholds are extrapolated (the calibration report says so). The
# whole study on TestCases 1-7 is scenarios/campaigns/rflymad.yaml.
format_version: 1
name: rflymad_fixtures
seed: 17
logs:
  maps: ../maps
  files:
    tc1: {path: ../../tests/data/rflymad-hil/TestCase_1_cut.ulg}   # t_log 9-21.5 s
    tc2: {path: ../../tests/data/rflymad-hil/TestCase_2_cut.ulg}   # t_log 9.5-19.3 s
    tc3: {path: ../../tests/data/rflymad-hil/TestCase_3_cut.ulg}   # t_log 9.5-19.3 s
  identification:
    - {log: tc1, from: 10, to: 14.5}
    - {log: tc2, from: 10, to: 14.5}
  calibration:
    - {log: tc1, from: 14.5, to: 18.8}
    - {log: tc2, from: 14.5, to: 18.8}
  test:
    - {log: tc3, from: 10, to: 14.5}
    - {log: tc3, from: 14.5, to: 18.8}
  events:
    - {log: tc3, from: 15, to: 19.25, label: fault_motor1}   # motor 1 at health 0.2 from t_log 19.141 s
  warmup: 1.0
  onset_margin: 1.0
identify:
  inputs: [u_motor1, u_motor2, u_motor3, u_motor4]
  outputs: [gyro_x, gyro_y, gyro_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z]
monitor: ../banks/monitor.yaml
faults:
  channels: [gyro_x, acc_y, mag_z]
  types:
    - {type: stuck}
    - {type: multiplicative, magnitudes: [0.5]}
  runs_per_cell: 4
calibration: {false_alarms_per_hour: 1, margin: 1.2}
outputs: {plots: true}
