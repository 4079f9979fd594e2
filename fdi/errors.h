#pragma once
/// \file
/// Typed errors of fdi/. Two families:
/// - InputError: the user's data or files are wrong (missing column, NaN, non-uniform time, too few
///   samples, an input that never moved, a malformed model file). tools/ maps these to exit code 2.
/// - IdentificationError: the data were acceptable but the identification itself failed (e.g. the
///   Hankel matrix carries no information, a requested order exceeds what the data support).

#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace helisim::fdi {

/// Bad input from the user (data, files, options). Exit code 2 in tools/. One of the project's
/// InputErrors (common/errors.h), so that a program catches every bad input with one type.
struct InputError : common::InputError {
  using common::InputError::InputError;
};

/// The identification could not produce a model from otherwise valid data.
struct IdentificationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Invalid option value (p < 1, order < 0, ...).
struct OptionError : InputError {
  using InputError::InputError;
};

/// An experiment has too few samples for the chosen number of Markov parameters p.
struct TooFewSamplesError : InputError {
  using InputError::InputError;
};

/// An input channel never moved (or is a linear combination of the others): the input rows of the
/// regression are rank-deficient, so its effect cannot be identified.
struct ConstantInputError : InputError {
  ConstantInputError(const std::string& what, std::string input_name)
      : InputError(what), input(std::move(input_name)) {}
  std::string input;  ///< name of the offending input
};

/// Shapes or values of a StateSpaceModel are inconsistent (e.g. B has the wrong number of rows).
struct ModelError : InputError {
  using InputError::InputError;
};

/// A model or bank YAML file is malformed (file, key path, line in the message).
struct ModelFileError : InputError {
  using InputError::InputError;
};

}  // namespace helisim::fdi
