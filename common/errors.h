#pragma once
/// \file
/// The two error families every room shares. Library code throws; only tools/ turns them into exit
/// codes (InputError: 2, OutputError: 3).

#include <stdexcept>
#include <string>

namespace helisim::common {

/// Where in a user's file a bad input is. Empty fields are unknown (line and column are 1-based, 0
/// unknown).
struct InputLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;  ///< key path (`wind.w20`, `faults[0].start`) or column name
};

/// Bad input from a user: a file (scenario, vehicle, campaign, model, bank, thresholds, log map,
/// log), an option, a value. The message names the file, line, column, key path, value and the
/// violated constraint; location() carries what is known of them for programs (the Python module).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what, InputLocation where = {})
      : std::runtime_error(what), where_(std::move(where)) {}
  const InputLocation& location() const { return where_; }

 private:
  InputLocation where_;
};

/// An output cannot be written (directory refused, disk full, rename failed).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace helisim::common
