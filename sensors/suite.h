#pragma once
/// \file
/// The sensor suite of the helicopter: IMU (gyros, accelerometers) off the c.g., magnetometer,
/// DGPS antenna, downward sonar, rotor-rpm sensor, barometric altimeter; each channel with the
/// error model of noise.h, each sensor at its own rate on integer control ticks.
///
/// Measurement equations (frames: W = NED, B = FRD body at the c.g., S = sensor frame; R_BS from
/// the mount angles, R_BS = Rz(yaw) Ry(pitch) Rx(roll); r = mount point in B, m), implemented once
/// in measurement_model.h (IdealReadings), on which the suite adds the GPS delay and the noise:
///   gyro   = (I + M_g) R_SB w_B
///   acc    = (I + M_a) R_SB (f_B + dw_B x r + w_B x (w_B x r))
///   mag    = S_soft R_SB R_BW B_W + h_hard,  B_W = F (cos I cos D, cos I sin D, sin I)  (uT)
///   gps    = p_W + R_WB r_gps,   gps_v = v_W + R_WB (w_B x r_gps), both delayed by the latency
///   sonar  = range along R_WB (0, 0, 1) from p_W + R_WB r_sonar to the first hit (slant range)
///   rpm    = omega_rotor;  baro_alt = -(p_W,z - p_W,z at the first sample)
/// M_g, M_a: small-angle misalignment, M_ij = mis_ij for i != j, 0 on the diagonal (axis i senses
/// mis_ij of axis j). Then each channel's ChannelNoiseModel (noise.h) is applied.
///
/// Multi-rate: a sensor with rate f samples at ticks k with k % n == 0, n = control_rate / f (an
/// integer, validated); between samples Readings holds the last sample and fresh = false.
///
/// Sensor file layout (scenarios/sensors/default.yaml; key paths below the `sensors.` prefix):
///   imu:, mag:, gps:, sonar:, rpm:, baro:   the FieldSpec tables ImuParamSpecs() ... BaroParamSpecs()
///   noise:  a ChannelNoise (ChannelNoiseSpecs()) per noise target, read in this order:
///     group targets gyro, acc, mag, gps_pos, gps_vel, sonar, rpm, baro (each sets all its
///     channels), then any channel target (gyro_x, ..., baro_alt) overriding its group's values
///     field by field. Targets resolve with ResolveTarget() (measurement.h).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dynamics/param_spec.h"
#include "sensors/measurement.h"
#include "sensors/measurement_model.h"
#include "sensors/noise.h"
#include "sensors/truth.h"

namespace helisim::sensors {

/// IMU (ADIS16448 class): mount, rate, axis misalignment of the gyro and accelerometer triads.
struct ImuParams {
  double rate_hz = 100.0;  ///< Hz, output rate of gyros and accelerometers
  double pos_x = 0.0;      ///< m, mount point r in B (forward of the c.g.)
  double pos_y = 0.0;      ///< m, (right)
  double pos_z = 0.0;      ///< m, (down)
  double roll = 0.0;       ///< rad, mount rotation R_BS = Rz(yaw) Ry(pitch) Rx(roll)
  double pitch = 0.0;      ///< rad
  double yaw = 0.0;        ///< rad
  double gyro_mis_xy = 0.0, gyro_mis_xz = 0.0, gyro_mis_yx = 0.0;  ///< rad, gyro misalignment M_g
  double gyro_mis_yz = 0.0, gyro_mis_zx = 0.0, gyro_mis_zy = 0.0;  ///< rad
  double acc_mis_xy = 0.0, acc_mis_xz = 0.0, acc_mis_yx = 0.0;     ///< rad, accelerometer M_a
  double acc_mis_yz = 0.0, acc_mis_zx = 0.0, acc_mis_zy = 0.0;     ///< rad
};

/// Three-axis magnetometer (HMC5883L class) and the Earth field at the site.
struct MagParams {
  double rate_hz = 50.0;                               ///< Hz
  double roll = 0.0, pitch = 0.0, yaw = 0.0;           ///< rad, mount rotation R_BS (as ImuParams)
  double field_intensity = 43.5;                       ///< uT, total intensity F
  double inclination = 0.9076;                         ///< rad, dip I (+ = field points down), 52.0 deg
  double declination = -0.0122;                        ///< rad, D (+ = east of true north), -0.7 deg
  double hard_x = 0.0, hard_y = 0.0, hard_z = 0.0;     ///< uT, hard-iron offset h_hard (sensor frame)
  double soft_xx = 1.0, soft_xy = 0.0, soft_xz = 0.0;  ///< -, soft-iron matrix S_soft (row x)
  double soft_yx = 0.0, soft_yy = 1.0, soft_yz = 0.0;  ///< -, (row y)
  double soft_zx = 0.0, soft_zy = 0.0, soft_zz = 1.0;  ///< -, (row z)
};

/// DGPS antenna (carrier-phase, NovAtel class as on MARVIN). The position error (first-order
/// Gauss-Markov) and the white velocity error are the ChannelNoise of gps_x..gps_vz.
struct GpsParams {
  double rate_hz = 10.0;  ///< Hz (5-20 Hz for real receivers)
  double pos_x = 0.0;     ///< m, antenna r_gps in B
  double pos_y = 0.0;     ///< m
  double pos_z = -0.3;    ///< m (above the c.g.)
  double latency = 0.1;   ///< s, a whole number of control ticks (validated)
};

/// Downward ultrasonic rangefinder (MaxBotix MB1240 class) looking along the body +z axis.
struct SonarParams {
  double rate_hz = 10.0;             ///< Hz
  double pos_x = 0.0;                ///< m, mount point in B
  double pos_y = 0.0;                ///< m
  double pos_z = 0.15;               ///< m (below the c.g.)
  double max_range = 7.65;           ///< m, no echo beyond
  double beam_half_angle = 0.26;     ///< rad, no echo if the body z axis is tilted more than this
                                     ///< from the world vertical
  double out_of_range_value = -1.0;  ///< m, output without an echo (beyond max_range, tilt beyond
                                     ///< the beam, no world); noise-free, not saturated
};

/// Rotor speed sensor (rad/s).
struct RpmParams {
  double rate_hz = 50.0;  ///< Hz
};

/// Barometric altimeter (MS5611 class); altitude above the start point (the first sample).
struct BaroParams {
  double rate_hz = 25.0;  ///< Hz
};

const std::vector<FieldSpec<ImuParams>>& ImuParamSpecs();
const std::vector<FieldSpec<MagParams>>& MagParamSpecs();
const std::vector<FieldSpec<GpsParams>>& GpsParamSpecs();
const std::vector<FieldSpec<SonarParams>>& SonarParamSpecs();
const std::vector<FieldSpec<RpmParams>>& RpmParamSpecs();
const std::vector<FieldSpec<BaroParams>>& BaroParamSpecs();

/// Datasheet-class default error model of channel c (see DefaultChannelNoiseSource()).
ChannelNoise DefaultChannelNoise(Channel c);
/// One line naming the source of every value of DefaultChannelNoise(c).
const char* DefaultChannelNoiseSource(Channel c);
/// All channels ideal: no noise, no bias, no quantization, no saturation.
std::array<ChannelNoise, kNumChannels> IdealChannelNoise();
/// DefaultChannelNoise(c) for every channel.
std::array<ChannelNoise, kNumChannels> DefaultChannelNoiseArray();

/// Every parameter of the suite. A default-constructed SensorParams holds the datasheet-class
/// defaults (scenarios/sensors/default.yaml writes the same values with their sources).
struct SensorParams {
  ImuParams imu;
  MagParams mag;
  GpsParams gps;
  SonarParams sonar;
  RpmParams rpm;
  BaroParams baro;
  std::array<ChannelNoise, kNumChannels> noise = DefaultChannelNoiseArray();  ///< indexed by Channel
};

/// Rate of group g in p (gyro and acc: imu.rate_hz; gps: gps.rate_hz; ...), Hz.
double GroupRate(const SensorParams& p, Group g);

/// Control ticks per sample of group g, 1 / (GroupRate(p, g) control_dt), or -1 unless that is a
/// whole number >= 1 (within 1e-6).
int SampleTicks(const SensorParams& p, Group g, double control_dt);
/// The GPS latency in control ticks, round(latency / control_dt).
int LatencyTicks(const GpsParams& p, double control_dt);

/// Validates every field range, every rate (must divide 1/control_dt: an integer number of ticks
/// per sample), the GPS latency (a whole number of ticks), the soft-iron matrix (det > 0).
/// Empty string when valid, else one message naming the key path, value and constraint, e.g.
/// "gps.rate_hz = 7. Violated constraint: 100 Hz / gps.rate_hz must be an integer (ticks per sample)".
std::string ValidateSensorParams(const SensorParams& p, double control_dt);

/// R_BS = Rz(yaw) Ry(pitch) Rx(roll): sensor-frame vectors to body axes.
Eigen::Matrix3d MountRotation(double roll, double pitch, double yaw);
/// B_W = F (cos I cos D, cos I sin D, sin I), uT, NED.
Eigen::Vector3d EarthField_W(const MagParams& p);

class SensorSuite {
 public:
  /// Throws SensorConfigError with ValidateSensorParams' message when `p` is invalid. Every
  /// channel c owns Rng::ForComponent(master_seed, "sensors." + ChannelName(c)).
  SensorSuite(const SensorParams& p, double control_dt, uint64_t master_seed);

  /// Call once per control tick, in tick order (the GPS delay line advances by one per call).
  /// `world` may be null (the sonar then reads out_of_range_value).
  Readings Sample(const TruthSample& truth, const RangeFinderWorld* world);

  /// The complete mutable state (noise processes, RNGs, held readings, GPS delay line, baro
  /// reference) as a flat vector, for checkpoints. RestoreState throws SensorConfigError if the
  /// size does not match this suite's parameters.
  std::vector<double> SaveState() const;
  void RestoreState(const std::vector<double>& state);

  /// Control ticks per sample of group g (>= 1).
  int TicksPerSample(Group g) const { return ticks_[g]; }
  /// GPS latency in control ticks.
  int GpsLatencyTicks() const { return gps_latency_ticks_; }
  const SensorParams& params() const { return p_; }

 private:
  SensorParams p_;
  double dt_;
  std::array<int, kNumGroups> ticks_{};
  int gps_latency_ticks_ = 0;
  std::vector<ChannelNoiseModel> noise_;  // indexed by Channel
  SensorGeometry geometry_;
  Readings readings_;
  // GPS delay line: ring of true antenna (p, v) of the last latency + 1 ticks
  std::vector<Eigen::Matrix<double, 6, 1>> gps_line_;
  int gps_head_ = 0;   // index of the newest entry
  int gps_count_ = 0;  // entries filled
  bool has_baro_ref_ = false;
  double baro_ref_down_ = 0.0;
};

}  // namespace helisim::sensors
