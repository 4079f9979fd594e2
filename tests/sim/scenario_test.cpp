// Scenario loader: the default scenario, the resolved file, and every error path with its message.
#include "sim/scenario.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/errors.h"

namespace fs = std::filesystem;
using helisim::sim::LoadScenario;
using helisim::sim::Scenario;
using helisim::sim::ScenarioError;
using helisim::sim::ScenarioOverrides;

namespace {

const std::string kSource = HELISIM_SOURCE_DIR;

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("helisim_scenario_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // Loads `text` and returns the error message (fails the test if it loads).
  std::string ErrorOf(const std::string& text, const std::string& name = "s.yaml") {
    const std::string path = Write(name, text);
    try {
      LoadScenario(path);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "loaded without error:\n" << text;
    return "";
  }
  fs::path dir_;
};

}  // namespace

TEST(DefaultScenario, LoadsWithItsManoeuvresAndVehicle) {
  const Scenario s = LoadScenario(kSource + "/scenarios/default.yaml");
  EXPECT_EQ(s.name, "default");
  EXPECT_DOUBLE_EQ(s.control_rate, 100.0);
  EXPECT_EQ(s.ticks(), std::lround(s.duration * 100.0));
  EXPECT_GE(s.duration, 120.0);
  ASSERT_EQ(s.manoeuvres.size(), 8u);
  bool channels[4] = {false, false, false, false};
  for (const auto& m : s.manoeuvres) channels[static_cast<int>(m.channel)] = true;
  for (bool c : channels) EXPECT_TRUE(c) << "a 3211 on each of the four channels";
  EXPECT_DOUBLE_EQ(s.vehicle.mass, 8.2);
  EXPECT_EQ(s.wind.turbulence_enabled, 1.0);
}

TEST(DefaultScenario, VehicleFileHoldsEveryParameterWithItsDefault) {
  // the vehicle file documents every parameter: each key is present and equals the code's default
  const helisim::common::YamlMap vm = helisim::common::YamlMap::LoadFile(kSource + "/scenarios/vehicles/xcell60.yaml");
  const helisim::dynamics::VehicleParams def;
  for (const auto& f : helisim::dynamics::VehicleParamSpecs()) {
    EXPECT_TRUE(vm.Has(f.key)) << "scenarios/vehicles/xcell60.yaml lacks " << f.key;
    helisim::common::YamlMap m = vm;
    EXPECT_DOUBLE_EQ(m.Number(f.key, -1e300, -1e300, 1e300), def.*(f.member)) << f.key;
  }
}

TEST_F(ScenarioFiles, ResolvedFileReloadsToTheSameScenario) {
  const Scenario a = LoadScenario(kSource + "/scenarios/default.yaml");
  const std::string path = Write("resolved.yaml", a.resolved_yaml);
  const Scenario b = LoadScenario(path);
  EXPECT_EQ(a.resolved_yaml, b.resolved_yaml);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(b.vehicle.mr_radius, a.vehicle.mr_radius);
  EXPECT_EQ(b.manoeuvres.size(), a.manoeuvres.size());
  // every default is filled in
  EXPECT_NE(a.resolved_yaml.find("mr_hub_stiffness"), std::string::npos);
  EXPECT_NE(a.resolved_yaml.find("max_att_error"), std::string::npos);
  EXPECT_NE(a.resolved_yaml.find("v_floor"), std::string::npos);
}

TEST_F(ScenarioFiles, SeedAndDurationOverridesAppearInTheResolvedFile) {
  ScenarioOverrides o;
  o.seed = 42;
  o.duration = 3.5;
  const Scenario s = LoadScenario(kSource + "/scenarios/default.yaml", o);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.duration, 3.5);
  EXPECT_NE(s.resolved_yaml.find("seed: 42"), std::string::npos);
}

TEST_F(ScenarioFiles, KeyPathOverrideReachesTheIncludedVehicleFile) {
  Write("v.yaml", "mass: 8.2\n");
  const std::string p = Write("s.yaml", "duration: 1\nvehicle: v.yaml\n");
  ScenarioOverrides o;
  o.key_paths.values.push_back({"vehicle.mass", "9.5"});
  EXPECT_DOUBLE_EQ(LoadScenario(p, o).vehicle.mass, 9.5);
  ScenarioOverrides bad;
  bad.key_paths.values.push_back({"vehicle.mas", "9.5"});
  try {
    LoadScenario(p, bad);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.mas"), std::string::npos) << e.what();
  }
}

TEST_F(ScenarioFiles, UnknownKeyNamesFileLineColumnAndPath) {
  const std::string msg = ErrorOf("duration: 10\nwind:\n  mean_speed: 2\n  turbulance_enabled: 1\n");
  EXPECT_NE(msg.find("s.yaml:4:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wind.turbulance_enabled"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, UnknownTopLevelKey) {
  const std::string msg = ErrorOf("duration: 10\ndurration: 5\n");
  EXPECT_NE(msg.find("s.yaml:2:1: durration"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, WrongTypeNamesTheValueAndTheExpectedType) {
  const std::string msg = ErrorOf("duration: ten\n");
  EXPECT_NE(msg.find("s.yaml:1:11: duration = 'ten': expected a number (s)"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, OutOfRangeNamesTheConstraint) {
  const std::string msg = ErrorOf("duration: 10\ncontrol_rate: 0\n");
  EXPECT_NE(msg.find("s.yaml:2:15: control_rate = '0': Violated constraint: 1 <= control_rate <= 10000 Hz"),
            std::string::npos)
      << msg;
}

TEST_F(ScenarioFiles, MissingRequiredKey) {
  const std::string msg = ErrorOf("name: x\n");
  EXPECT_NE(msg.find("missing required key 'duration'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("s.yaml:1:1"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, BadChoiceListsTheChoices) {
  const std::string msg = ErrorOf("duration: 10\nintegrator: {method: rk45}\n");
  EXPECT_NE(msg.find("integrator.method = 'rk45': expected one of: dopri5, arkode_erk"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, ManoeuvreErrorsNameTheListIndex) {
  std::string msg = ErrorOf(
      "duration: 10\nmanoeuvres:\n  - {type: \"3211\", channel: lon, start: 1, amplitude: 0.01}\n"
      "  - {type: \"3211\", channel: yaw, start: 1, amplitude: 0.01}\n");
  EXPECT_NE(msg.find("manoeuvres[1].channel = 'yaw': expected one of: col, lat, lon, ped"), std::string::npos) << msg;
  msg = ErrorOf("duration: 10\nmanoeuvres:\n  - {type: \"3211\", channel: lon, start: -1, amplitude: 0.01}\n");
  EXPECT_NE(msg.find("manoeuvres[0].start = '-1': Violated constraint: 0 <= start <= 1e+06 s"), std::string::npos)
      << msg;
  msg = ErrorOf("duration: 10\nmanoeuvres:\n  - {type: \"3211\", channel: lon, start: 1, amplitude: 0.9}\n");
  EXPECT_NE(msg.find("manoeuvres[0].amplitude = '0.9': Violated constraint: -0.5 <= amplitude <= 0.5 rad"),
            std::string::npos)
      << msg;
  msg = ErrorOf("duration: 10\nmanoeuvres:\n  - {type: \"3211\", channel: lon, amplitude: 0.01}\n");
  EXPECT_NE(msg.find("manoeuvres[0]: missing required key 'start'"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, ErrorsInAnIncludedFileNameThatFile) {
  Write("veh.yaml", "mass: 8.2\nixx: -1\n");
  const std::string msg = ErrorOf("duration: 10\nvehicle: veh.yaml\n");
  EXPECT_NE(msg.find("veh.yaml:2:6: vehicle.ixx = '-1': Violated constraint"), std::string::npos) << msg;
  Write("veh2.yaml", "mass: 8.2\nmasss: 1\n");
  const std::string msg2 = ErrorOf("duration: 10\nvehicle: veh2.yaml\n");
  EXPECT_NE(msg2.find("veh2.yaml:2:1: vehicle.masss: unknown key"), std::string::npos) << msg2;
}

TEST_F(ScenarioFiles, MissingIncludeAndSyntaxError) {
  std::string msg = ErrorOf("duration: 10\nvehicle: nowhere.yaml\n");
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nowhere.yaml"), std::string::npos) << msg;
  msg = ErrorOf("duration: 10\nwind: {mean_speed: 2\n");
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  msg = ErrorOf("- a\n- b\n");
  EXPECT_NE(msg.find("must be a YAML mapping"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, DurationMustBeWholeTicksAndSetpointsInOrder) {
  std::string msg = ErrorOf("duration: 10.005\n");
  EXPECT_NE(msg.find("whole number of control ticks"), std::string::npos) << msg;
  msg = ErrorOf("duration: 10\nsetpoints:\n  - {t: 5, north: 1}\n  - {t: 4, north: 2}\n");
  EXPECT_NE(msg.find("setpoints[1].t"), std::string::npos) << msg;
  EXPECT_NE(msg.find("time order"), std::string::npos) << msg;
}

TEST_F(ScenarioFiles, GustAndWindValidation) {
  std::string msg = ErrorOf("duration: 10\nwind:\n  gusts:\n    - {start: 1, ramp: 0.5, v_W: [1, 2]}\n");
  EXPECT_NE(msg.find("wind.gusts[0].v_W"), std::string::npos) << msg;
  EXPECT_NE(msg.find("list of 3 numbers"), std::string::npos) << msg;
  msg = ErrorOf("duration: 10\nwind: {turbulence_enabled: 0.5}\n");
  EXPECT_NE(msg.find("turbulence_enabled"), std::string::npos) << msg;
}

TEST(ShippedScenarios, EveryScenarioFileLoads) {
  // the files users copy must stay valid
  int n = 0;
  for (const char* dir : {"/scenarios", "/scenarios/examples"}) {
    for (const auto& e : fs::directory_iterator(kSource + dir)) {
      if (e.path().extension() != ".yaml") continue;
      EXPECT_NO_THROW(LoadScenario(e.path().string())) << e.path();
      ++n;
    }
  }
  EXPECT_GE(n, 4);
}

TEST_F(ScenarioFiles, DuplicateKeysNullsAndSecondDocumentsAreErrors) {
  std::string msg = ErrorOf("duration: 10\nduration: 20\n");
  EXPECT_NE(msg.find("s.yaml:2:1: duration: duplicate key (first at line 1, column 1)"), std::string::npos) << msg;
  msg = ErrorOf("duration: 10\nwind: {w20: ~}\n");
  EXPECT_NE(msg.find("wind.w20 = null: no value given"), std::string::npos) << msg;
  msg = ErrorOf("duration: 10\n---\nduration: 20\n");
  EXPECT_NE(msg.find("a second YAML document"), std::string::npos) << msg;
}
