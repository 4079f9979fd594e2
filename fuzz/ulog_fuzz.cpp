// libFuzzer target for the ULog reader: any input must be read or rejected with LogFormatError,
// never crash (build with -DHELISIM_BUILD_FUZZ=ON and clang; see fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "logs/ulog.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto c = helisim::logs::ulog::CollectULogTopicsBytes(
        data, size, "fuzz", [](const std::string& topic, std::uint8_t) { return topic.size() % 2 == 0; });
    // touch what was kept
    double sum = 0;
    for (const auto& [k, s] : c.series)
      for (double v : s.values) sum += v;
    (void)sum;
  } catch (const helisim::logs::LogFormatError&) {
  }
  return 0;
}
