// libFuzzer target for the model and bank reader (fdi/io/model_io.h): a model file or a bank file.
#include "fdi/io/model_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = helisim::fuzz::AsText(data, size);
  helisim::fuzz::Expect([&] { (void)helisim::fdi::BankFromYaml(text, "fuzz.yaml"); });
  helisim::fuzz::Expect([&] { (void)helisim::fdi::ModelFromYaml(text, "fuzz.yaml"); });
  return 0;
}
