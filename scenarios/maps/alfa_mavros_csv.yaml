# ALFA dataset (CMU AirLab; Carbon-Z fixed wing on ArduPilot, logged through MAVROS): one CSV file per
# ROS topic. A topic is the file name without the prefix common to the folder's files, e.g.
# `mavros-imu-data_raw`. Time: the `%time` column (ns, the bag recorder's receive clock) of every file;
# it is the only clock all files have (mavctrl-rpy and failure_status-engines have no header stamp);
# header.stamp (the FCU sample time converted by MAVROS) is ignored. t_log = s from the earliest
# %time of the folder.
# Frames: MAVROS publishes ROS conventions: body FLU (base_link) and world ENU. Converted here to body
# FRD (x, -y, -z) and world NED (y, x, -z).
# Conversions: value = sign * scale * raw + offset.
name: alfa_mavros_csv
description: ALFA per-topic CSV (MAVROS, ROS FLU/ENU frames)
priority: 10
source: csv_folder
rate_group: imu
groups:
  - group: imu
    topic: mavros-imu-data_raw
    vectors:
      - names: [gyro_x, gyro_y, gyro_z]          # rad/s, FLU -> FRD
        fields: [field.angular_velocity.x, field.angular_velocity.y, field.angular_velocity.z]
        frame: flu_to_frd
      - names: [acc_x, acc_y, acc_z]             # m/s^2 specific force, FLU -> FRD
        fields: [field.linear_acceleration.x, field.linear_acceleration.y, field.linear_acceleration.z]
        frame: flu_to_frd
  - group: mag
    topic: mavros-imu-mag
    flag: true
    vectors:
      # MAVROS writes the raw milligauss reading times 1000 (its "MILLIT_TO_TESLA" factor), so one unit
      # is 1e-3 mG = 1e-4 uT: the first row (-194000, 440000, -250000) has a norm of 54 uT, the field
      # strength at the flight site (about 52 uT). FLU -> FRD.
      - names: [mag_x, mag_y, mag_z]
        fields: [field.magnetic_field.x, field.magnetic_field.y, field.magnetic_field.z]
        scale: 1.0e-4
        frame: flu_to_frd
  - group: gps
    topic: mavros-global_position-raw-fix
    flag: true
    valid: {field: field.status.status, min: 0}   # NavSatStatus: -1 = no fix
    geodetic:                                      # degrees, m -> gps_x/y/z, m NED about the first fix
      lat: field.latitude
      lon: field.longitude
      alt: field.altitude
  - group: gps_vel                 # published with the fix (same stamps); flag not written
    topic: mavros-global_position-raw-gps_vel
    channels:                      # m/s, ENU -> NED; no gps_vz: ArduPilot's GPS_RAW_INT has no vertical
      - {name: gps_vx, field: field.twist.linear.y}   # speed, so MAVROS writes 0 there
      - {name: gps_vy, field: field.twist.linear.x}
  - group: baro
    topic: mavros-imu-atm_pressure
    flag: true
    channels:
      - {name: baro_alt, field: field.fluid_pressure, transform: pressure_to_altitude}  # Pa -> ISA altitude, m up
  - group: rc                      # servo outputs (PWM us). Elevator, throttle and rudder on outputs 2-4
    topic: mavros-rc-out           # (ArduPilot Plane's default order); the ailerons on outputs 5 and 6:
    channels:                      # output 1 stays at 1500 us for the whole shipped flight, outputs 5 and
                                   # 6 move together and correlate 0.72 with the roll rate
      - {name: u_aileron, field: field.channels4, scale: 0.002, offset: -3}    # (pwm - 1500) / 500
      - {name: u_elevator, field: field.channels1, scale: 0.002, offset: -3}
      - {name: u_throttle, field: field.channels2, scale: 0.001, offset: -1}   # (pwm - 1000) / 1000
      - {name: u_rudder, field: field.channels3, scale: 0.002, offset: -3}
labels:
  - {name: fault_engine, topic: failure_status-engines, field: field.data, equals: 1}
airborne:
  armed: {topic: mavros-state, field: field.armed, equals: 1}
  # global_position/local is relative to the home position (on the ground): ground = 0
  altitude: {topic: mavros-global_position-local, field: field.pose.pose.position.z, margin_m: 5.0, ground: zero}
