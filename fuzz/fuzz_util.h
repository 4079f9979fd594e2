#pragma once
// Shared by the libFuzzer targets: a reader of user input may return or throw common::InputError
// (the bad-input path, exit 2 in the CLI); any other exception escapes and libFuzzer reports it,
// as it reports a crash, a leak or a sanitizer finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "common/errors.h"

namespace helisim::fuzz {

// A scratch folder per process for the inputs, with links to the shipped scenario folders in it
// and beside it, so that an input's includes resolve as they do for a file in scenarios/
// (`vehicle: vehicles/xcell60.yaml`) and for one in a folder of it (`scenario: ../examples/fdi.yaml`).
inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    const std::filesystem::path root =
        std::filesystem::temp_directory_path() / ("helisim_fuzz_" + std::to_string(::getpid()));
    const std::filesystem::path inputs = root / "inputs";
    std::filesystem::create_directories(inputs);
    for (const std::filesystem::path& d : {root, inputs}) {
      for (const char* sub : {"vehicles", "sensors", "banks", "maps", "examples"}) {
        std::error_code ec;
        std::filesystem::remove(d / sub, ec);
        std::filesystem::create_directory_symlink(std::filesystem::path(HELISIM_SOURCE_DIR) / "scenarios" / sub,
                                                  d / sub, ec);
      }
    }
    return inputs.string();
  }();
  return dir;
}

// The input written to `name` in the scratch folder; its path.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = ScratchDir() + "/" + name;
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `read`; a common::InputError is the expected rejection.
template <class F>
void Expect(F read) {
  try {
    read();
  } catch (const common::InputError&) {
  }
}

}  // namespace helisim::fuzz
