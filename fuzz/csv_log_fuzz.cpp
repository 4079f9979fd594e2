// libFuzzer target for the CSV log reader (logs/log_table.h) and what `identify` asks of a table:
// the time range, its uniformity, the columns as a matrix.
#include "fuzz/fuzz_util.h"
#include "logs/log_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = helisim::fuzz::AsText(data, size);
  helisim::fuzz::Expect([&] {
    const helisim::logs::LogTable t = helisim::logs::LogTable::ParseCsv(text, "fuzz.csv");
    const helisim::logs::RowRange r = t.SelectTime(std::nullopt, std::nullopt);
    (void)t.CheckUniformTime(r);
    (void)t.Columns(t.names(), r);
  });
  return 0;
}
