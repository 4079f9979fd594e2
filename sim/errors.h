#pragma once
/// \file
/// Typed exceptions of sim/. Library code throws; only tools/ turns them into exit codes.

#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace helisim::sim {

/// Bad input from a user's file (scenario, vehicle, sensors, faults, campaign): the message names
/// the file, line, column, key path, value and the violated constraint. tools/ maps it to exit
/// code 2. Every reader of the project throws this one type (common/errors.h).
using ScenarioError = common::InputError;

/// An output cannot be written (directory refused, disk full). Exit code 3.
using OutputError = common::OutputError;

/// A command-line request that cannot be honoured (an output directory that is not empty).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A part of the simulator could not be set up from valid input (trim failed, controller design
/// failed). Not a user-input error, not a run outcome.
struct SetupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace helisim::sim
