// End to end: `helisim import` (the built binary) on the fixtures cut from the shipped logs and on bad input.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "tests/shipped_data.h"
#include "tests/tools/cli_test_util.h"

namespace {

using helisim::tools::test_util::Sh;
using helisim::tools::test_util::Slurp;
namespace fs = std::filesystem;

using helisim::test_data::FixtureDir;
std::string Tmp(const std::string& name) { return ::testing::TempDir() + "/helisim_import_" + name; }

TEST(ImportCli, RflyMadToCsvAndList) {
  const std::string log = FixtureDir() + "/rflymad-hil/TestCase_2_cut.ulg";
  const std::string out = Tmp("tc2.csv");
  const auto r = Sh("import " + log + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("map rflymad_hil"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("200 Hz"), std::string::npos) << r.out;
  const std::string csv = Slurp(out);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("t,t_log,gyro_x,gyro_y,gyro_z,acc_x", 0), 0u) << header;
  for (const char* c : {"mag_new", "gps_x", "baro_alt", "u_motor1", "u_thrust", "fault_motor1", "airborne"})
    EXPECT_NE(header.find(c), std::string::npos) << c;

  const auto l = Sh("import --list " + log);
  ASSERT_EQ(l.code, 0) << l.out;
  for (const char* s : {"rfly_ctrl_lxl [0]", "fields: timestamp index id mode controls[0]", "sys_name", "parameters (",
                        "changed during the log", "logged text: 7", "dropouts: 0", "skipped regions: none",
                        "map: rflymad_hil", "airborne segments (t_log, land detector"})
    EXPECT_NE(l.out.find(s), std::string::npos) << s << "\n" << l.out.substr(0, 3000);

  // --from/--to in t_log seconds and a fixed rate
  const auto w = Sh("import " + log + " --out " + out + " --rate 100 --from 12 --to 13");
  ASSERT_EQ(w.code, 0) << w.out;
  EXPECT_NE(w.out.find("101 rows at 100 Hz, t_log 12.000 .. 13.000 s"), std::string::npos) << w.out;
}

TEST(ImportCli, AlfaFolder) {
  const std::string dir = FixtureDir() + "/alfa";
  const std::string out = Tmp("alfa.csv");
  const auto r = Sh("import " + dir + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("map alfa_mavros_csv"), std::string::npos) << r.out;
  EXPECT_NE(Slurp(out).find("fault_engine"), std::string::npos);
  const auto l = Sh("import --list " + dir);
  ASSERT_EQ(l.code, 0) << l.out;
  EXPECT_NE(l.out.find("mavros-imu-data_raw [0]"), std::string::npos) << l.out;
  EXPECT_NE(l.out.find("clock: %time"), std::string::npos) << l.out;
}

// The real VTOL log's 1 s "airborne" segment is far too short for a p = 20 model: with --order auto
// too short to hold any data out (an error saying so), and at a given order a model that predicts its
// own data worse than their mean, which is an error (exit 2, nothing written) unless --keep-poor-fit.
TEST(ImportCli, IdentifyRefusesAModelWorseThanTheMeanOnItsOwnData) {
  const std::string log = FixtureDir() + "/px4/sample_log_small.ulg";
  const std::string csv = Tmp("small.csv"), bank = Tmp("small_bank.yaml");
  ASSERT_EQ(Sh("import " + log + " --out " + csv).code, 0);
  fs::remove(bank);
  const std::string id = "identify " + csv +
                         " --inputs u_roll,u_pitch,u_yaw,u_thrust --outputs gyro_x,gyro_y --per-output --from 2.2 " +
                         "--to 3.0 --out " + bank;
  const auto a = Sh(id);
  EXPECT_EQ(a.code, 2) << a.out;
  EXPECT_NE(a.out.find("give --order N to use all of it"), std::string::npos) << a.out;
  const auto r = Sh(id + " --order 2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("the one-step VAF is below 0 (or undefined) on the identification data itself for gyro_x"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("nothing was written"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(bank));
  const auto k = Sh(id + " --order 2 --keep-poor-fit");
  ASSERT_EQ(k.code, 0) << k.out;
  EXPECT_NE(k.out.find("warning: the one-step VAF is below 0"), std::string::npos) << k.out;
  EXPECT_TRUE(fs::exists(bank));
}

// --list on the SITL log: topics that carry no clock are said to, not given t_log -1.7e9 s
TEST(ImportCli, ListSaysWhenATopicHasNoClock) {
  const std::string log = FixtureDir() + "/px4/sample_px4_events_cut.ulg";
  const auto l = Sh("import --list " + log);
  ASSERT_EQ(l.code, 0) << l.out;
  const auto at = l.out.find("rtl_time_estimate [0]");
  ASSERT_NE(at, std::string::npos) << l.out;
  EXPECT_NE(l.out.substr(at, 140).find("stamped 0, without a clock)"), std::string::npos) << l.out.substr(at, 140);
  EXPECT_EQ(l.out.find("-1710773350"), std::string::npos);
  EXPECT_NE(l.out.find("logged text: 18 messages\n"), std::string::npos);
}

TEST(ImportCli, TruncatedLogStillImportsAndReportsTheCut) {
  const std::string log = FixtureDir() + "/px4/sample_log_small.ulg";
  std::ifstream in(log, std::ios::binary);
  std::string b{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string cut = Tmp("cut.ulg");
  std::ofstream(cut, std::ios::binary) << b.substr(0, 700001);
  const auto r = Sh("import " + cut + " --out " + Tmp("cut.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("truncated message"), std::string::npos) << r.out;
}

TEST(ImportCli, BadInputExitsTwoNamingTheFile) {
  const std::string junk = Tmp("junk.ulg");
  std::ofstream(junk) << "this is not a log at all, just some text without any sync marker\n";
  auto r = Sh("import " + junk + " --out " + Tmp("junk.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(junk), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("magic"), std::string::npos) << r.out;
  r = Sh("import /nonexistent/log.ulg --out " + Tmp("x.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  const std::string badmap = Tmp("bad_map.yaml");
  std::ofstream(badmap) << "name: m\ngroups:\n  - {group: a, topic: t, channels: [{name: c, feild: x}]}\n";
  r = Sh("import " + junk + " --map " + badmap + " --out " + Tmp("x.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad_map.yaml:3"), std::string::npos) << r.out;
  r = Sh("import " + junk);
  EXPECT_EQ(r.code, 2) << r.out;
}

}  // namespace
