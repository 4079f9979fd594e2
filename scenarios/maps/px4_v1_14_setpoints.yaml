# PX4 logs of v1.14 and later: vehicle_magnetometer, sensor_gps / vehicle_gps_position with double
# latitude_deg/longitude_deg, vehicle_air_data, inputs from actuator_motors (normalised 0..1) and
# vehicle_torque_setpoint + vehicle_thrust_setpoint (actuator_controls_0 no longer exists)
# (e.g. px4/sample_px4_events.ulg, SITL quadrotor).
# Conversions: value = sign * scale * raw + offset. PX4 is already body FRD / world NED.
name: px4_v1_14_setpoints
description: PX4 >= v1.14 (actuator_motors, vehicle_torque_setpoint, vehicle_thrust_setpoint)
priority: 30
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
    topic: [vehicle_gps_position, sensor_gps]    # the first present is used
    flag: true
    valid: {field: fix_type, min: 3}
    geodetic: {lat: latitude_deg, lon: longitude_deg, alt: altitude_msl_m}  # degrees, m -> gps_x/y/z, m NED
    vectors:
      - names: [gps_vx, gps_vy, gps_vz]          # m/s, NED
        fields: [vel_n_m_s, vel_e_m_s, vel_d_m_s]
  - group: baro
    topic: vehicle_air_data
    flag: true
    channels:
      - {name: baro_alt, field: baro_alt_meter}  # m above MSL, up
  - group: motors                  # normalised motor commands 0..1
    topic: actuator_motors
    channels:
      - {name: u_motor1, field: "control[0]"}
      - {name: u_motor2, field: "control[1]"}
      - {name: u_motor3, field: "control[2]"}
      - {name: u_motor4, field: "control[3]"}
  - group: torque                  # normalised body torque setpoint, FRD
    topic: vehicle_torque_setpoint
    channels:
      - {name: u_roll, field: "xyz[0]"}
      - {name: u_pitch, field: "xyz[1]"}
      - {name: u_yaw, field: "xyz[2]"}
  - group: thrust                  # normalised thrust along body z (FRD, negative = up): u_thrust = -z, 0..1
    topic: vehicle_thrust_setpoint
    channels:
      - {name: u_thrust, field: "xyz[2]", sign: -1}
airborne:
  airborne_when: {topic: vehicle_land_detected, field: landed, equals: 0}
  armed: {topic: vehicle_status, field: arming_state, equals: 2}
  altitude: {topic: vehicle_local_position, field: z, sign: -1, margin_m: 1.0, ground: first}
