# The RflyMAD hardware-in-the-loop study as a log campaign, the fleet's way: earlier flights train
# and calibrate, new flights validate. TestCases 1-4 identify the bank (their hovers, t_log
# 10-14.5 s) and calibrate the thresholds (14.5-18.83 s, up to 0.1 s before the motor-fault label);
# TestCases 5-7 are held out: nothing is tuned on them. Into their hovers (10-18.83 s) the matrix
# injects stuck, drift and factor-0.5 faults on all nine sensor channels, onsets drawn inside each
# window; their fault-free hovers give the false alarms; their motor-fault labels (rfly_ctrl_lxl
# id 0 -> 123450) are scored as events up to the impact.
#   helisim campaign scenarios/campaigns/rflymad.yaml --out out/rflymad --jobs 2
# Reads the whole logs from ../shared/data beside the repository (the fixtures in tests/data have
# TestCases 1-3 only, cut: scenarios/campaigns/rflymad_fixtures.yaml runs on every clone).
# 17 s of calibration data cannot establish 1 false alarm per hour: showing that rate with no alarm
# takes 3.0 fault-free hours (Poisson, 95 %); the thresholds are extrapolated from the largest peaks.
format_version: 1
name: rflymad
seed: 2026
logs:
  maps: ../maps
  files:
    tc1: {path: ../../../shared/data/rflymad-hil/TestCase_1_2000000000.ulg}
    tc2: {path: ../../../shared/data/rflymad-hil/TestCase_2_2000000001.ulg}
    tc3: {path: ../../../shared/data/rflymad-hil/TestCase_3_2000000002.ulg}
    tc4: {path: ../../../shared/data/rflymad-hil/TestCase_4_2000000003.ulg}
    tc5: {path: ../../../shared/data/rflymad-hil/TestCase_5_2000000004.ulg}
    tc6: {path: ../../../shared/data/rflymad-hil/TestCase_6_2000000005.ulg}
    tc7: {path: ../../../shared/data/rflymad-hil/TestCase_7_2000000006.ulg}
  identification:
    - {log: tc1, from: 10, to: 14.5}
    - {log: tc2, from: 10, to: 14.5}
    - {log: tc3, from: 10, to: 14.5}
    - {log: tc4, from: 10, to: 14.5}
  calibration:
    - {log: tc1, from: 14.5, to: 18.83}
    - {log: tc2, from: 14.5, to: 18.83}
    - {log: tc3, from: 14.5, to: 18.83}
    - {log: tc4, from: 14.5, to: 18.83}
  test:                                  # held out: validate, never tune, on these
    - {log: tc5, from: 10, to: 18.83}
    - {log: tc6, from: 10, to: 18.83}
    - {log: tc7, from: 10, to: 18.83}
  events:                                # the labelled motor fault, to the impact (about 21 s)
    - {log: tc5, from: 15, to: 20.9, label: fault_motor1}
    - {log: tc6, from: 15, to: 20.9, label: fault_motor1}
    - {log: tc7, from: 15, to: 20.7, label: fault_motor1}
  warmup: 1.0
  onset_margin: 1.0
  event_pre: 0.2
identify:
  inputs: [u_motor1, u_motor2, u_motor3, u_motor4]
  outputs: [gyro_x, gyro_y, gyro_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z]
monitor: ../banks/monitor.yaml
faults:
  channels: [gyro_x, gyro_y, gyro_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z]
  types:
    - {type: stuck}
    - {type: drift, fraction: true, magnitudes: [0.5]}    # of the identification data's max |c - offset|
    - {type: multiplicative, magnitudes: [0.5]}
  runs_per_cell: 6                       # 2 per held-out flight
calibration: {false_alarms_per_hour: 1, margin: 1.2}
outputs: {plots: true}
