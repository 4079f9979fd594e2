# Old PX4 logs (about v1.8 and earlier): the magnetometer and the barometer are fields of
# sensor_combined (magnetometer_ga[3], baro_alt_meter); GPS in vehicle_gps_position (int32 lat/lon);
# inputs from actuator_controls_0. No mag_new/baro_new flags: sensor_combined arrives at the IMU rate,
# so a flag would be 1 on every row.
# Conversions: value = sign * scale * raw + offset. PX4 is already body FRD / world NED.
name: px4_sensor_combined_mag
description: old PX4 (magnetometer and baro inside sensor_combined, actuator_controls_0)
priority: 10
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
      - names: [mag_x, mag_y, mag_z]             # uT, body FRD (1 gauss = 100 uT)
        fields: ["magnetometer_ga[0]", "magnetometer_ga[1]", "magnetometer_ga[2]"]
        scale: 100
    channels:
      - {name: baro_alt, field: baro_alt_meter}  # m above MSL, up
  - group: gps
    topic: vehicle_gps_position
    flag: true
    valid: {field: fix_type, min: 3}
    geodetic: {lat: lat, lon: lon, alt: alt, deg_scale: 1.0e-7, alt_scale: 1.0e-3}  # -> gps_x/y/z, m NED
    vectors:
      - names: [gps_vx, gps_vy, gps_vz]          # m/s, NED
        fields: [vel_n_m_s, vel_e_m_s, vel_d_m_s]
  - group: controls
    topic: actuator_controls_0
    channels:
      - {name: u_roll, field: "control[0]"}
      - {name: u_pitch, field: "control[1]"}
      - {name: u_yaw, field: "control[2]"}
      - {name: u_thrust, field: "control[3]"}
airborne:
  airborne_when: {topic: vehicle_land_detected, field: landed, equals: 0}
  armed: {topic: vehicle_status, field: arming_state, equals: 2}
  altitude: {topic: vehicle_local_position, field: z, sign: -1, margin_m: 1.0, ground: first}
