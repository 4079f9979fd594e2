# Reconfiguration (beyond the seed paper): the roll gyro drifts by 0.2 rad/s at 50 s while the
# helicopter flies on its navigation filter. Without reconfiguration the filter integrates the wrong
# roll rate and the helicopter rolls past its 60 deg safety limit 4.5 s later (status diverged). With
# it, once the FDI declares gyro_x faulty (at the onset tick), the navigation filter takes instead the
# estimate of gyro_x by the generalized observer of gyro_full.yaml that never uses gyro_x (driven by
# the four controls and the other two gyros), and the flight goes on to the end.
# Without:  helisim run with reconfiguration: {enabled: false, ...} (tests/sim/fdi_loop_test.cpp
# flies both through the key-path override fdi.reconfiguration.enabled).
format_version: 1
name: reconfiguration-demo
duration: 90
vehicle: ../vehicles/xcell60.yaml
initial: {altitude: 20}
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
manoeuvres:
  - {type: "3211", channel: lat, start: 40, amplitude: 0.004, unit_time: 0.3}
  - {type: "3211", channel: lon, start: 60, amplitude: 0.004, unit_time: 0.3}
navigation: {source: filter}
faults:
  - {channel: gyro_x, type: drift, start: 50, offset: 0.2}
fdi:
  bank: ../banks/okid.yaml
  thresholds: ../banks/okid.thresholds.yaml
  collapse_window: 1.0
  reconfiguration: {enabled: true, model: ../banks/gyro_full.yaml}
