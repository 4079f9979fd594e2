// libFuzzer target for the log-map reader (logs/log_import.h: the maps of `helisim import`).
#include "fuzz/fuzz_util.h"
#include "logs/log_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = helisim::fuzz::AsText(data, size);
  helisim::fuzz::Expect([&] { (void)helisim::logs::ParseLogMap(text, "fuzz.yaml"); });
  return 0;
}
