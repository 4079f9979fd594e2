// Import of a RflyMAD ULog (2.6 MB) to CSV: the reader alone, and read + map + resample + CSV.
#include <filesystem>
#include <sstream>

#include <benchmark/benchmark.h>

#include "logs/log_import.h"
#include "logs/ulog.h"

namespace {

const std::string kLog = std::string(HELISIM_SOURCE_DIR) + "/../shared/data/rflymad-hil/TestCase_3_2000000002.ulg";

void BM_ReadULog(benchmark::State& st) {
  if (!std::filesystem::exists(kLog)) {
    st.SkipWithError("shipped log absent");
    return;
  }
  for (auto _ : st) {
    helisim::logs::ulog::ULogVisitor v;
    benchmark::DoNotOptimize(helisim::logs::ulog::ReadULogFile(kLog, v).data_messages);
  }
}
BENCHMARK(BM_ReadULog)->Unit(benchmark::kMillisecond);

void BM_ImportToCsv(benchmark::State& st) {
  if (!std::filesystem::exists(kLog)) {
    st.SkipWithError("shipped log absent");
    return;
  }
  const auto maps = helisim::logs::ReadLogMapDir(std::string(HELISIM_SOURCE_DIR) + "/scenarios/maps");
  for (auto _ : st) {
    const auto log = helisim::logs::ReadLog(kLog, maps);
    const auto r = helisim::logs::Resample(log, helisim::logs::SelectMap(maps, log, false), {});
    std::ostringstream os;
    helisim::logs::WriteImportCsv(r, os);
    benchmark::DoNotOptimize(os.str().size());
  }
}
BENCHMARK(BM_ImportToCsv)->Unit(benchmark::kMillisecond);

}  // namespace
