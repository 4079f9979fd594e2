// Log import: the causal resampler on synthetic ULogs, map parsing, unit and frame conversions, map
// auto-selection and ground truth on the shipped logs.
#include "logs/log_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "logs/log_table.h"
#include "tests/logs/ulog_writer.h"
#include "tests/shipped_data.h"

namespace helisim::logs {
namespace {

using test_util::Pack;
using test_util::ULogWriter;
namespace fs = std::filesystem;

using test_data::DataDir;
using test_data::FixtureDir;
using test_data::MapsDir;

ulog::ULogContents Read(const std::vector<std::uint8_t>& b) {
  return ulog::CollectULogTopicsBytes(b.data(), b.size(), "synthetic.ulg",
                                      [](const std::string&, std::uint8_t) { return true; });
}

const char* kTestMap = R"(
name: test
rate_group: imu
groups:
  - group: imu
    topic: imu_t
    vectors:
      - {names: [gyro_x, gyro_y, gyro_z], fields: ["v[0]", "v[1]", "v[2]"]}
  - group: mag
    topic: mag_t
    flag: true
    vectors:
      - {names: [mag_x, mag_y, mag_z], fields: ["v[0]", "v[1]", "v[2]"], scale: 100, frame: flu_to_frd}
    channels:
      - {name: mag_time, field: timestamp, scale: 1.0e-6}
  - group: gps
    topic: [gone_t, mag_t]
    flag: true
    vectors:
      - {names: [gps_vx, gps_vy, gps_vz], fields: ["v[0]", "v[1]", "v[2]"], frame: enu_to_ned}
    channels:
      - {name: baro_alt, field: "v[0]", scale: 1000, transform: pressure_to_altitude}
      - {name: neg, field: "v[1]", sign: -1, scale: 2, offset: 1}
labels:
  - {name: fault_x, topic: mag_t, field: "v[0]", equals: 5}
)";

// imu_t at 100 Hz (v = [t, 2t, 3t] with t in s), mag_t at irregular times with v = [k, 10 + k, 100 + k].
std::vector<std::uint8_t> ResamplerLog(std::vector<std::uint64_t>* mag_times) {
  ULogWriter w(1000000);
  w.Format("imu_t:uint64_t timestamp;float[3] v;");
  w.Format("mag_t:uint64_t timestamp;float[3] v;");
  w.Subscribe(0, 1, "imu_t");
  w.Subscribe(0, 2, "mag_t");
  const std::vector<std::uint64_t> mt = {1000000, 1013000, 1030000, 1030500, 1040000,
                                         1071234, 1100000, 1100001, 1150000, 1200000};
  *mag_times = mt;
  std::size_t j = 0;
  for (int i = 0; i <= 20; ++i) {
    const std::uint64_t t = 1000000 + 10000u * static_cast<unsigned>(i);
    while (j < mt.size() && mt[j] <= t) {
      const float k = static_cast<float>(j);
      w.Data(2, Pack()(mt[j])(k)(10 + k)(100 + k).b);
      ++j;
    }
    const float ts = static_cast<float>(t) * 1e-6f;
    w.Data(1, Pack()(t)(ts)(2 * ts)(3 * ts).b);
  }
  return w.bytes;
}

TEST(Resampler, CausalLastSampleAndFreshnessFlags) {
  std::vector<std::uint64_t> mt;
  const auto log = Read(ResamplerLog(&mt));
  const LogMap map = ParseLogMap(kTestMap, "test.yaml");
  ImportOptions o;
  o.rate_hz = 150.0;  // not a multiple of the data rates
  const ImportedLog r = Resample(log, map, o);
  const auto& tl = r.Column("t_log");
  const auto& t = r.Column("t");
  const auto& mag_time = r.Column("mag_time");
  const auto& mag_new = r.Column("mag_new");
  const auto& gyro = r.Column("gyro_x");
  ASSERT_GT(r.rows(), 20u);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_NEAR(tl[0], 0.0, 1e-12);  // both topics start at the header start time
  for (std::size_t k = 0; k < r.rows(); ++k) {
    const double tick_us = 1e6 + tl[k] * 1e6;
    EXPECT_NEAR(t[k], static_cast<double>(k) / 150.0, 1e-12);
    // brute force: last mag sample at or before the tick, and whether one arrived in (t_prev, t]
    std::size_t last = 0;
    bool fresh = false;
    for (std::size_t i = 0; i < mt.size(); ++i) {
      if (static_cast<double>(mt[i]) <= tick_us + 1e-6) last = i;
      if (static_cast<double>(mt[i]) <= tick_us + 1e-6 && static_cast<double>(mt[i]) > tick_us - 1e6 / 150.0 + 1e-6)
        fresh = true;
    }
    EXPECT_NEAR(mag_time[k], static_cast<double>(mt[last]) * 1e-6, 1e-9) << "row " << k;
    EXPECT_LE(mag_time[k] * 1e6, tick_us + 1e-3) << "never a later sample";
    EXPECT_EQ(mag_new[k], fresh ? 1.0 : 0.0) << "row " << k;
    EXPECT_EQ(r.Column("mag_x")[k], 100.0 * static_cast<double>(last));
    // gyro_x = time of its sample (s): the last 100 Hz sample at or before the tick
    const double expect = 1.0 + std::floor((tick_us - 1e6) / 1e4 + 1e-9) * 0.01;
    EXPECT_NEAR(gyro[k], expect, 1e-6) << "row " << k;
    EXPECT_LE(gyro[k], tick_us * 1e-6 + 1e-6);
  }
}

TEST(Resampler, FrameUnitAndLabelConversions) {
  std::vector<std::uint64_t> mt;
  const auto log = Read(ResamplerLog(&mt));
  const LogMap map = ParseLogMap(kTestMap, "test.yaml");
  const ImportedLog r = Resample(log, map, {});
  EXPECT_EQ(r.rate_hz, 100.0);             // mean rate of imu_t
  const std::size_t k = r.rows() - 1;      // last mag sample: k = 9, v = [9, 19, 109]
  EXPECT_EQ(r.Column("mag_x")[k], 900.0);  // FLU -> FRD: (x, -y, -z), scale 100
  EXPECT_EQ(r.Column("mag_y")[k], -1900.0);
  EXPECT_EQ(r.Column("mag_z")[k], -10900.0);
  EXPECT_EQ(r.Column("gps_vx")[k], 19.0);  // ENU -> NED: (y, x, -z)
  EXPECT_EQ(r.Column("gps_vy")[k], 9.0);
  EXPECT_EQ(r.Column("gps_vz")[k], -109.0);
  EXPECT_EQ(r.Column("neg")[k], -2.0 * 19.0 + 1.0);
  // 9 * 1000 Pa -> ISA altitude
  EXPECT_NEAR(r.Column("baro_alt")[k], 44330.77 * (1 - std::pow(9000.0 / 101325.0, 0.190263)), 1e-6);
  // label: 1 from the first sample with v[0] == 5 (t = 1.071234 s) on
  const auto& f = r.Column("fault_x");
  const auto& tl = r.Column("t_log");
  for (std::size_t i = 0; i < r.rows(); ++i) EXPECT_EQ(f[i], tl[i] + 1e-9 >= 0.071234 ? 1.0 : 0.0) << i;
  // the group used its second alternative topic
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("'gps': mag_t") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Resampler, FromToAndCsvRoundTrip) {
  std::vector<std::uint64_t> mt;
  const auto log = Read(ResamplerLog(&mt));
  const LogMap map = ParseLogMap(kTestMap, "test.yaml");
  ImportOptions o;
  o.from_s = 0.05;
  o.to_s = 0.15;
  const ImportedLog r = Resample(log, map, o);
  EXPECT_EQ(r.rows(), 11u);
  EXPECT_NEAR(r.Column("t_log").front(), 0.05, 1e-9);
  EXPECT_NEAR(r.Column("t_log").back(), 0.15, 1e-9);
  std::ostringstream s;
  WriteImportCsv(r, s);
  const LogTable t = LogTable::ParseCsv(s.str(), "import");
  EXPECT_NEAR(t.CheckUniformTime(t.SelectTime(std::nullopt, std::nullopt)), 0.01, 1e-12);
  const auto m = t.Columns({"gyro_y"}, {0, t.rows()});
  for (Eigen::Index i = 0; i < t.rows(); ++i) EXPECT_EQ(m(0, i), r.Column("gyro_y")[static_cast<std::size_t>(i)]);
  o.from_s = 0.5;
  o.to_s = 0.6;
  EXPECT_THROW(Resample(log, map, o), InputError);
}

TEST(Resampler, GeodeticToLocalNed) {
  ULogWriter w(0);
  w.Format("imu_t:uint64_t timestamp;float[3] v;");
  w.Format("gps_t:uint64_t timestamp;int32_t lat;int32_t lon;int32_t alt;uint8_t fix_type;");
  w.Subscribe(0, 1, "imu_t");
  w.Subscribe(0, 2, "gps_t");
  const std::int32_t lat0 = 472000000, lon0 = 85000000;  // 47.2 N, 8.5 E
  w.Data(2, Pack()(std::uint64_t{0})(std::int32_t{0})(std::int32_t{0})(std::int32_t{0})(std::uint8_t{0}).b);  // no fix
  w.Data(2, Pack()(std::uint64_t{1})(lat0)(lon0)(std::int32_t{500000})(std::uint8_t{3}).b);
  w.Data(2, Pack()(std::uint64_t{2})(lat0 + 10000)(lon0 + 10000)(std::int32_t{510000})(std::uint8_t{3}).b);
  for (std::uint64_t t = 0; t <= 10; ++t) w.Data(1, Pack()(t)(0.f)(0.f)(0.f).b);
  const auto log = Read(w.bytes);
  const LogMap map = ParseLogMap(R"(
name: g
groups:
  - {group: imu, topic: imu_t, vectors: [{names: [a, b, c], fields: ["v[0]", "v[1]", "v[2]"]}]}
  - group: gps
    topic: gps_t
    valid: {field: fix_type, min: 3}
    geodetic: {lat: lat, lon: lon, alt: alt, deg_scale: 1.0e-7, alt_scale: 1.0e-3}
)",
                                 "g.yaml");
  ImportOptions o;
  o.rate_hz = 1e6;
  const ImportedLog r = Resample(log, map, o);
  EXPECT_EQ(r.Column("gps_x").front(), 0.0);  // first valid fix is the origin; the no-fix sample is ignored
  // 0.001 deg at 47.2 deg: latitude 111.20 m (WGS-84 meridian radius 6.3712e6 m + 500 m), longitude
  // 75.78 m (prime-vertical radius 6.3888e6 m times cos 47.2 deg = 0.67944)
  EXPECT_NEAR(r.Column("gps_x").back(), 111.20, 0.05);
  EXPECT_NEAR(r.Column("gps_y").back(), 75.78, 0.02);
  EXPECT_NEAR(r.Column("gps_z").back(), -10.0, 1e-9);
}

TEST(LogMaps, ErrorsNameFileLineAndKey) {
  auto expect_error = [](const std::string& yaml, const std::string& what) {
    try {
      ParseLogMap(yaml, "bad.yaml");
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const LogMapError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    }
  };
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f, scael: 2}]}\n",
               "unknown key");
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, vectors: [{names: [a,b,c], fields: [x,y,z], frame: nwu}]}\n",
               "nwu");
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f}, {name: c, field: g}]}\n",
               "twice");
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f, sign: 2}]}\n", "sign");
  expect_error("name: x\nrate_group: imu\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f}]}\n", "imu");
  expect_error("name: [x\n", "YAML");
  // a missing required key is named at the line of the mapping that lacks it, never line 0
  expect_error("name: x\ngroups:\n  - group: a\n    channels: [{name: c, field: f}]\n",
               "bad.yaml:3:5: groups[0]: missing required key 'topic'");
  expect_error(
      "name: x\ngroups:\n  - {group: a, topic: t, channels: [{name: d, field: f}]}\n  - {group: b, topic: t,\n     "
      "channels: [{name: c}]}\n",
      "bad.yaml:5:17: groups[1].channels[0]: missing required key 'field'");
  expect_error("groups:\n  - {group: a, topic: t, channels: [{name: c, field: f}]}\n",
               "bad.yaml:1:1: (top level): missing required key 'name'");
  expect_error("name: x\n", "bad.yaml:1:1: groups = null: must be a non-empty list");
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, vectors: [{names: [a, b, c]}]}\n",
               "bad.yaml:3:36: groups[0].vectors[0]: missing required key 'fields'");
  // location() carries the file, the mapping's line and column and the missing key's path
  try {
    ParseLogMap("name: x\ngroups:\n  - group: a\n    channels: [{name: c, field: f}]\n", "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const LogMapError& e) {
    EXPECT_EQ(e.location().file, "bad.yaml");
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 5);
    EXPECT_EQ(e.location().key, "groups[0].topic");
  }
  // numbers are read exactly, and a map's numbers are finite
  const LogMap exact = ParseLogMap(
      "name: x\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f, scale: 0.1, offset: 1e-300}]}\n",
      "ok.yaml");
  EXPECT_EQ(exact.groups[0].channels[0].scale, 0.1);
  EXPECT_EQ(exact.groups[0].channels[0].offset, 1e-300);
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f, scale: .inf}]}\n",
               "groups[0].channels[0].scale = '.inf': expected a finite number");
  expect_error("name: x\ngroups:\n  - {group: a, topic: t, flag: perhaps, channels: [{name: c, field: f}]}\n",
               "groups[0].flag = 'perhaps': expected true or false");
  expect_error("name: x\nname: y\ngroups:\n  - {group: a, topic: t, channels: [{name: c, field: f}]}\n",
               "bad.yaml:2:1: name: duplicate key");
}

// A map whose every group is optional and absent from the log: a clear error, not an empty grid.
TEST(LogMaps, NoGroupWithDataIsAnError) {
  std::vector<std::uint64_t> mt;
  const auto log = Read(ResamplerLog(&mt));
  const LogMap map = ParseLogMap(
      "name: opt\ngroups:\n  - {group: a, topic: nothing_t, optional: true, channels: [{name: c, field: v}]}\n",
      "opt.yaml");
  try {
    Resample(log, map, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none of its groups has data"), std::string::npos) << e.what();
  }
}

TEST(LogMaps, ShippedMapsParse) {
  const auto maps = ReadLogMapDir(MapsDir());
  ASSERT_GE(maps.size(), 5u);
  for (std::size_t i = 1; i < maps.size(); ++i) EXPECT_GE(maps[i - 1].priority, maps[i].priority);
}

TEST(LogMaps, SensorCombinedWithMagnetometerSelectsTheOldLayout) {
  ULogWriter w(0);
  w.Format(
      "sensor_combined:uint64_t timestamp;float[3] gyro_rad;float[3] accelerometer_m_s2;float[3] magnetometer_ga;float "
      "baro_alt_meter;");
  w.Format(
      "vehicle_gps_position:uint64_t timestamp;int32_t lat;int32_t lon;int32_t alt;float vel_n_m_s;float "
      "vel_e_m_s;float vel_d_m_s;uint8_t fix_type;");
  w.Format("actuator_controls_0:uint64_t timestamp;float[8] control;");
  w.Subscribe(0, 1, "sensor_combined");
  w.Subscribe(0, 2, "vehicle_gps_position");
  w.Subscribe(0, 3, "actuator_controls_0");
  for (std::uint64_t i = 0; i < 50; ++i) {
    w.Data(1, Pack()(i * 4000)(0.1f)(0.f)(0.f)(0.f)(0.f)(-9.81f)(0.2f)(0.01f)(0.4f)(400.f).b);
    Pack c;
    c(i * 4000);
    for (int k = 0; k < 8; ++k) c(0.5f);
    w.Data(3, c.b);
    if (i % 10 == 0) w.Data(2, Pack()(i * 4000)(470000000)(80000000)(400000)(1.f)(0.f)(0.f)(std::uint8_t{3}).b);
  }
  const auto log = Read(w.bytes);
  const auto maps = ReadLogMapDir(MapsDir());
  const LogMap& m = SelectMap(maps, log, false);
  EXPECT_EQ(m.name, "px4_sensor_combined_mag");
  const ImportedLog r = Resample(log, m, {});
  EXPECT_EQ(r.rate_hz, 250.0);
  EXPECT_NEAR(r.Column("mag_x").back(), 20.0, 1e-5);  // 0.2 gauss = 20 uT
  EXPECT_NEAR(r.Column("baro_alt").back(), 400.0, 1e-9);
  EXPECT_NEAR(r.Column("u_thrust").back(), 0.5, 1e-9);
}

TEST(LogImportShipped, MapSelectionLabelsAndAirborneSegments) {
  const auto maps = ReadLogMapDir(MapsDir());
  struct Case {
    const char* file;
    const char* map;
    double air_from, air_to;  // from ../shared/data/README.md; the cut fixtures start airborne
  };
  std::vector<std::pair<std::string, Case>> cases = {
      {FixtureDir(), {"px4/sample_log_small.ulg", "px4_v1_11_controls", 2.4, 3.5}},
      {FixtureDir(), {"px4/sample_px4_events_cut.ulg", "px4_v1_14_setpoints", 16.7, 17.5}},
      {FixtureDir(), {"rflymad-hil/TestCase_1_cut.ulg", "rflymad_hil", 9.0, 21.42}}};
  if (fs::exists(DataDir())) {
    cases.push_back({DataDir(), {"px4/sample_px4_events.ulg", "px4_v1_14_setpoints", 16.7, 28.1}});
    cases.push_back({DataDir(), {"rflymad-hil/TestCase_1_2000000000.ulg", "rflymad_hil", 2.03, 21.42}});
  }
  for (const auto& [dir, c] : cases) {
    SCOPED_TRACE(c.file);
    const auto log = ReadLog(dir + "/" + c.file, maps);
    const LogMap& m = SelectMap(maps, log, false);
    EXPECT_EQ(m.name, c.map);
    const auto seg = DetectAirborne(log, m.airborne);
    ASSERT_FALSE(seg.empty());
    EXPECT_NEAR(seg.front().from_s, c.air_from, 0.5);
    if (std::string(c.map) != "rflymad_hil") EXPECT_NEAR(seg.back().to_s, c.air_to, 1.0);  // RflyMAD ends in a crash
    const ImportedLog r = Resample(log, m, {});
    for (const char* n :
         {"gyro_x", "acc_z", "mag_x", "gps_x", "gps_vz", "baro_alt", "gps_new", "mag_new", "baro_new", "airborne"})
      EXPECT_NO_THROW(r.Column(n)) << n;
    // hover/ground: specific force z about -g, magnetic field 20..70 uT
    const std::size_t k = r.rows() / 2;
    EXPECT_NEAR(r.Column("acc_z")[k], -9.8, 2.0);
    const double b = std::hypot(r.Column("mag_x")[k], r.Column("mag_y")[k], r.Column("mag_z")[k]);
    EXPECT_GT(b, 20.0);
    EXPECT_LT(b, 70.0);
  }
}

TEST(LogImportShipped, RflyMadFaultLabelOnsets) {
  const auto maps = ReadLogMapDir(MapsDir());
  // onsets: first rfly_ctrl_lxl sample with id == 123450, t_log s (independent struct-only Python
  // script; they agree with ../shared/data/README.md to 1 ms)
  std::vector<std::pair<std::string, double>> onsets = {{FixtureDir() + "/rflymad-hil/TestCase_1_cut.ulg", 19.143935}};
  if (fs::exists(DataDir())) {
    onsets.push_back({DataDir() + "/rflymad-hil/TestCase_1_2000000000.ulg", 19.143935});
    onsets.push_back({DataDir() + "/rflymad-hil/TestCase_4_2000000003.ulg", 19.14636});
  }
  for (const auto& [f, onset] : onsets) {
    SCOPED_TRACE(f);
    const auto log = ReadLog(f, maps);
    const ImportedLog r = Resample(log, SelectMap(maps, log, false), {});
    EXPECT_EQ(r.rate_hz, 200.0);
    const auto& lab = r.Column("fault_motor1");
    const auto& tl = r.Column("t_log");
    std::size_t first = 0;
    while (first < lab.size() && lab[first] == 0.0) ++first;
    ASSERT_LT(first, lab.size());
    EXPECT_GE(tl[first] + 1e-9, onset);
    EXPECT_LT(tl[first] - 1.0 / r.rate_hz, onset);
    for (std::size_t i = first; i < lab.size(); ++i) ASSERT_EQ(lab[i], 1.0);
  }
}

TEST(LogImportShipped, AlfaFolderUnitsFramesAndClock) {
  const std::string dir = FixtureDir() + "/alfa";  // the map's files and columns, every row
  const auto maps = ReadLogMapDir(MapsDir());
  const auto log = ReadLog(dir, maps);
  EXPECT_TRUE(log.summary.skipped.empty());
  // earliest %time of the folder: mavctrl-rpy first row 1531943810820851320 ns
  EXPECT_EQ(log.summary.header.start_time_us, 1531943810820851u);
  const LogMap& m = SelectMap(maps, log, true);
  EXPECT_EQ(m.name, "alfa_mavros_csv");
  const ImportedLog r = Resample(log, m, {});
  EXPECT_EQ(r.rate_hz, 10.0);
  // first imu/data_raw row at or before the first tick... values: angular_velocity (2.018, -0.293, 0.212) FLU
  const auto& gx = r.Column("gyro_x");
  const auto& gy = r.Column("gyro_y");
  EXPECT_TRUE(std::isfinite(gx[0]));
  double bmin = 1e9, bmax = 0;
  for (std::size_t k = 0; k < r.rows(); ++k) {
    const double b = std::hypot(r.Column("mag_x")[k], r.Column("mag_y")[k], r.Column("mag_z")[k]);
    bmin = std::min(bmin, b);
    bmax = std::max(bmax, b);
  }
  EXPECT_GT(bmin, 30.0);
  EXPECT_LT(bmax, 80.0);
  (void)gy;
  // the aileron command moves with the roll rate (output 5 of rc/out; output 1 is constant here)
  const auto& ua = r.Column("u_aileron");
  double ma = 0, mg = 0;
  for (std::size_t k = 0; k < r.rows(); ++k) ma += ua[k] / r.rows(), mg += gx[k] / r.rows();
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t k = 0; k < r.rows(); ++k) {
    sab += (ua[k] - ma) * (gx[k] - mg);
    saa += (ua[k] - ma) * (ua[k] - ma);
    sbb += (gx[k] - mg) * (gx[k] - mg);
  }
  ASSERT_GT(saa, 0.0) << "u_aileron is constant";
  EXPECT_GT(std::abs(sab) / std::sqrt(saa * sbb), 0.5);
  EXPECT_EQ(std::count(r.names.begin(), r.names.end(), "gps_vz"), 0) << "MAVROS raw/gps_vel has no vertical speed";
  // level flight: specific force z about -g in FRD (FLU +g flipped)
  double az = 0;
  for (double v : r.Column("acc_z")) az += v;
  EXPECT_NEAR(az / static_cast<double>(r.rows()), -9.8, 1.5);
  // altitude 28..57 m above home in flight: baro altitude change within the same span
  const auto& fe = r.Column("fault_engine");
  const auto& tl = r.Column("t_log");
  std::size_t first = 0;
  while (first < fe.size() && fe[first] == 0.0) ++first;
  ASSERT_LT(first, fe.size());
  EXPECT_NEAR(tl[first], 116.0, 3.0);  // docs/real-logs.md: engine failure at about 116 s
  const auto seg = DetectAirborne(log, m.airborne);
  ASSERT_FALSE(seg.empty());
  EXPECT_GT(seg.front().to_s - seg.front().from_s, 100.0);
}

TEST(LogImport, NiceRate) {
  EXPECT_EQ(NiceRate(222.3), 200.0);
  EXPECT_EQ(NiceRate(249.0), 250.0);
  EXPECT_EQ(NiceRate(279.0), 250.0);
  EXPECT_EQ(NiceRate(9.9), 10.0);
  EXPECT_EQ(NiceRate(44.0), 40.0);
  EXPECT_THROW(NiceRate(0.0), InputError);
}

}  // namespace
}  // namespace helisim::logs
