// libFuzzer target for the scenario reader (sim::LoadScenario, with its vehicle, sensor, fault and
// fdi sections and their includes): any input is loaded or refused with an InputError.
#include "fuzz/fuzz_util.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = helisim::fuzz::WriteInput(data, size, "scenario.yaml");
  helisim::fuzz::Expect([&] { (void)helisim::sim::LoadScenario(path); });
  return 0;
}
