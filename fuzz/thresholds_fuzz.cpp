// libFuzzer target for the thresholds reader (fdi/io/threshold_io.h).
#include "fdi/io/threshold_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = helisim::fuzz::AsText(data, size);
  helisim::fuzz::Expect([&] { (void)helisim::fdi::ThresholdsFromYaml(text, "fuzz.yaml"); });
  return 0;
}
