#pragma once
/// \file
/// A scenario: everything a run is a pure function of, loaded strictly from YAML (common/yaml.h).
///
/// \code{.yaml}
/// format_version: 1
/// name: default
/// seed: 1                       # master seed; every noise source derives its own from it
/// duration: 200                 # s of flight
/// control_rate: 100             # Hz: sensors, navigation, FDI, controller and log tick
/// vehicle: vehicles/xcell60.yaml    # a file (relative to this one) or an inline mapping
/// environment: {gravity: 9.80665, air_density: 1.225}
/// initial: {north: 0, east: 0, altitude: 20, heading_deg: 0}   # trimmed hover there
/// integrator: {method: arkode_erk, rtol: 1.0e-4, atol: 1.0e-6}
/// wind: {...}                   # mean wind, Dryden turbulence, discrete gusts (sim/wind.h)
/// controller: {...}             # LQR weights (sim/controller.h)
/// setpoints:                    # optional; the first one holds the initial position; each becomes
///   - {t: 60, north: 5, east: 0, altitude: 20, heading_deg: 0, v_north: 0, v_east: 0, v_down: 0}
///                               # a smooth limited trajectory (sim/reference.h)
/// mission:                      # optional, instead of setpoints: legs flown in turn (sim/reference.h)
///   start: 5
///   items:
///     - {type: waypoint, north: 60, east: 0, altitude: 20, heading_deg: 0, speed: 10, hold: 2}
///     - {type: forward_backward, distance: 60, speed: 8, hold: 3, repeat: 1}
///     - {type: up_down, height: 10, climb_rate: 1.5, hold: 3, repeat: 1}
/// reference:                    # optional: the trajectory's and the tracking's limits
///   {max_speed: 5, max_climb_rate: 2, max_acceleration: 2, max_jerk: 2, max_vertical_acc: 1,
///    max_vertical_jerk: 2, max_yaw_rate_deg: 28.6, max_yaw_acc_deg: 28.6, max_yaw_jerk_deg: 57.3,
///    max_pos_error: 5, max_vel_error: 3, max_command_tilt_deg: 25}
/// manoeuvres:
///   - {type: "3211", channel: lon, start: 20, amplitude: 0.01, unit_time: 0.5}
///   - {type: doublet, channel: ped, start: 80, amplitude: 0.05, unit_time: 0.5}
///   - {type: sweep, channel: lat, start: 100, amplitude: 0.005, f0: 0.2, f1: 3, duration: 30}
/// safety: {max_tilt_deg: 60, max_rate: 6, max_speed: 40, max_distance: 2000}
/// sensors: sensors/my_suite.yaml    # optional: else the file named by the vehicle file's `sensors`
/// faults:                           # the fault-file format every tool reads
///   - {channel: gyro_z, type: stuck, start: 30}                 # holds the last value
///   - {channel: gyro_z, type: stuck, start: 30, value: 0}       # zero output
///   - {channel: acc_x, type: drift, start: 40, offset: 0.5, fraction: true, reference_max: 2.0}
///   - {channel: gps, type: drift, start: 40, offset: 0.5, fraction: true, reference_from: bank.yaml}
///   - {channel: mag_y, type: multiplicative, start: 50, factor: 0.5, duration: 10}
/// world:                            # Bullet collision world; flat ground at 0 by default
///   terrain: slope                  # flat | slope | height_field | mesh
///   slope: {normal_W: [0.1, 0, -1], point_W: [0, 0, 0]}
///   boxes: [{name: hangar, centre_W: [30, 0, -3], half_extents: [5, 5, 3], yaw: 0}]
/// navigation: {source: filter}      # or truth: the controller flies on the true state
/// \endcode

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/yaml.h"
#include "dynamics/contact.h"
#include "dynamics/vehicle.h"
#include "fdi/monitor.h"
#include "sensors/faults.h"
#include "sensors/suite.h"
#include "sim/controller.h"
#include "sim/integrator.h"
#include "sim/manoeuvre.h"
#include "sim/navigation.h"
#include "sim/reference.h"
#include "sim/wind.h"
#include "sim/world.h"

namespace helisim::sim {

constexpr int kScenarioFormatVersion = 1;

struct InitialCondition {
  double north = 0.0;      ///< m
  double east = 0.0;       ///< m
  double altitude = 20.0;  ///< m above the ground
  double heading = 0.0;    ///< rad (file: heading_deg)
};

/// Safety limits end a run (crashed or diverged). They are not the identification envelope.
struct SafetyLimits {
  double max_tilt = 60.0 * M_PI / 180.0;  ///< rad (file: max_tilt_deg): roll or pitch beyond -> diverged
  double max_rate = 6.0;                  ///< rad/s, any body rate beyond -> diverged
  double max_speed = 40.0;                ///< m/s ground speed beyond -> diverged
  double max_distance = 2000.0;           ///< m horizontal from the start beyond -> diverged
  double min_rotor_speed = 100.0;         ///< rad/s, rotor speed below -> diverged (rotor stall)
};

/// The fdi: section: the bank that runs in the loop (step 3 of the tick, sim/run.h).
///
/// \code{.yaml}
/// fdi:
///   bank: ../../bank.yaml          # from helisim identify --per-output (or baseline); relative to this file
///   structure: dedicated           # dedicated | global | generalized
///   detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
///   thresholds: thr.yaml           # from helisim calibrate, or inline {gyro_x: 25, ...}
///   smoothing: 0.5                 # s, moving average of the default residuals (0: none)
///   collapse_window: 1.0           # s (at least 30 samples): adds <channel>.flat, the frozen-sensor
///                                  # residual (0: none)
///   collapse_of: increment         # what .flat inverts: the sensor's increments (default) or the
///                                  # observer's prediction error (error); fdi::CollapseSignal
///   residuals:                     # optional; default one per bank output with weight 1/var
///     - {channel: gyro_z, outputs: [gyro_z], weights: [1.0], smoothing: 1}
///     - {channel: gyro_z.flat, outputs: [gyro_z], smoothing: 100, collapse: true, collapse_of: increment}
///   envelope: {enabled: true, max_horizontal_speed: 10, max_vertical_speed: 2, max_pitch_deg: 20,
///              max_roll_deg: 10, source: navigation}
///   warmup: 1.0                    # s
///   clear: 1.0                     # s
///   reconfiguration: {enabled: false, model: full.yaml}  # a model on all monitored outputs
/// \endcode
struct FdiSection {
  bool enabled = false;
  std::string bank_file;  ///< path as resolved (relative to the working directory)
  fdi::Bank bank;
  fdi::MonitorConfig monitor;
  std::string thresholds_file;       ///< "" when inline or absent
  bool envelope_from_truth = false;  ///< envelope.source: truth (default: navigation)
  bool reconfigure = false;
  std::string reconfiguration_model_file;
  fdi::StateSpaceModel reconfiguration_model;
};

struct Scenario {
  std::string file;  ///< the scenario file it came from
  std::string name;
  uint64_t seed = 1;
  double duration = 60.0;       ///< s
  double control_rate = 100.0;  ///< Hz
  dynamics::VehicleParams vehicle;
  dynamics::Environment environment;
  InitialCondition initial;
  IntegratorOptions integrator;
  WindParams wind;
  std::vector<GustParams> gusts;
  ControllerParams controller;
  std::vector<Setpoint> setpoints;  ///< sorted by t0; [0] is the initial hover at t0 = 0
  Mission mission;                  ///< mission: (empty when absent)
  ReferenceLimits reference;        ///< reference: limits of the trajectory
  TrackingLimits tracking;          ///< reference: limits of the tracking
  std::vector<Manoeuvre> manoeuvres;
  SafetyLimits safety;
  sensors::SensorParams sensors;           ///< sensors: (or the file the vehicle file names)
  std::vector<sensors::FaultSpec> faults;  ///< faults: (magnitudes resolved to physical units)
  dynamics::SkidParams skids;              ///< vehicle.skids (skid_height from the vehicle)
  WorldParams world;                       ///< world: terrain and obstacles
  bool nav_from_truth = false;             ///< navigation.source: truth (true) or filter
  NavParams navigation;                    ///< navigation filter parameters
  FdiSection fdi;                          ///< fdi: the monitor in the loop (enabled = present)
  std::string resolved_yaml;               ///< the scenario with every default filled in

  double dt() const { return 1.0 / control_rate; }
  /// True if the reference moves: set-points beyond the initial hover, or a mission (the log then
  /// has the reference's columns).
  bool moving_reference() const;
  long ticks() const;  ///< number of control intervals in `duration`
};

/// Command-line overrides of a scenario (they appear in the resolved file).
struct ScenarioOverrides {
  std::optional<uint64_t> seed;
  std::optional<double> duration;
  common::Overrides key_paths;  ///< campaign-style key-path overrides
};

/// Loads and validates a scenario. Throws ScenarioError naming file:line:col, key path, value and
/// constraint for any bad input; nothing is flown.
Scenario LoadScenario(const std::string& path, const ScenarioOverrides& overrides = {});

/// A faults file: a YAML mapping with one key, `faults:`, a list in the scenario's format (for
/// `helisim fdi --inject`). `duration`: s of data (a fault must start before it). Throws ScenarioError.
std::vector<sensors::FaultSpec> LoadFaultsFile(const std::string& path, double duration);

}  // namespace helisim::sim
