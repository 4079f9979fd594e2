// Whole or absent: a `helisim run` killed outright (SIGKILL, no chance to clean up) at any point of
// its life leaves only files that read back whole: summary.json, events.csv, scenario.resolved.yaml
// and log.csv are absent or complete; the log being written is `log.csv.part`, which no command
// reads. The kill points span set-up, flight and the writing of the outputs.
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/csv.h"
#include "common/yaml.h"
#include "logs/log_table.h"
#include "tests/tools/cli_test_util.h"

namespace fs = std::filesystem;
using helisim::tools::test_util::Slurp;

namespace {

// A JSON text is whole when its brackets balance outside strings and it ends after the closing one.
bool WholeJson(const std::string& text) {
  int depth = 0;
  bool in_string = false, escaped = false, opened = false;
  size_t end = std::string::npos;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '{' || c == '[') {
      ++depth;
      opened = true;
    }
    if (c == '}' || c == ']') {
      if (--depth < 0) return false;
      if (depth == 0) end = i;
    }
  }
  return opened && depth == 0 && !in_string && text.find_first_not_of(" \n", end + 1) == std::string::npos;
}

// Every record of a CSV file has the header's number of fields, and the file ends with a line break.
bool WholeCsv(const std::string& text) {
  if (text.empty() || text.back() != '\n') return false;
  helisim::common::CsvReader reader(text);
  std::vector<std::string> fields;
  size_t width = 0;
  bool header = true;
  while (reader.Next(&fields)) {
    if (reader.unterminated()) return false;
    if (header) {
      width = fields.size();
      header = false;
    } else if (fields.size() != width) {
      return false;
    }
  }
  return !header;
}

struct Seen {
  int killed_in_flight = 0;  // a log.csv.part was left
  int complete = 0;          // summary.json was there
};

void CheckDir(const fs::path& dir, Seen* seen) {
  if (fs::exists(dir / "log.csv.part")) ++seen->killed_in_flight;
  if (fs::exists(dir / "summary.json")) {
    ++seen->complete;
    EXPECT_TRUE(WholeJson(Slurp(dir / "summary.json"))) << dir;
  }
  if (fs::exists(dir / "events.csv")) EXPECT_TRUE(WholeCsv(Slurp(dir / "events.csv"))) << dir;
  if (fs::exists(dir / "log.csv")) {
    EXPECT_TRUE(WholeCsv(Slurp(dir / "log.csv"))) << dir;
    EXPECT_NO_THROW(helisim::logs::LogTable::ReadCsv((dir / "log.csv").string())) << dir;
  }
  if (fs::exists(dir / "scenario.resolved.yaml"))
    EXPECT_NO_THROW(helisim::common::YamlMap::LoadFile((dir / "scenario.resolved.yaml").string())) << dir;
}

TEST(WholeOrAbsent, RunKilledAtAnyPointLeavesOnlyWholeFiles) {
  const fs::path root = fs::temp_directory_path() / ("helisim_kill_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string scenario = std::string(HELISIM_SOURCE_DIR) + "/scenarios/default.yaml";
  Seen seen;
  // kill points: in the set-up (delays from the start), in flight (delays after log.csv.part
  // appeared), and never (the last one: the run completes and writes everything)
  struct KillPoint {
    bool after_log_started;
    int delay_ms;
  };
  const std::vector<KillPoint> points = {{false, 0},  {false, 5},  {false, 15},    {false, 40}, {true, 0},
                                         {true, 2},   {true, 10},  {true, 30},     {true, 80},  {true, 200},
                                         {true, 400}, {true, 800}, {false, 600000}};
  for (size_t i = 0; i < points.size(); ++i) {
    const fs::path dir = root / ("k" + std::to_string(i));
    const pid_t pid = helisim::tools::test_util::Spawn(
        {HELISIM_BINARY, "run", scenario, "--out", dir.string(), "--duration", "60", "--no-plots"});
    ASSERT_GE(pid, 0);
    int st = 0;
    auto t0 = std::chrono::steady_clock::now();
    bool armed = !points[i].after_log_started;
    while (waitpid(pid, &st, WNOHANG) == 0) {
      if (!armed && fs::exists(dir / "log.csv.part")) {
        armed = true;
        t0 = std::chrono::steady_clock::now();
      }
      if (armed && std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(points[i].delay_ms)) {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (WIFEXITED(st)) EXPECT_EQ(WEXITSTATUS(st), 0) << "kill point " << i;
    if (fs::exists(dir)) CheckDir(dir, &seen);
  }
  EXPECT_GE(seen.complete, 1) << "no run completed: the checks of whole files never ran";
  EXPECT_GE(seen.killed_in_flight, 1) << "no kill landed in flight";
  fs::remove_all(root);
}

}  // namespace
