#pragma once
/// \file
/// Model and bank files (YAML). Matrices are lists of rows, vectors flow lists; floats are written in
/// the shortest form that reads back to the same double (std::to_chars), so write -> read -> write is
/// bit-identical. Reading is strict: unknown keys, missing required keys, wrong shapes, non-numeric
/// values and an observer string other than kObserverEquation are ModelFileError with the file,
/// line:column and key path.
///
/// Model file (keys in this order):
///   format_version: 1
///   dt: 0.01                      # s
///   inputs: [u_col, u_lat]        # m names
///   outputs: [gyro_x]             # q names
///   order: 6                      # n
///   markov_parameters: 20         # p
///   A: [[...], ...]               # n rows of n   (each row written as a flow list)
///   B: ...                        # n rows of m
///   C: ...                        # q rows of n
///   D: ...                        # q rows of m
///   K: ...                        # n rows of q
///   observer: "x[k+1] = A x[k] + B u[k] + K (y[k] - C x[k] - D u[k])"
///   input_offset, output_offset, input_scale, output_scale, output_max_deviation: [...]
///   hankel_singular_values: [...]
///   method: okid                  # optional (default okid): okid | arx | kalman
///   innovation_covariance: [[...], ...]  # optional (default empty): q rows of q, scaled units, or []
///   fit: [{output: gyro_x, one_step_vaf: 99.2, k10_vaf: 95.1, k50_vaf: 80.3}]   # percent, .nan allowed
///   source: [{file: a.csv, from: 0, to: 60}]                                       # s
/// The matrices act on (raw - offset) / scale (see fdi/model.h). `fit`, `source` and
/// `hankel_singular_values` may be empty lists; all keys but `method` and
/// `innovation_covariance` are required (files written before they existed still read).
/// Bank file: format_version: 1, models: [ <model map>, ... ].

#include <string>

#include "common/format.h"
#include "fdi/model.h"

namespace helisim::fdi {

std::string ModelToYaml(const StateSpaceModel& model);
std::string BankToYaml(const Bank& bank);
/// `origin` names the text in error messages (usually the file path).
StateSpaceModel ModelFromYaml(const std::string& text, const std::string& origin);
Bank BankFromYaml(const std::string& text, const std::string& origin);

/// Writes the file (ValidateModel first). Throws ModelError / ModelFileError.
void WriteModelFile(const StateSpaceModel& model, const std::string& path);
void WriteBankFile(const Bank& bank, const std::string& path);
StateSpaceModel ReadModelFile(const std::string& path);
Bank ReadBankFile(const std::string& path);
/// Reads either file kind: a model file becomes a bank of one model.
Bank ReadModelOrBankFile(const std::string& path);

}  // namespace helisim::fdi
