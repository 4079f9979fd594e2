#include "tools/log_experiment.h"

#include <cmath>
#include <sstream>

#include "fdi/errors.h"
#include "logs/errors.h"

namespace helisim::tools {

LogExperiment ExperimentOf(const logs::LogTable& table, const std::vector<std::string>& inputs,
                           const std::vector<std::string>& outputs, std::optional<double> from,
                           std::optional<double> to) {
  std::string missing;
  for (const auto* list : {&inputs, &outputs})
    for (const auto& n : *list)
      if (!table.Has(n)) missing += (missing.empty() ? "'" : ", '") + n + "'";
  if (!missing.empty()) {
    std::string avail;
    for (const auto& n : table.names()) avail += (avail.empty() ? "" : ", ") + n;
    throw logs::MissingColumnError(table.origin() + ": no column " + missing + "; available columns: " + avail);
  }
  LogExperiment l;
  l.range = table.SelectTime(from, to);
  l.dt = table.CheckUniformTime(l.range);
  l.data.u = table.Columns(inputs, l.range);
  l.data.y = table.Columns(outputs, l.range);
  l.t = table.Columns({"t"}, l.range).row(0);
  l.source = {table.origin(), l.t(0), l.t(l.t.size() - 1)};
  return l;
}

void CheckSameSamplePeriod(const LogExperiment& first, const LogExperiment& other) {
  if (std::abs(other.dt - first.dt) <= 1e-3 * first.dt) return;
  std::ostringstream os;
  os << other.source.file << ": sample period " << other.dt << " s differs from " << first.source.file << " ("
     << first.dt << " s); hint: resample the logs to one rate";
  throw fdi::InputError(os.str());
}

fdi::Experiment OutputRows(const fdi::Experiment& e, const std::vector<Eigen::Index>& rows) {
  fdi::Experiment sub{e.u, Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), e.y.cols())};
  for (std::size_t i = 0; i < rows.size(); ++i) sub.y.row(static_cast<Eigen::Index>(i)) = e.y.row(rows[i]);
  return sub;
}

fdi::Experiment Decimated(const fdi::Experiment& e, int n, Eigen::Index phase) {
  if (n == 1 && phase == 0) return e;
  const Eigen::Index cols = e.u.cols() > phase ? (e.u.cols() - phase + n - 1) / n : 0;
  fdi::Experiment d;
  d.u.resize(e.u.rows(), cols);
  d.y.resize(e.y.rows(), cols);
  for (Eigen::Index k = 0; k < cols; ++k) {
    d.u.col(k) = e.u.col(phase + k * n);
    d.y.col(k) = e.y.col(phase + k * n);
  }
  return d;
}

}  // namespace helisim::tools
