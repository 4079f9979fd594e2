// End to end: `helisim identify` and `helisim validate` on generated CSV logs (the built binary).

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fdi/io/model_io.h"

namespace {

// 2 states, 2 inputs, 2 outputs with process and measurement noise; own Box-Muller.
void WriteLog(const std::string& path, std::uint64_t seed, int n) {
  std::mt19937_64 e(seed);
  auto gauss = [&] {
    const double u1 = (static_cast<double>(e() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(e() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  };
  std::ofstream f(path);
  f << "t,u_a,u_b,y1,y2,stuck\n";
  double x0 = 0, x1 = 0;
  f.precision(17);
  for (int k = 0; k < n; ++k) {
    const double ua = gauss() + 0.5, ub = 10 * gauss();
    f << k * 0.01 << "," << ua << "," << ub << "," << x0 + 0.1 * ua + 0.05 * gauss() << "," << x1 + 0.05 * gauss()
      << ",3\n";
    const double n0 = 0.9 * x0 + 0.2 * x1 + ua + 0.1 * gauss();
    x1 = -0.2 * x0 + 0.8 * x1 + 0.05 * ub + 0.1 * gauss();
    x0 = n0;
  }
}

int RunHelisim(const std::string& args, std::string* output) {
  // one output file per test: ctest runs the tests of this binary in parallel processes
  const std::string out = ::testing::TempDir() + "/helisim_cli_out_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt";
  const int rc = std::system((std::string(HELISIM_BINARY) + " " + args + " > " + out + " 2>&1").c_str());
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  if (output) *output = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(IdentifyCli, IdentifyThenValidate) {
  const std::string dir = ::testing::TempDir();
  WriteLog(dir + "/id_a.csv", 1, 4000);
  WriteLog(dir + "/id_b.csv", 2, 4000);
  WriteLog(dir + "/id_c.csv", 3, 4000);
  std::string out;
  ASSERT_EQ(RunHelisim("identify " + dir + "/id_a.csv " + dir +
                           "/id_b.csv --inputs u_a,u_b --outputs y1,y2 --markov 10 --out " + dir + "/id_model.yaml",
                       &out),
            0)
      << out;
  const helisim::fdi::StateSpaceModel m = helisim::fdi::ReadModelFile(dir + "/id_model.yaml");
  EXPECT_EQ(m.order, 2);  // the true order (--order auto, held-out prediction error)
  EXPECT_EQ(m.source.size(), 2u);
  EXPECT_GT(m.fit[0].one_step_vaf, 95.0);
  ASSERT_EQ(RunHelisim("validate " + dir + "/id_model.yaml " + dir + "/id_c.csv --json " + dir + "/id_v.json", &out), 0)
      << out;
  EXPECT_NE(out.find("y2"), std::string::npos) << out;
  std::ifstream j(dir + "/id_v.json");
  std::stringstream js;
  js << j.rdbuf();
  EXPECT_NE(js.str().find("\"one_step_vaf\""), std::string::npos);
  ASSERT_EQ(
      RunHelisim("identify " + dir + "/id_a.csv --inputs u_a,u_b --outputs y1,y2 --markov 10 --per-output --out " +
                     dir + "/id_bank.yaml",
                 &out),
      0)
      << out;
  EXPECT_EQ(helisim::fdi::ReadBankFile(dir + "/id_bank.yaml").models.size(), 2u);
}

TEST(IdentifyCli, BadInputExitsWithCode2AndAHint) {
  const std::string dir = ::testing::TempDir();
  WriteLog(dir + "/id_e.csv", 4, 500);
  std::string out;
  EXPECT_EQ(RunHelisim("identify " + dir + "/id_e.csv --inputs u_a,gyro_q --outputs y1 --out " + dir + "/x.yaml", &out),
            2);
  EXPECT_NE(out.find("available columns: t, u_a, u_b, y1, y2, stuck"), std::string::npos) << out;
  EXPECT_EQ(RunHelisim("identify " + dir + "/id_e.csv --inputs u_a,stuck --outputs y1 --out " + dir + "/x.yaml", &out),
            2);
  EXPECT_NE(out.find("input 'stuck' never moved"), std::string::npos) << out;
  EXPECT_EQ(
      RunHelisim("identify " + dir + "/id_e.csv --inputs u_a --outputs y1 --markov 200 --out " + dir + "/x.yaml", &out),
      2);
  EXPECT_NE(out.find("unknowns"), std::string::npos) << out;
}

}  // namespace
