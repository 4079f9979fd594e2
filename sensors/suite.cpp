#include "sensors/suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/format.h"
#include "dynamics/rotation.h"
#include "sensors/errors.h"

namespace helisim::sensors {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG0 = 9.80665;

constexpr const char* kSrcAssumed = "assumed (no datasheet figure)";
constexpr const char* kSrcCalibrated = "assumed: calibrated (residual neglected)";
constexpr const char* kSrcAdis = "ADIS16448 datasheet class";
constexpr const char* kSrcMount = "assumed mount (X-Cell 60 class avionics tray)";

// --- default channel error models ---

ChannelNoise GyroDefault() {
  ChannelNoise n;
  n.noise_density = 3.39e-4;                                // rad/s/sqrt(Hz)
  n.bias_sigma = 14.5 / 3600.0 * kDeg / kGmAllanPeakRatio;  // 14.5 deg/h floor -> 1.139e-4 rad/s
  n.bias_tau = 1000.0;                                      // s
  n.turn_on_bias_sigma = 0.5 * kDeg;                        // rad/s
  n.resolution = 0.04 * kDeg;                               // rad/s per LSB
  n.range_min = -1000.0 * kDeg;
  n.range_max = 1000.0 * kDeg;
  return n;
}

ChannelNoise AccDefault() {
  ChannelNoise n;
  n.noise_density = 4.0e-3;                          // m/s^2/sqrt(Hz)
  n.bias_sigma = 0.25e-3 * kG0 / kGmAllanPeakRatio;  // 0.25 mg floor -> 3.97e-3 m/s^2
  n.bias_tau = 300.0;
  n.turn_on_bias_sigma = 0.196;
  n.resolution = 0.833e-3 * kG0;
  n.range_min = -18.0 * kG0;
  n.range_max = 18.0 * kG0;
  return n;
}

ChannelNoise MagDefault() {
  ChannelNoise n;
  n.noise_sigma = 0.2;    // uT (2 mG noise floor)
  n.resolution = 0.0917;  // uT (1/1090 G per LSB)
  n.range_min = -130.0;   // uT (+-1.3 G)
  n.range_max = 130.0;
  return n;
}

ChannelNoise GpsPosDefault(bool vertical) {
  ChannelNoise n;
  n.bias_sigma = vertical ? 0.02 : 0.01;  // m
  n.bias_tau = 60.0;                      // s
  n.noise_sigma = vertical ? 0.004 : 0.002;
  return n;
}

ChannelNoise GpsVelDefault(bool vertical) {
  ChannelNoise n;
  n.noise_sigma = vertical ? 0.03 : 0.02;  // m/s
  return n;
}

ChannelNoise SonarDefault() {
  ChannelNoise n;
  n.noise_sigma = 0.01;
  n.resolution = 0.01;
  n.range_min = 0.20;
  n.range_max = 7.65;
  return n;
}

ChannelNoise RpmDefault() {
  ChannelNoise n;
  n.noise_sigma = 0.5;
  n.range_min = 0.0;
  n.range_max = 1000.0;
  return n;
}

ChannelNoise BaroDefault() {
  ChannelNoise n;
  n.noise_sigma = 0.10;
  n.bias_sigma = 0.5;
  n.bias_tau = 300.0;
  n.range_min = -1000.0;
  n.range_max = 10000.0;
  return n;
}

std::string FormatNumber(double v) { return common::FormatSignificant(v, 10); }

template <class T>
std::string Prefixed(const std::string& prefix, const T& value, const std::vector<FieldSpec<T>>& specs) {
  std::string e = ValidateFields(value, specs);
  return e.empty() ? e : prefix + e;
}

}  // namespace

ChannelNoise DefaultChannelNoise(Channel c) {
  switch (GroupOf(c)) {
    case kGroupGyro:
      return GyroDefault();
    case kGroupAcc:
      return AccDefault();
    case kGroupMag:
      return MagDefault();
    case kGroupGps:
      if (c <= kGpsZ) return GpsPosDefault(c == kGpsZ);
      return GpsVelDefault(c == kGpsVz);
    case kGroupSonar:
      return SonarDefault();
    case kGroupRpm:
      return RpmDefault();
    case kGroupBaro:
      return BaroDefault();
    default:
      return ChannelNoise{};
  }
}

const char* DefaultChannelNoiseSource(Channel c) {
  switch (GroupOf(c)) {
    case kGroupGyro:
      return "noise_density 3.39e-4 rad/s/sqrt(Hz), bias_tau 1000 s, turn-on 0.5 deg/s: RotorS/PX4 Gazebo "
             "ADIS16448 figures (shared reference); bias_sigma = ADIS16448 datasheet in-run bias stability "
             "14.5 deg/h / 0.6174; resolution 0.04 deg/s, range +-1000 deg/s: ADIS16448 datasheet; "
             "random walk 0 (the GM carries the drift), scale factor 0: assumed calibrated";
    case kGroupAcc:
      return "noise_density 4e-3 m/s^2/sqrt(Hz), bias_tau 300 s, turn-on 0.196 m/s^2: RotorS/PX4 Gazebo "
             "ADIS16448 figures (shared reference); bias_sigma = ADIS16448 in-run bias stability 0.25 mg / "
             "0.6174; resolution 0.833 mg, range +-18 g: ADIS16448 datasheet; scale factor 0: assumed";
    case kGroupMag:
      return "HMC5883L datasheet class: noise floor 2 mG = 0.2 uT, 1090 LSB/G = 0.0917 uT, range +-1.3 G; "
             "no drift (assumed)";
    case kGroupGps:
      if (c <= kGpsZ) {
        return "carrier-phase DGPS, centimetre class as on MARVIN (shared reference): GM sigma 1 cm "
               "horizontal, 2 cm vertical; tau 60 s and white 2/4 mm: assumed";
      }
      return "NovAtel OEM class velocity accuracy ~0.03 m/s rms (datasheet class): 0.02 m/s horizontal, "
             "0.03 m/s vertical white (assumed split)";
    case kGroupSonar:
      return "MaxBotix MB1240 class: 1 cm resolution, 0.20-7.65 m; noise 1 cm: assumed";
    case kGroupRpm:
      return "assumed (Hall-effect per-revolution timing, 0.5 rad/s rms)";
    case kGroupBaro:
      return "MS5611 class: rms resolution 0.012 mbar at OSR 4096 = 0.10 m; GM drift 0.5 m, 300 s: assumed "
             "(thermal/weather)";
    default:
      return kSrcAssumed;
  }
}

std::array<ChannelNoise, kNumChannels> IdealChannelNoise() {
  std::array<ChannelNoise, kNumChannels> a{};
  for (auto& n : a) n = ChannelNoise{};
  return a;
}

std::array<ChannelNoise, kNumChannels> DefaultChannelNoiseArray() {
  std::array<ChannelNoise, kNumChannels> a{};
  for (int c = 0; c < kNumChannels; ++c) a[c] = DefaultChannelNoise(static_cast<Channel>(c));
  return a;
}

// --- FieldSpec tables ---

const std::vector<FieldSpec<ImuParams>>& ImuParamSpecs() {
  using P = ImuParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"rate_hz", &P::rate_hz, "Hz", 0.01, 10000.0, "ADIS16448 (819.2 SPS internal) decimated to the control rate",
       "gyro and accelerometer output rate; must divide the control rate"},
      {"pos_x", &P::pos_x, "m", -5.0, 5.0, kSrcMount, "IMU mount point r in B, forward of the c.g."},
      {"pos_y", &P::pos_y, "m", -5.0, 5.0, kSrcMount, "IMU mount point, right"},
      {"pos_z", &P::pos_z, "m", -5.0, 5.0, kSrcMount, "IMU mount point, down"},
      {"roll", &P::roll, "rad", -kPi, kPi, kSrcMount, "mount rotation R_BS = Rz(yaw) Ry(pitch) Rx(roll)"},
      {"pitch", &P::pitch, "rad", -kPi / 2, kPi / 2, kSrcMount, "mount rotation, pitch"},
      {"yaw", &P::yaw, "rad", -kPi, kPi, kSrcMount, "mount rotation, yaw"},
      {"gyro_mis_xy", &P::gyro_mis_xy, "rad", -0.1, 0.1, kSrcCalibrated, "gyro x senses this fraction of y"},
      {"gyro_mis_xz", &P::gyro_mis_xz, "rad", -0.1, 0.1, kSrcCalibrated, "gyro x senses this fraction of z"},
      {"gyro_mis_yx", &P::gyro_mis_yx, "rad", -0.1, 0.1, kSrcCalibrated, "gyro y senses this fraction of x"},
      {"gyro_mis_yz", &P::gyro_mis_yz, "rad", -0.1, 0.1, kSrcCalibrated, "gyro y senses this fraction of z"},
      {"gyro_mis_zx", &P::gyro_mis_zx, "rad", -0.1, 0.1, kSrcCalibrated, "gyro z senses this fraction of x"},
      {"gyro_mis_zy", &P::gyro_mis_zy, "rad", -0.1, 0.1, kSrcCalibrated, "gyro z senses this fraction of y"},
      {"acc_mis_xy", &P::acc_mis_xy, "rad", -0.1, 0.1, kSrcCalibrated, "accelerometer x senses this fraction of y"},
      {"acc_mis_xz", &P::acc_mis_xz, "rad", -0.1, 0.1, kSrcCalibrated, "accelerometer x senses this fraction of z"},
      {"acc_mis_yx", &P::acc_mis_yx, "rad", -0.1, 0.1, kSrcCalibrated, "accelerometer y senses this fraction of x"},
      {"acc_mis_yz", &P::acc_mis_yz, "rad", -0.1, 0.1, kSrcCalibrated, "accelerometer y senses this fraction of z"},
      {"acc_mis_zx", &P::acc_mis_zx, "rad", -0.1, 0.1, kSrcCalibrated, "accelerometer z senses this fraction of x"},
      {"acc_mis_zy", &P::acc_mis_zy, "rad", -0.1, 0.1, kSrcCalibrated, "accelerometer z senses this fraction of y"},
  };
  return specs;
}

const std::vector<FieldSpec<MagParams>>& MagParamSpecs() {
  using P = MagParams;
  constexpr const char* kSite =
      "approximate WMM value for Seville, Spain (the seed paper's site); set the flight site's";
  static const std::vector<FieldSpec<P>> specs = {
      {"rate_hz", &P::rate_hz, "Hz", 0.01, 10000.0, "HMC5883L class (up to 75 Hz continuous)", "output rate"},
      {"roll", &P::roll, "rad", -kPi, kPi, kSrcMount, "mount rotation R_BS, roll"},
      {"pitch", &P::pitch, "rad", -kPi / 2, kPi / 2, kSrcMount, "mount rotation, pitch"},
      {"yaw", &P::yaw, "rad", -kPi, kPi, kSrcMount, "mount rotation, yaw"},
      {"field_intensity", &P::field_intensity, "uT", 0.0, 100.0, kSite, "Earth field total intensity F"},
      {"inclination", &P::inclination, "rad", -kPi / 2, kPi / 2, kSite, "dip angle I, + = field points down"},
      {"declination", &P::declination, "rad", -kPi, kPi, kSite, "declination D, + = east of true north"},
      {"hard_x", &P::hard_x, "uT", -1000.0, 1000.0, kSrcCalibrated, "hard-iron offset, sensor x"},
      {"hard_y", &P::hard_y, "uT", -1000.0, 1000.0, kSrcCalibrated, "hard-iron offset, sensor y"},
      {"hard_z", &P::hard_z, "uT", -1000.0, 1000.0, kSrcCalibrated, "hard-iron offset, sensor z"},
      {"soft_xx", &P::soft_xx, "-", -3.0, 3.0, kSrcCalibrated, "soft-iron matrix S_soft(0,0)"},
      {"soft_xy", &P::soft_xy, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(0,1)"},
      {"soft_xz", &P::soft_xz, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(0,2)"},
      {"soft_yx", &P::soft_yx, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(1,0)"},
      {"soft_yy", &P::soft_yy, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(1,1)"},
      {"soft_yz", &P::soft_yz, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(1,2)"},
      {"soft_zx", &P::soft_zx, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(2,0)"},
      {"soft_zy", &P::soft_zy, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(2,1)"},
      {"soft_zz", &P::soft_zz, "-", -3.0, 3.0, kSrcCalibrated, "S_soft(2,2)"},
  };
  return specs;
}

const std::vector<FieldSpec<GpsParams>>& GpsParamSpecs() {
  using P = GpsParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"rate_hz", &P::rate_hz, "Hz", 0.01, 100.0, "shared reference: DGPS rates 5-20 Hz", "output rate"},
      {"pos_x", &P::pos_x, "m", -5.0, 5.0, kSrcMount, "antenna position r_gps in B, forward"},
      {"pos_y", &P::pos_y, "m", -5.0, 5.0, kSrcMount, "antenna position, right"},
      {"pos_z", &P::pos_z, "m", -5.0, 5.0, kSrcMount, "antenna position, down (negative: above the c.g.)"},
      {"latency", &P::latency, "s", 0.0, 2.0, "shared reference: typical GPS latency 0.1-0.2 s",
       "delay of position and velocity; a whole number of control ticks"},
  };
  return specs;
}

const std::vector<FieldSpec<SonarParams>>& SonarParamSpecs() {
  using P = SonarParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"rate_hz", &P::rate_hz, "Hz", 0.01, 1000.0, "MaxBotix MB1240 class (10 Hz readings)", "output rate"},
      {"pos_x", &P::pos_x, "m", -5.0, 5.0, kSrcMount, "mount point in B, forward"},
      {"pos_y", &P::pos_y, "m", -5.0, 5.0, kSrcMount, "mount point, right"},
      {"pos_z", &P::pos_z, "m", -5.0, 5.0, kSrcMount, "mount point, down"},
      {"max_range", &P::max_range, "m", 0.01, 1000.0, "MaxBotix MB1240 class (765 cm)", "no echo beyond this"},
      {"beam_half_angle", &P::beam_half_angle, "rad", 0.0, 1.5, kSrcAssumed,
       "no echo when the body z axis tilts more than this from the vertical"},
      {"out_of_range_value", &P::out_of_range_value, "m", -1e6, 1e6,
       "chosen: -1 (an impossible range) marks 'no echo' (real MaxBotix parts report max range)",
       "output without an echo; noise-free"},
  };
  return specs;
}

const std::vector<FieldSpec<RpmParams>>& RpmParamSpecs() {
  using P = RpmParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"rate_hz", &P::rate_hz, "Hz", 0.01, 10000.0, kSrcAssumed, "output rate"},
  };
  return specs;
}

const std::vector<FieldSpec<BaroParams>>& BaroParamSpecs() {
  using P = BaroParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"rate_hz", &P::rate_hz, "Hz", 0.01, 10000.0, "MS5611 class (about 50 Hz at OSR 4096 with temperature)",
       "output rate"},
  };
  return specs;
}

double GroupRate(const SensorParams& p, Group g) {
  switch (g) {
    case kGroupGyro:
    case kGroupAcc:
      return p.imu.rate_hz;
    case kGroupMag:
      return p.mag.rate_hz;
    case kGroupGps:
      return p.gps.rate_hz;
    case kGroupSonar:
      return p.sonar.rate_hz;
    case kGroupRpm:
      return p.rpm.rate_hz;
    case kGroupBaro:
      return p.baro.rate_hz;
    default:
      return 0.0;
  }
}

namespace {
const char* RateKey(Group g) {
  switch (g) {
    case kGroupGyro:
    case kGroupAcc:
      return "imu.rate_hz";
    case kGroupMag:
      return "mag.rate_hz";
    case kGroupGps:
      return "gps.rate_hz";
    case kGroupSonar:
      return "sonar.rate_hz";
    case kGroupRpm:
      return "rpm.rate_hz";
    case kGroupBaro:
      return "baro.rate_hz";
    default:
      return "?";
  }
}

// ticks per sample, or -1 if the rate does not divide the control rate
int TicksOf(double rate_hz, double control_dt) {
  const double n = 1.0 / (rate_hz * control_dt);
  const double r = std::round(n);
  if (r < 1.0 || std::abs(n - r) > 1e-6 * r) return -1;
  return static_cast<int>(r);
}
}  // namespace

int SampleTicks(const SensorParams& p, Group g, double control_dt) { return TicksOf(GroupRate(p, g), control_dt); }

int LatencyTicks(const GpsParams& p, double control_dt) {
  return static_cast<int>(std::lround(p.latency / control_dt));
}

std::string ValidateSensorParams(const SensorParams& p, double control_dt) {
  if (!(control_dt > 0.0) || !std::isfinite(control_dt)) {
    return "control_dt = " + FormatNumber(control_dt) + ". Violated constraint: control_dt > 0";
  }
  std::string e;
  if (!(e = Prefixed("imu.", p.imu, ImuParamSpecs())).empty()) return e;
  if (!(e = Prefixed("mag.", p.mag, MagParamSpecs())).empty()) return e;
  if (!(e = Prefixed("gps.", p.gps, GpsParamSpecs())).empty()) return e;
  if (!(e = Prefixed("sonar.", p.sonar, SonarParamSpecs())).empty()) return e;
  if (!(e = Prefixed("rpm.", p.rpm, RpmParamSpecs())).empty()) return e;
  if (!(e = Prefixed("baro.", p.baro, BaroParamSpecs())).empty()) return e;
  for (int c = 0; c < kNumChannels; ++c) {
    e = ValidateChannelNoise(p.noise[c], std::string("noise.") + ChannelName(static_cast<Channel>(c)) + ".");
    if (!e.empty()) return e;
  }
  const double control_rate = 1.0 / control_dt;
  for (int g = 0; g < kNumGroups; ++g) {
    const double rate = GroupRate(p, static_cast<Group>(g));
    if (TicksOf(rate, control_dt) < 0) {
      return std::string(RateKey(static_cast<Group>(g))) + " = " + FormatNumber(rate) +
             ". Violated constraint: control rate " + FormatNumber(control_rate) + " Hz / " +
             RateKey(static_cast<Group>(g)) + " must be a whole number >= 1 (ticks per sample)";
    }
  }
  const double lat_ticks = p.gps.latency / control_dt;
  if (std::abs(lat_ticks - std::round(lat_ticks)) > 1e-6 * std::max(1.0, lat_ticks)) {
    return "gps.latency = " + FormatNumber(p.gps.latency) +
           ". Violated constraint: gps.latency must be a "
           "whole number of control ticks (" +
           FormatNumber(control_dt) + " s)";
  }
  const auto& m = p.mag;
  Eigen::Matrix3d s;
  s << m.soft_xx, m.soft_xy, m.soft_xz, m.soft_yx, m.soft_yy, m.soft_yz, m.soft_zx, m.soft_zy, m.soft_zz;
  if (!(s.determinant() > 1e-6)) {
    return "mag.soft_* : det(S_soft) = " + FormatNumber(s.determinant()) +
           ". Violated constraint: det(S_soft) > 0 (an invertible, orientation-preserving soft-iron matrix)";
  }
  return {};
}

Eigen::Matrix3d MountRotation(double roll, double pitch, double yaw) {
  return dynamics::QuatFromEulerZyx(roll, pitch, yaw).toRotationMatrix();
}

Eigen::Vector3d EarthField_W(const MagParams& p) {
  const double ci = std::cos(p.inclination);
  return p.field_intensity *
         Eigen::Vector3d(ci * std::cos(p.declination), ci * std::sin(p.declination), std::sin(p.inclination));
}

SensorSuite::SensorSuite(const SensorParams& p, double control_dt, uint64_t master_seed) : p_(p), dt_(control_dt) {
  const std::string e = ValidateSensorParams(p, control_dt);
  if (!e.empty()) throw SensorConfigError("sensors: " + e);
  for (int g = 0; g < kNumGroups; ++g) ticks_[g] = SampleTicks(p, static_cast<Group>(g), control_dt);
  gps_latency_ticks_ = LatencyTicks(p.gps, control_dt);
  noise_.reserve(kNumChannels);
  for (int c = 0; c < kNumChannels; ++c) {
    const auto ch = static_cast<Channel>(c);
    noise_.emplace_back(p.noise[c], ticks_[GroupOf(ch)] * control_dt,
                        Rng::ForComponent(master_seed, std::string("sensors.") + ChannelName(ch)));
  }
  geometry_ = SensorGeometryOf(p);
  gps_line_.assign(gps_latency_ticks_ + 1, Eigen::Matrix<double, 6, 1>::Zero());
}

Readings SensorSuite::Sample(const TruthSample& s, const RangeFinderWorld* world) {
  for (int g = 0; g < kNumGroups; ++g) readings_.fresh[g] = s.tick % ticks_[g] == 0;
  if (!has_baro_ref_) {
    has_baro_ref_ = true;
    baro_ref_down_ = s.p_W.z();
  }
  // the ideal values of the groups due, and of the GPS at every tick (its delay line)
  std::array<bool, kNumGroups> groups = readings_.fresh;
  groups[kGroupGps] = true;
  const IdealValues ideal = IdealReadings(geometry_, s, baro_ref_down_, world, groups);
  auto put = [&](Channel c0, int n) {
    for (int k = 0; k < n; ++k) readings_.value[c0 + k] = noise_[c0 + k].Sample(ideal.value[c0 + k]);
  };

  // GPS delay line: push the true antenna state of this tick
  {
    Eigen::Matrix<double, 6, 1> a;
    for (int k = 0; k < 6; ++k) a[k] = ideal.value[kGpsX + k];
    gps_head_ = (gps_head_ + 1) % static_cast<int>(gps_line_.size());
    gps_line_[gps_head_] = a;
    if (gps_count_ < static_cast<int>(gps_line_.size())) ++gps_count_;
  }

  if (readings_.fresh[kGroupGyro]) put(kGyroX, 3);
  if (readings_.fresh[kGroupAcc]) put(kAccX, 3);
  if (readings_.fresh[kGroupMag]) put(kMagX, 3);
  if (readings_.fresh[kGroupGps]) {
    // oldest available entry if the line is not yet full (start of the run)
    const int n = static_cast<int>(gps_line_.size());
    const int back = std::min(gps_latency_ticks_, gps_count_ - 1);
    const Eigen::Matrix<double, 6, 1>& a = gps_line_[((gps_head_ - back) % n + n) % n];
    for (int k = 0; k < 6; ++k) readings_.value[kGpsX + k] = noise_[kGpsX + k].Sample(a[k]);
  }
  if (readings_.fresh[kGroupSonar]) {
    if (ideal.sonar_echo) {
      put(kSonar, 1);
    } else {
      noise_[kSonar].Skip();  // same draws either way: the stream does not depend on the terrain
      readings_.value[kSonar] = p_.sonar.out_of_range_value;
    }
  }
  if (readings_.fresh[kGroupRpm]) put(kRpm, 1);
  if (readings_.fresh[kGroupBaro]) put(kBaroAlt, 1);
  return readings_;
}

std::vector<double> SensorSuite::SaveState() const {
  std::vector<double> out;
  out.reserve(kNumChannels * ChannelNoiseModel::kStateSize + kNumChannels + kNumGroups + 4 + 6 * gps_line_.size());
  for (const auto& n : noise_) n.SaveState(&out);
  for (double v : readings_.value) out.push_back(v);
  for (bool f : readings_.fresh) out.push_back(f ? 1.0 : 0.0);
  out.push_back(has_baro_ref_ ? 1.0 : 0.0);
  out.push_back(baro_ref_down_);
  out.push_back(gps_head_);
  out.push_back(gps_count_);
  for (const auto& a : gps_line_) {
    for (int k = 0; k < 6; ++k) out.push_back(a[k]);
  }
  return out;
}

void SensorSuite::RestoreState(const std::vector<double>& in) {
  const size_t expected =
      kNumChannels * ChannelNoiseModel::kStateSize + kNumChannels + kNumGroups + 4 + 6 * gps_line_.size();
  if (in.size() != expected) {
    throw SensorConfigError("SensorSuite::RestoreState: state has " + std::to_string(in.size()) +
                            " values, this suite needs " + std::to_string(expected));
  }
  size_t pos = 0;
  for (auto& n : noise_) n.RestoreState(in, &pos);
  for (double& v : readings_.value) v = in[pos++];
  for (auto&& f : readings_.fresh) f = in[pos++] != 0.0;
  has_baro_ref_ = in[pos++] != 0.0;
  baro_ref_down_ = in[pos++];
  gps_head_ = static_cast<int>(in[pos++]);
  gps_count_ = static_cast<int>(in[pos++]);
  for (auto& a : gps_line_) {
    for (int k = 0; k < 6; ++k) a[k] = in[pos++];
  }
}

}  // namespace helisim::sensors
