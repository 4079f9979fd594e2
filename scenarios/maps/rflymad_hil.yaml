# RflyMAD hardware-in-the-loop logs (PX4 v1.12 on a Pixhawk FMU-v5, SYS_HITL=1, simulated quadrotor).
# Layout: sensor_combined without magnetometer, vehicle_magnetometer, vehicle_gps_position with int32
# lat/lon, vehicle_air_data, actuator_outputs (PWM) and actuator_controls_0; ground truth in the custom
# topic rfly_ctrl_lxl (id 0 -> 123450 at the motor fault onset).
# Conversions: value = sign * scale * raw + offset. PX4 is already body FRD / world NED.
name: rflymad_hil
description: RflyMAD HIL quadrotor (PX4 v1.12) with the rfly_ctrl_lxl fault label
priority: 40
source: ulog
requires: [rfly_ctrl_lxl]          # auto-selection: only logs carrying the RflyMAD ground truth
rate_group: imu                    # default --rate: mean rate of this group, rounded down (~222 Hz -> 200 Hz)
groups:
  - group: imu                     # no imu_new flag: the grid runs at (about) this rate
    topic: sensor_combined
    vectors:
      - names: [gyro_x, gyro_y, gyro_z]          # rad/s, body FRD
        fields: ["gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"]
      - names: [acc_x, acc_y, acc_z]             # m/s^2 specific force, body FRD
        fields: ["accelerometer_m_s2[0]", "accelerometer_m_s2[1]", "accelerometer_m_s2[2]"]
  - group: mag                     # mag_new = 1 when a magnetometer sample arrived since the last row
    topic: vehicle_magnetometer
    flag: true
    vectors:
      - names: [mag_x, mag_y, mag_z]             # uT, body FRD (1 gauss = 100 uT)
        fields: ["magnetometer_ga[0]", "magnetometer_ga[1]", "magnetometer_ga[2]"]
        scale: 100
  - group: gps
    topic: vehicle_gps_position
    flag: true
    valid: {field: fix_type, min: 3}             # samples without a 3D fix are ignored
    geodetic:                                    # -> gps_x, gps_y, gps_z: m, local NED about the first fix
      lat: lat                                   # int32, 1e-7 deg
      lon: lon
      alt: alt                                   # int32, mm above MSL
      deg_scale: 1.0e-7
      alt_scale: 1.0e-3
    vectors:
      - names: [gps_vx, gps_vy, gps_vz]          # m/s, NED
        fields: [vel_n_m_s, vel_e_m_s, vel_d_m_s]
  - group: baro
    topic: vehicle_air_data
    flag: true
    channels:
      - {name: baro_alt, field: baro_alt_meter}  # m above MSL, up
  - group: motors                  # PWM (us) normalised: u = (pwm - 1000) / 1000, about 0..1
    topic: actuator_outputs
    channels:
      - {name: u_motor1, field: "output[0]", scale: 0.001, offset: -1}
      - {name: u_motor2, field: "output[1]", scale: 0.001, offset: -1}
      - {name: u_motor3, field: "output[2]", scale: 0.001, offset: -1}
      - {name: u_motor4, field: "output[3]", scale: 0.001, offset: -1}
  - group: controls                # normalised attitude-controller outputs (-1..1, thrust 0..1)
    topic: actuator_controls_0
    channels:
      - {name: u_roll, field: "control[0]"}
      - {name: u_pitch, field: "control[1]"}
      - {name: u_yaw, field: "control[2]"}
      - {name: u_thrust, field: "control[3]"}
labels:
  - {name: fault_motor1, topic: rfly_ctrl_lxl, field: id, equals: 123450}  # 1 from the onset sample on
airborne:
  airborne_when: {topic: vehicle_land_detected, field: landed, equals: 0}
  armed: {topic: vehicle_status, field: arming_state, equals: 2}
  altitude: {topic: vehicle_local_position, field: z, sign: -1, margin_m: 1.0, ground: first}
