// libFuzzer target for a stand-alone FDI configuration (sim::LoadFdiConfigFile, `helisim fdi
// --config`), checked against the shipped OKID bank as the command does.
#include "fdi/io/model_io.h"
#include "fuzz/fuzz_util.h"
#include "sim/fdi_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const helisim::fdi::Bank bank =
      helisim::fdi::ReadModelOrBankFile(std::string(HELISIM_SOURCE_DIR) + "/scenarios/banks/okid.yaml");
  const std::string path = helisim::fuzz::WriteInput(data, size, "monitor.yaml");
  helisim::fuzz::Expect([&] {
    bool explicit_detector = false;
    (void)helisim::sim::LoadFdiConfigFile(path, bank, 0.01, &explicit_detector);
  });
  return 0;
}
