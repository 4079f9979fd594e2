#pragma once
/// \file
/// Errors of the logs room: a log or a log map that cannot be read as asked. All are
/// common::InputError (exit code 2 in tools/), with the file, line and column or key in the message.

#include "common/errors.h"

namespace helisim::logs {

using common::InputError;

/// A log (CSV, ULog, a CSV folder) could not be read or parsed (file, line, column in the message).
struct LogFormatError : InputError {
  using InputError::InputError;
};

/// A requested column is not in the log (the message lists the available ones).
struct MissingColumnError : InputError {
  using InputError::InputError;
};

/// NaN or Inf (or an empty cell) in a row and column that is used.
struct NonFiniteError : InputError {
  using InputError::InputError;
};

/// The time column `t` is not uniformly sampled over the selected rows.
struct NonUniformTimeError : InputError {
  using InputError::InputError;
};

/// Fewer rows than asked for (a time selection of one row, a uniformity check on one row).
struct TooFewRowsError : InputError {
  using InputError::InputError;
};

/// A bad option value given to a reader (an empty name in a list).
struct OptionError : InputError {
  using InputError::InputError;
};

}  // namespace helisim::logs
