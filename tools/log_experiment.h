#pragma once
/// \file
/// A CSV log as identification data: the named input and output columns over a time range, with
/// its sample period and source (the steps `helisim identify`, `helisim validate` and the Python
/// module's helisim.identify share).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fdi/identify.h"
#include "fdi/model.h"
#include "logs/log_table.h"

namespace helisim::tools {

struct LogExperiment {
  fdi::Experiment data;     ///< u: inputs x samples, y: outputs x samples
  Eigen::RowVectorXd t;     ///< s, the selected rows' times
  double dt = 0.0;          ///< s, the uniform sample period (LogTable::CheckUniformTime)
  fdi::SourceRange source;  ///< the table's origin and the time range used
  logs::RowRange range;     ///< the selected rows
};

/// The columns of `table` over the rows with t in [from, to]. Throws logs::MissingColumnError naming
/// every missing column at once (with the available ones), and the table's errors for the range and
/// its sampling.
LogExperiment ExperimentOf(const logs::LogTable& table, const std::vector<std::string>& inputs,
                           const std::vector<std::string>& outputs, std::optional<double> from,
                           std::optional<double> to);

/// Throws fdi::InputError when `other`'s sample period differs from `first`'s by more than 0.1 %
/// (the logs of one identification must share one rate).
void CheckSameSamplePeriod(const LogExperiment& first, const LogExperiment& other);

/// `e` with only the output rows `rows` (in that order), every input kept.
fdi::Experiment OutputRows(const fdi::Experiment& e, const std::vector<Eigen::Index>& rows);

/// Every n-th sample of `e` from sample `phase` (< n) on.
fdi::Experiment Decimated(const fdi::Experiment& e, int n, Eigen::Index phase = 0);

}  // namespace helisim::tools
