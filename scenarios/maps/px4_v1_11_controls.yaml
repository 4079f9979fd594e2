# PX4 logs of about v1.10-v1.13: sensor_combined without magnetometer, vehicle_magnetometer,
# vehicle_gps_position with int32 lat/lon, vehicle_air_data, inputs from actuator_controls_0
# (e.g. px4/sample_log_small.ulg, v1.11 VTOL). actuator_outputs is optional (logged at 10 Hz there).
# Conversions: value = sign * scale * raw + offset. PX4 is already body FRD / world NED.
name: px4_v1_11_controls
description: PX4 ~v1.11 (vehicle_magnetometer, vehicle_gps_position int32, actuator_controls_0)
priority: 20
source: ulog
rate_group: imu
groups:
  - group: imu
    topic: sensor_combined
    vectors:
      - names: [gyro_x, gyro_y, gyro_z]          # rad/s, body FRD
        fields: ["gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]"]
      - names: [acc_x, acc_y, acc_z]             # m/s^2 specific force, body FRD
        fields: ["accelerometer_m_s2[0]", "accelerometer_m_s2[1]", "accelerometer_m_s2[2]"]
  - group: mag
    topic: vehicle_magnetometer
    flag: true
    vectors:
      - names: [mag_x, mag_y, mag_z]             # uT, body FRD (1 gauss = 100 uT)
        fields: ["magnetometer_ga[0]", "magnetometer_ga[1]", "magnetometer_ga[2]"]
        scale: 100
  - group: gps
    topic: vehicle_gps_position
    flag: true
    valid: {field: fix_type, min: 3}
    geodetic: {lat: lat, lon: lon, alt: alt, deg_scale: 1.0e-7, alt_scale: 1.0e-3}  # -> gps_x/y/z, m NED
    vectors:
      - names: [gps_vx, gps_vy, gps_vz]          # m/s, NED
        fields: [vel_n_m_s, vel_e_m_s, vel_d_m_s]
  - group: baro
    topic: vehicle_air_data
    flag: true
    channels:
      - {name: baro_alt, field: baro_alt_meter}  # m above MSL, up
  - group: controls
    topic: actuator_controls_0
    channels:
      - {name: u_roll, field: "control[0]"}
      - {name: u_pitch, field: "control[1]"}
      - {name: u_yaw, field: "control[2]"}
      - {name: u_thrust, field: "control[3]"}
  - group: motors                  # PWM (us) normalised: u = (pwm - 1000) / 1000
    topic: actuator_outputs
    optional: true
    channels:
      - {name: u_motor1, field: "output[0]", scale: 0.001, offset: -1}
      - {name: u_motor2, field: "output[1]", scale: 0.001, offset: -1}
      - {name: u_motor3, field: "output[2]", scale: 0.001, offset: -1}
      - {name: u_motor4, field: "output[3]", scale: 0.001, offset: -1}
airborne:
  airborne_when: {topic: vehicle_land_detected, field: landed, equals: 0}
  armed: {topic: vehicle_status, field: arming_state, equals: 2}
  altitude: {topic: vehicle_local_position, field: z, sign: -1, margin_m: 1.0, ground: first}
