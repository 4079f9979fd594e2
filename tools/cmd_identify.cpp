// `helisim identify` and `helisim validate`: OKID/ERA models (or per-output banks) from CSV logs, and
// their one-step / k-step fit and residual whiteness on fresh data.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "common/file.h"
#include "common/format.h"
#include "fdi/arx.h"
#include "fdi/errors.h"
#include "fdi/identify.h"
#include "fdi/io/model_io.h"
#include "logs/errors.h"
#include "logs/log_table.h"
#include "tools/commands.h"
#include "tools/log_experiment.h"
#include "tools/plot.h"

namespace helisim::tools {
namespace {

using fdi::InputError;

struct IdentifyArgs {
  std::vector<std::string> logs;
  std::string inputs, outputs;
  int markov = 20;
  std::string order = "auto";
  double from = 0.0, to = 0.0;
  bool has_from = false, has_to = false;
  bool per_output = false;
  std::string out;
  std::string plots;
  std::string realization = "era";
  std::string observer_gain = "combined";
  double holdout = 0.25;
  double order_tolerance = 0.02;
  double offset_window = 0.0;
  std::string method = "okid";
  std::string decimate = "auto";
  bool keep_poor_fit = false;
};

// --decimate: "N" for every output, or "name:N,name:N" per output (the others 1).
std::vector<int> ParseDecimation(const std::string& spec, const std::vector<std::string>& outputs) {
  std::vector<int> d(outputs.size(), 1);
  auto number = [&](const std::string& text) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(text, &used);
      if (used != text.size() || v < 1) throw std::invalid_argument("");
      return v;
    } catch (const std::exception&) {
      throw fdi::OptionError("--decimate: '" + text + "' is not a positive integer (use N, or name:N,name:N)");
    }
  };
  if (spec.find(':') == std::string::npos) {
    std::fill(d.begin(), d.end(), number(spec));
    return d;
  }
  for (const std::string& item : logs::SplitNames(spec)) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) throw fdi::OptionError("--decimate: '" + item + "' is not name:N");
    const std::string name = item.substr(0, colon);
    bool found = false;
    for (std::size_t j = 0; j < outputs.size(); ++j)
      if (outputs[j] == name) d[j] = number(item.substr(colon + 1)), found = true;
    if (!found) throw fdi::OptionError("--decimate: '" + name + "' is not one of --outputs");
  }
  return d;
}

// How a logged channel is sampled: a fresh sample every `period` rows from row `phase` (< period) of
// the used range on. period 1: every row is fresh (or nothing says otherwise).
struct Hold {
  int period = 1;
  Eigen::Index phase = 0;
  std::string source;    // the fresh flag column, or "repeated values"
  double regular = 1.0;  // fraction of the gaps between fresh samples equal to `period`
  std::string Describe() const {
    std::ostringstream os;
    os << "a fresh sample every " << period << " rows from row " << phase << " (" << source;
    if (regular < 0.999) os << ", " << std::fixed << std::setprecision(0) << 100.0 * regular << "% of gaps regular";
    os << ")";
    return os.str();
  }
};

// The held-channel rule. A channel <group>_<axis> whose log has the column <group>_new (gps_new for
// gps_x..gps_vz, mag_new, baro_new for baro_alt, sonar_new for sonar) is fresh where that flag is
// set: the period is the median gap between fresh rows, the phase the first fresh row. Without a
// flag, a channel whose value changes only every d > 1 rows (the most common gap between changes,
// and at least 90% of the gaps a multiple of it, over at least 10 changes) holds its samples for d
// rows, fresh where it changes. Anything else is fresh at every row.
Hold HoldOf(const logs::LogTable& table, const std::string& name, const logs::RowRange& range) {
  Hold h;
  const std::string group = name.substr(0, name.find('_'));
  const std::string flag = group + "_new";
  std::vector<Eigen::Index> fresh;
  if (flag != name && table.Has(flag)) {
    const Eigen::RowVectorXd f = table.Columns({flag}, range).row(0);
    for (Eigen::Index k = 0; k < f.size(); ++k)
      if (f(k) != 0.0) fresh.push_back(k);
    h.source = flag;
    if (fresh.size() < 3) return Hold{};  // never updated within the range: nothing to go by
  } else {
    const Eigen::RowVectorXd v = table.Columns({name}, range).row(0);
    for (Eigen::Index k = 1; k < v.size(); ++k)
      if (v(k) != v(k - 1)) fresh.push_back(k);
    if (fresh.size() < 11) return Hold{};
    std::map<Eigen::Index, long> gaps;
    for (std::size_t i = 1; i < fresh.size(); ++i) ++gaps[fresh[i] - fresh[i - 1]];
    Eigen::Index d = 1;
    long most = 0;
    for (const auto& [g, c] : gaps)
      if (c > most) most = c, d = g;
    long multiples = 0;
    for (const auto& [g, c] : gaps)
      if (g % d == 0) multiples += c;
    if (d < 2 || multiples < 0.9 * static_cast<double>(fresh.size() - 1)) return Hold{};
    h.source = "repeated values";
    h.period = static_cast<int>(d);
    h.phase = fresh.front() % d;
    h.regular = static_cast<double>(gaps[d]) / static_cast<double>(fresh.size() - 1);
    return h;
  }
  std::vector<Eigen::Index> gaps;
  for (std::size_t i = 1; i < fresh.size(); ++i) gaps.push_back(fresh[i] - fresh[i - 1]);
  std::vector<Eigen::Index> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const Eigen::Index period = sorted[sorted.size() / 2];
  if (period < 2) return Hold{};
  h.period = static_cast<int>(period);
  h.phase = fresh.front() % period;
  h.regular = static_cast<double>(std::count(gaps.begin(), gaps.end(), period)) / static_cast<double>(gaps.size());
  return h;
}

struct ValidateArgs {
  std::string model;
  std::string log;
  std::string plots;
  std::string json;
  double from = 0.0, to = 0.0;
  bool has_from = false, has_to = false;
  int lags = 25;
};

struct LoadedLog : LogExperiment {
  std::vector<Hold> holds;  // per output
};

LoadedLog LoadLog(const std::string& path, const std::vector<std::string>& inputs,
                  const std::vector<std::string>& outputs, std::optional<double> from, std::optional<double> to) {
  const logs::LogTable table = logs::LogTable::ReadCsv(path);
  LoadedLog l;
  static_cast<LogExperiment&>(l) = ExperimentOf(table, inputs, outputs, from, to);
  for (const auto& n : outputs) l.holds.push_back(HoldOf(table, n, l.range));
  return l;
}

// a percentage in a 7-character column, 2 decimals
std::string Pct(double v) {
  const std::string s = common::FormatFixed(v, 2, "n/a");
  return std::string(s.size() < 7 ? 7 - s.size() : 0, ' ') + s;
}

void EnsureDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create the plot directory '" + dir + "': " + ec.message());
}

plot::Panel HankelPanel(const fdi::StateSpaceModel& m, const std::string& title) {
  plot::Panel p;
  p.title = title;
  p.xlabel = "index (-)";
  p.ylabel = "singular value (-)";
  p.log_y = true;
  plot::Series s;
  s.label = "Hankel singular values";
  s.style = plot::Style::kMarkers;
  for (Eigen::Index i = 0; i < m.hankel_singular_values.size(); ++i) {
    s.x.push_back(static_cast<double>(i + 1));
    s.y.push_back(m.hankel_singular_values(i));
  }
  p.series.push_back(std::move(s));
  p.vlines.push_back({m.order + 0.5, "order " + std::to_string(m.order)});
  return p;
}

void SavePredictionPlot(const fdi::StateSpaceModel& m, const fdi::Experiment& e, const Eigen::RowVectorXd& t,
                        const std::string& title, const std::string& path) {
  const Eigen::MatrixXd yh = fdi::PredictOneStep(m, e.u, e.y);
  plot::Figure f;
  f.title = title;
  for (Eigen::Index i = 0; i < e.y.rows(); ++i) {
    plot::Panel p;
    p.title = m.outputs[static_cast<std::size_t>(i)];
    p.xlabel = "t (s)";
    p.ylabel = m.outputs[static_cast<std::size_t>(i)] + " (log units)";
    plot::Series meas{"measured", {}, {}, plot::Style::kLine, -1, false};
    plot::Series pred{"one-step prediction", {}, {}, plot::Style::kLine, -1, true};
    for (Eigen::Index j = 0; j < e.y.cols(); ++j) {
      meas.x.push_back(t(j));
      meas.y.push_back(e.y(i, j));
      pred.x.push_back(t(j));
      pred.y.push_back(j < fdi::FitWarmup(m, 1) ? std::numeric_limits<double>::quiet_NaN() : yh(i, j));
    }
    p.series.push_back(std::move(meas));
    p.series.push_back(std::move(pred));
    f.panels.push_back(std::move(p));
  }
  plot::SavePng(f, path);
}

std::string SafeName(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

void PrintFitTable(std::ostream& os, const std::vector<const fdi::StateSpaceModel*>& models) {
  os << "  output                 one-step   10-step   50-step   (VAF %)\n";
  for (const auto* m : models)
    for (std::size_t i = 0; i < m->outputs.size(); ++i)
      os << "  " << std::left << std::setw(22) << m->outputs[i] << std::right << "  " << Pct(m->fit[i].one_step_vaf)
         << "   " << Pct(m->fit[i].k10_vaf) << "   " << Pct(m->fit[i].k50_vaf) << "\n";
}

// The candidates of --order auto with their held-out scores, and why the order was picked.
void PrintOrderTable(std::ostream& os, const fdi::StateSpaceModel& m) {
  const fdi::OrderSelection& s = m.identification.order_selection;
  os << "  order choice: " << s.rule << " (" << s.holdout_samples << " held-out samples";
  if (s.scan_stopped_at > 0)
    os << "; the scan stopped at order " << s.scan_stopped_at << ": doubling the order no longer lowered the best "
       << "score by more than the tolerance";
  os << ")\n";
  os << "    order     score  observer |eig|  held-out one-step VAF %:";
  for (const auto& name : m.outputs) os << " " << std::setw(9) << name.substr(0, 9);
  os << "\n";
  for (const auto& c : s.candidates) {
    os << "    " << std::setw(5) << c.order << "  ";
    if (c.usable) {
      os << std::setw(8) << std::setprecision(4) << c.score << "  " << std::setw(14) << std::setprecision(3)
         << c.observer_radius << "                          ";
      for (double v : c.holdout_vaf) os << " " << Pct(v).substr(0) << "  ";
    } else {
      os << "       -  unusable (no stable predictor)";
    }
    os << (c.order == s.chosen_order ? "  <- chosen" : "") << (c.order == s.best_order ? "  (best)" : "") << "\n";
  }
  os << std::setprecision(6) << "  " << s.reason << "\n";
}

struct Rate {
  int n = 1;
  std::vector<Eigen::Index> phase;  // per log
  std::string reason;
};

// The identification options the command line asks for (fdi::OptionError for a bad value).
fdi::IdentifyOptions IdentifyOptionsOf(const IdentifyArgs& a) {
  fdi::IdentifyOptions opt;
  opt.okid.markov_parameters = a.markov;
  if (a.order == "auto") {
    opt.okid.order = 0;
  } else {
    try {
      std::size_t used = 0;
      opt.okid.order = std::stoi(a.order, &used);
      if (used != a.order.size() || opt.okid.order < 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw fdi::OptionError("--order must be a positive integer or 'auto', got '" + a.order + "'");
    }
  }
  if (a.realization == "era") {
    opt.okid.realization = fdi::RealizationMethod::kEra;
  } else if (a.realization == "era-dc") {
    opt.okid.realization = fdi::RealizationMethod::kEraDc;
  } else {
    throw fdi::OptionError("--realization must be 'era' or 'era-dc', got '" + a.realization + "'");
  }
  if (a.observer_gain == "combined" || a.observer_gain == "combined-unweighted") {
    opt.okid.gain = fdi::GainRealization::kCombined;
    opt.okid.weight_by_innovation = a.observer_gain == "combined";
  } else if (a.observer_gain == "separate") {
    opt.okid.gain = fdi::GainRealization::kSeparate;
  } else {
    throw fdi::OptionError("--observer-gain must be 'combined', 'combined-unweighted' or 'separate', got '" +
                           a.observer_gain + "'");
  }
  opt.okid.order_selection.holdout_fraction = a.holdout;
  opt.okid.order_selection.tolerance = a.order_tolerance;
  opt.offset_window_s = a.offset_window;
  return opt;
}

// Each output's rate. --decimate auto (the default): a channel that holds its samples (HoldOf) is
// identified at its own rate, on its fresh rows only; one model on several outputs runs at the
// slowest of their rates. --decimate N or name:N: as given.
// Notes and warnings for the user go to *notes.
std::vector<Rate> RatesOf(const IdentifyArgs& a, const std::vector<std::string>& outputs,
                          const std::vector<LoadedLog>& logs, std::vector<std::string>* notes_out) {
  std::vector<std::string>& notes = *notes_out;
  const bool automatic = a.decimate == "auto";
  const std::vector<int> given = automatic ? std::vector<int>(outputs.size(), 1) : ParseDecimation(a.decimate, outputs);
  std::vector<Rate> rates(outputs.size());
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    const Hold& h0 = logs.front().holds[j];
    for (const auto& l : logs)
      if (l.holds[j].period != h0.period)
        throw fdi::OptionError(outputs[j] + " holds its samples for " + std::to_string(h0.period) + " rows in " +
                               logs.front().source.file + " but " + std::to_string(l.holds[j].period) + " in " +
                               l.source.file + "; hint: give its rate with --decimate " + outputs[j] + ":N");
    Rate& r = rates[j];
    if (automatic) {
      r.n = h0.period;
      for (const auto& l : logs) r.phase.push_back(l.holds[j].phase);
      if (h0.period > 1) r.reason = outputs[j] + " holds its samples: " + h0.Describe();
    } else {
      r.n = given[j];
      r.phase.assign(logs.size(), 0);
      if (r.n > 1) r.reason = "--decimate " + a.decimate;
      if (h0.period > r.n)
        notes.push_back("warning: " + outputs[j] + " holds its samples (" + h0.Describe() + ") but --decimate " +
                        a.decimate + " identifies it every " + std::to_string(r.n) +
                        " rows: its fit counts held samples, which any model predicts (use --decimate auto)");
    }
  }
  if (!a.per_output) {
    // one model runs at one rate: the slowest of its outputs', on the rows where that output is fresh
    Rate one = rates[0];
    for (const Rate& r : rates)
      if (r.n > one.n) one = r;
    for (std::size_t j = 0; j < outputs.size(); ++j) {
      if (one.n % rates[j].n != 0)
        throw fdi::OptionError(
            "one model runs at one rate, but its outputs hold their samples for " + std::to_string(one.n) + " and " +
            std::to_string(rates[j].n) + " rows (" + outputs[j] +
            "); hint: --per-output (each output at its own rate), or --decimate N for the whole model");
      for (std::size_t l = 0; l < logs.size(); ++l)
        if (rates[j].n > 1 && (one.phase[l] - rates[j].phase[l]) % rates[j].n != 0)
          notes.push_back("note: " + outputs[j] + " is not fresh on the rows of the model's rate in " +
                          logs[l].source.file + " (its fresh rows are " +
                          std::to_string((one.phase[l] - rates[j].phase[l] + rates[j].n) % rates[j].n) +
                          " rows earlier)");
    }
    if (one.n > 1 && automatic && outputs.size() > 1)
      one.reason = "one model runs at its slowest output's rate: " + one.reason;
    rates.assign(outputs.size(), one);
  }
  return rates;
}

// What was identified: the data, the notes, and each model's order (with the candidates of
// --order auto) and Hankel singular values.
void PrintIdentification(std::ostream& os, const IdentifyArgs& a, const std::vector<LoadedLog>& logs,
                         const std::vector<std::string>& notes, const fdi::Bank& bank,
                         const std::vector<fdi::OkidResult>& details) {
  const bool arx = a.method == "arx";
  long long samples = 0;
  for (const auto& l : logs) samples += l.data.u.cols();
  if (arx)
    os << "helisim identify: ARX by least squares (the observer Markov parameters without the realization), p = "
       << a.markov;
  else
    os << "helisim identify: OKID with " << (a.realization == "era" ? "ERA" : "ERA-DC") << " and the "
       << a.observer_gain << " observer gain, p = " << a.markov;
  os << ", " << logs.size() << " experiment(s), " << samples << " samples, dt = " << logs.front().dt << " s\n";
  for (const auto& l : logs)
    os << "  log " << l.source.file << ": t = " << l.source.from_s << " .. " << l.source.to_s << " s\n";
  for (const auto& n : notes) os << "  " << n << "\n";
  for (std::size_t k = 0; k < bank.models.size(); ++k) {
    const auto& m = bank.models[k];
    const auto& d = details[k];
    const std::string which = a.per_output ? "model for output '" + m.outputs[0] + "'" : std::string("model");
    if (m.identification.decimation > 1)
      os << which << ": identified every " << m.identification.decimation << " rows (dt = " << m.dt
         << " s) and scored on those rows only, where its outputs are fresh: " << m.identification.rate_reason << "\n";
    if (arx) {
      os << which << ": ARX order " << a.markov << " (state dimension " << m.order << "), dt = " << m.dt << " s\n";
      continue;
    }
    os << which << ": order " << m.order << (a.order == "auto" ? " (automatic, held-out prediction error)" : " (given)")
       << ", dt = " << m.dt << " s, regression rank " << d.observer_markov.regression_rank << " of "
       << d.observer_markov.regression_size << ", observer |eig| max "
       << common::FormatSignificant((m.A - m.K * m.C).eigenvalues().cwiseAbs().maxCoeff(), 4) << "\n";
    if (d.observer_from_riccati)
      os << "  note: the realized observer gain gave an unstable observer (spectral radius "
         << d.observer_spectral_radius
         << "; typical of nearly noise-free data); K is a stabilizing Kalman predictor "
            "gain of the identified (A, C) instead\n";
    if (!m.identification.order_selection.candidates.empty()) PrintOrderTable(os, m);
    os << "  Hankel singular values:";
    for (Eigen::Index i = 0; i < std::min<Eigen::Index>(m.hankel_singular_values.size(), m.order + 4); ++i)
      os << (i == m.order ? " |" : "") << " " << common::FormatSignificant(m.hankel_singular_values(i), 4);
    os << "\n";
  }
}

// A model that predicts its own identification data worse than their mean is not a model of them:
// an IdentificationError, unless --keep-poor-fit (then a warning).
void CheckFitOnOwnData(const IdentifyArgs& a, const std::vector<const fdi::StateSpaceModel*>& ptrs) {
  std::string poor;
  for (const auto* m : ptrs)
    for (std::size_t i = 0; i < m->outputs.size(); ++i)
      if (!(m->fit[i].one_step_vaf >= 0.0)) poor += (poor.empty() ? "" : ", ") + m->outputs[i];  // NaN too
  if (!poor.empty()) {
    const std::string what =
        "the one-step VAF is below 0 (or undefined) on the identification data itself for " + poor +
        ": the model predicts its own data worse than their mean. Try more or longer logs, a smaller --markov, the "
        "inputs that actually drive " +
        (poor.find(',') == std::string::npos ? "this output" : "these outputs") + ", or a given --order" +
        (a.observer_gain == "separate" ? ", or the combined observer gain (--observer-gain combined, the default)"
                                       : "");
    if (!a.keep_poor_fit)
      throw fdi::IdentificationError(what + "; nothing was written (--keep-poor-fit writes it anyway)");
    std::cerr << "helisim identify: warning: " << what << " (written because of --keep-poor-fit).\n";
  }
}

// --plots DIR: the Hankel singular values and each model's one-step prediction on the first log.
void WriteIdentifyPlots(std::ostream& os, const IdentifyArgs& a, const std::vector<LoadedLog>& logs,
                        const std::vector<Rate>& rates, const fdi::Bank& bank) {
  EnsureDir(a.plots);
  plot::Figure f;
  f.title = "Hankel singular values";
  for (const auto& m : bank.models)
    f.panels.push_back(HankelPanel(m, a.per_output ? "output " + m.outputs[0] : "model"));
  const std::string hpath = a.plots + "/hankel_singular_values.png";
  plot::SavePng(f, hpath);
  os << "wrote " << hpath << "\n";
  for (const auto& m : bank.models) {
    const std::string p = a.plots + "/identification_fit" + (a.per_output ? "_" + SafeName(m.outputs[0]) : "") + ".png";
    fdi::Experiment e0{logs.front().data.u,
                       a.per_output
                           ? Eigen::MatrixXd(logs.front().data.y.row(static_cast<Eigen::Index>(&m - &bank.models[0])))
                           : logs.front().data.y};
    const Rate& r = rates[a.per_output ? static_cast<std::size_t>(&m - &bank.models[0]) : 0];
    Eigen::RowVectorXd t0(Decimated({logs.front().t, logs.front().t}, r.n, r.phase[0]).u);
    SavePredictionPlot(m, Decimated(e0, r.n, r.phase[0]), t0, "one-step prediction on " + logs.front().source.file, p);
    os << "wrote " << p << "\n";
  }
}

int RunIdentify(const IdentifyArgs& a) {
  const std::vector<std::string> inputs = logs::SplitNames(a.inputs);
  const std::vector<std::string> outputs = logs::SplitNames(a.outputs);
  const fdi::IdentifyOptions opt = IdentifyOptionsOf(a);
  const std::optional<double> from = a.has_from ? std::optional<double>(a.from) : std::nullopt;
  const std::optional<double> to = a.has_to ? std::optional<double>(a.to) : std::nullopt;

  std::vector<LoadedLog> logs;
  for (const auto& path : a.logs) logs.push_back(LoadLog(path, inputs, outputs, from, to));
  const double dt = logs.front().dt;
  for (const auto& l : logs) CheckSameSamplePeriod(logs.front(), l);
  std::vector<fdi::SourceRange> sources;
  for (const auto& l : logs) sources.push_back(l.source);

  if (a.method != "okid" && a.method != "arx")
    throw fdi::OptionError("--method must be 'okid' or 'arx', got '" + a.method + "'");
  const bool arx = a.method == "arx";
  std::vector<std::string> notes;
  std::vector<Rate> rates = RatesOf(a, outputs, logs, &notes);
  auto experiments = [&](const Rate& rate, const std::vector<Eigen::Index>& rows) {
    std::vector<fdi::Experiment> out;
    for (std::size_t l = 0; l < logs.size(); ++l)
      out.push_back(Decimated(OutputRows(logs[l].data, rows), rate.n, rate.phase[l]));
    return out;
  };
  fdi::Bank bank;
  std::vector<fdi::OkidResult> details;
  auto record_rate = [&](fdi::StateSpaceModel& m, const Rate& r) {
    m.identification.decimation = r.n;
    m.identification.rate_reason = r.reason;
  };
  if (a.per_output) {
    bank.models.resize(outputs.size());
    details.resize(outputs.size());
    for (std::size_t j = 0; j < outputs.size(); ++j) {
      const std::vector<fdi::Experiment> ex = experiments(rates[j], {static_cast<Eigen::Index>(j)});
      if (arx) {
        bank.models[j] = fdi::IdentifyArxModel(ex, dt * rates[j].n, inputs, {outputs[j]}, opt, sources);
      } else {
        bank.models[j] = fdi::IdentifyModel(ex, dt * rates[j].n, inputs, {outputs[j]}, opt, sources, &details[j]);
      }
      record_rate(bank.models[j], rates[j]);
    }
  } else {
    details.resize(1);
    std::vector<Eigen::Index> all;
    for (std::size_t j = 0; j < outputs.size(); ++j) all.push_back(static_cast<Eigen::Index>(j));
    const std::vector<fdi::Experiment> ex = experiments(rates[0], all);
    bank.models.push_back(arx ? fdi::IdentifyArxModel(ex, dt * rates[0].n, inputs, outputs, opt, sources)
                              : fdi::IdentifyModel(ex, dt * rates[0].n, inputs, outputs, opt, sources, &details[0]));
    record_rate(bank.models[0], rates[0]);
  }

  std::ostream& os = std::cout;
  PrintIdentification(os, a, logs, notes, bank, details);
  std::vector<const fdi::StateSpaceModel*> ptrs;
  for (const auto& m : bank.models) ptrs.push_back(&m);
  os << "fit on the identification data:\n";
  PrintFitTable(os, ptrs);
  CheckFitOnOwnData(a, ptrs);
  if (a.per_output)
    fdi::WriteBankFile(bank, a.out);
  else
    fdi::WriteModelFile(bank.models[0], a.out);
  os << "wrote " << (a.per_output ? "bank" : "model") << " " << a.out << "\n";

  if (!a.plots.empty()) WriteIdentifyPlots(os, a, logs, rates, bank);
  return 0;
}

std::string JsonNumber(double v) { return common::FormatJsonNumber(v); }

int RunValidate(const ValidateArgs& a) {
  const fdi::Bank bank = fdi::ReadModelOrBankFile(a.model);
  const std::optional<double> from = a.has_from ? std::optional<double>(a.from) : std::nullopt;
  const std::optional<double> to = a.has_to ? std::optional<double>(a.to) : std::nullopt;
  if (a.lags < 1) throw fdi::OptionError("--lags must be >= 1");
  std::ostream& os = std::cout;
  os << "helisim validate: " << a.model << " (" << bank.models.size() << " model(s)) on " << a.log << "\n";
  os << "  output                 one-step   10-step   50-step  (VAF %)   whiteness: inside +-1.96/sqrt(N)  "
        "Ljung-Box Q / chi2_95(L)\n";
  std::ostringstream js;
  js << "{\n  \"model\": " << common::JsonString(a.model) << ",\n  \"log\": " << common::JsonString(a.log)
     << ",\n  \"outputs\": [";
  bool first_json = true;
  bool all_white = true;
  for (std::size_t k = 0; k < bank.models.size(); ++k) {
    const auto& m = bank.models[k];
    LoadedLog l = LoadLog(a.log, m.inputs, m.outputs, from, to);
    // a model at a multiple n of the log's period (a held channel's own rate) is scored every n rows,
    // on the rows where its outputs are fresh
    const long n = std::lround(m.dt / l.dt);
    if (n < 1 || std::abs(static_cast<double>(n) * l.dt - m.dt) > 1e-3 * m.dt) {
      std::ostringstream e;
      e << a.log << ": sample period " << l.dt << " s, the model was identified at " << m.dt
        << " s; hint: resample the log";
      throw InputError(e.str());
    }
    if (n > 1) {
      Eigen::Index phase = 0;
      std::string how = "no output of it holds its samples for " + std::to_string(n) + " rows here: from row 0";
      for (const Hold& h : l.holds)
        if (h.period == n) {
          phase = h.phase;
          how = h.Describe();
          break;
        }
      l.data = Decimated(l.data, static_cast<int>(n), phase);
      l.t = Decimated({l.t, l.t}, static_cast<int>(n), phase).u.row(0);
      os << "  (model of " << m.outputs[0] << (m.outputs.size() > 1 ? ", ..." : "") << " at dt = " << m.dt
         << " s: scored every " << n << " rows, on its fresh samples only: " << how << ")\n";
    } else {
      for (std::size_t i = 0; i < m.outputs.size(); ++i)
        if (l.holds[i].period > 1)
          os << "  (warning: " << m.outputs[i] << " holds its samples here, " << l.holds[i].Describe()
             << ", but the model runs at every row: its fit counts held samples, which any model predicts)\n";
    }
    const int needed = fdi::FitWarmup(m, 50) + a.lags + 2;
    if (l.data.u.cols() < needed)
      throw fdi::TooFewSamplesError(a.log + ": " + std::to_string(l.data.u.cols()) +
                                    " samples; validation needs at least " + std::to_string(needed));
    const auto fit = fdi::ComputeFit(m, l.data.u, l.data.y);
    const Eigen::MatrixXd e = l.data.y - fdi::PredictOneStep(m, l.data.u, l.data.y);
    const Eigen::Index w = fdi::FitWarmup(m, 1);
    for (std::size_t i = 0; i < m.outputs.size(); ++i) {
      const Eigen::VectorXd ei = e.row(static_cast<Eigen::Index>(i)).tail(e.cols() - w).transpose();
      const fdi::WhitenessResult wr = fdi::ResidualWhiteness(ei, a.lags);
      all_white = all_white && wr.white;
      os << "  " << std::left << std::setw(22) << m.outputs[i] << std::right << "  " << Pct(fit[i].one_step_vaf)
         << "   " << Pct(fit[i].k10_vaf) << "   " << Pct(fit[i].k50_vaf) << "             " << std::setw(3)
         << common::FormatFixed(100.0 * wr.fraction_inside, 0, nullptr) << "% of " << wr.lags << " lags    "
         << common::FormatFixed(wr.ljung_box_q, 1, nullptr) << " / " << common::FormatFixed(wr.chi2_95, 1, nullptr)
         << (wr.white ? "  white" : "  NOT white") << "\n";
      js << (first_json ? "\n" : ",\n") << "    {\"name\": " << common::JsonString(m.outputs[i]) << ", \"model\": " << k
         << ", \"one_step_vaf\": " << JsonNumber(fit[i].one_step_vaf) << ", \"k10_vaf\": " << JsonNumber(fit[i].k10_vaf)
         << ", \"k50_vaf\": " << JsonNumber(fit[i].k50_vaf) << ", \"whiteness\": {\"lags\": " << wr.lags
         << ", \"samples\": " << wr.samples << ", \"bound\": " << JsonNumber(wr.bound)
         << ", \"fraction_inside\": " << JsonNumber(wr.fraction_inside)
         << ", \"ljung_box_q\": " << JsonNumber(wr.ljung_box_q) << ", \"chi2_95\": " << JsonNumber(wr.chi2_95)
         << ", \"white\": " << (wr.white ? "true" : "false") << "}}";
      first_json = false;
    }
    if (!a.plots.empty()) {
      EnsureDir(a.plots);
      const std::string p =
          a.plots + "/validation" + (bank.models.size() > 1 ? "_" + SafeName(m.outputs[0]) : "") + ".png";
      SavePredictionPlot(m, l.data, l.t, "one-step prediction on " + a.log, p);
      os << "wrote " << p << "\n";
    }
  }
  js << "\n  ],\n  \"all_white\": " << (all_white ? "true" : "false") << "\n}\n";
  os << "VAF = 100 (1 - var(y - y^) / var(y)); the first p + k samples of each horizon are skipped (observer "
        "start-up).\n";
  if (!a.json.empty()) {
    if (a.json == "-") {
      os << js.str();
    } else {
      std::ofstream f(a.json);
      if (!f) throw InputError("cannot write " + a.json);
      f << js.str();
      os << "wrote " << a.json << "\n";
    }
  }
  return 0;
}

}  // namespace

void RegisterIdentify(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd =
      app.add_subcommand("identify", "Identify a linear model and its observer (OKID + ERA) from one or more CSV logs");
  cmd->add_option("logs", args->logs, "CSV logs with a header and a uniform time column t; each is one experiment")
      ->required();
  cmd->add_option("--inputs", args->inputs, "comma-separated input columns")->required();
  cmd->add_option("--outputs", args->outputs, "comma-separated output columns")->required();
  cmd->add_option("--markov", args->markov, "number of observer Markov parameters p (default 20)");
  cmd->add_option("--order", args->order,
                  "model order N, or 'auto' (default: the smallest order within --order-tolerance of the best one-step "
                  "prediction error on the held-out last --holdout of every log)");
  CLI::Option* f = cmd->add_option("--from", args->from, "first time used from each log (s)");
  CLI::Option* t = cmd->add_option("--to", args->to, "last time used from each log (s)");
  cmd->add_flag("--per-output", args->per_output, "write a bank: one model per output, driven by all inputs");
  cmd->add_option(
      "--method", args->method,
      "okid (default) or arx: the ARX baseline of the seed paper's Table 5 (least squares, no realization)");
  cmd->add_option("--decimate", args->decimate,
                  "auto (default): a channel that holds its samples (its <group>_new flag, or runs of repeated "
                  "values) is identified at its own rate on its fresh rows; or keep every N-th row: N for all "
                  "outputs, or name:N,... per output with --per-output (the model's dt becomes N dt)");
  cmd->add_flag("--keep-poor-fit", args->keep_poor_fit,
                "write the model even if it predicts its own identification data worse than their mean (by default "
                "an error, exit 2)");
  cmd->add_option("--out", args->out, "model (or bank) YAML file to write")->required();
  cmd->add_option("--plots", args->plots, "directory for PNG plots");
  cmd->add_option("--realization", args->realization, "era (default) or era-dc");
  cmd->add_option("--observer-gain", args->observer_gain,
                  "combined (default: system and observer-gain Markov parameters realized by one Hankel matrix, "
                  "the gain columns weighted by the innovations' size), combined-unweighted, or separate (the "
                  "seed paper's G = pinv(O) [Yo], for comparison)");
  cmd->add_option("--holdout", args->holdout,
                  "--order auto: fraction of every log held out to score the candidate orders (default 0.25)");
  cmd->add_option("--order-tolerance", args->order_tolerance,
                  "--order auto: smallest order whose held-out score is within this fraction of the best (default "
                  "0.02)");
  cmd->add_option("--offset-window", args->offset_window,
                  "operating point = mean over the first S seconds of each log (default 0: mean over all data)");
  cmd->callback([args, f, t, &exit_code] {
    args->has_from = f->count() > 0;
    args->has_to = t->count() > 0;
    exit_code = RunIdentify(*args);
  });
}

void RegisterValidate(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "One-step, 10- and 50-step-ahead fit and residual whiteness of a model (or bank) on a log");
  cmd->add_option("model", args->model, "model or bank YAML file")->required();
  cmd->add_option("log", args->log, "CSV log not used for identification")->required();
  cmd->add_option("--plots", args->plots, "directory for PNG plots (measured vs one-step prediction)");
  cmd->add_option("--json", args->json, "write the results as JSON to this file ('-' = stdout)");
  CLI::Option* f = cmd->add_option("--from", args->from, "first time used (s)");
  CLI::Option* t = cmd->add_option("--to", args->to, "last time used (s)");
  cmd->add_option("--lags", args->lags, "lags of the whiteness test (default 25)");
  cmd->callback([args, f, t, &exit_code] {
    args->has_from = f->count() > 0;
    args->has_to = t->count() > 0;
    exit_code = RunValidate(*args);
  });
}

}  // namespace helisim::tools
