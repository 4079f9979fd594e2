#include "campaign/replay.h"

#include <chrono>
#include <cmath>

#include "fdi/errors.h"
#include "logs/errors.h"
#include "sim/errors.h"
#include "sim/fdi_outcome.h"
#include "sim/log_schema.h"

namespace helisim::campaign {

LogFdiResult RunFdiOnLog(const logs::LogTable& log, const fdi::Bank& bank, const fdi::MonitorConfig& config,
                         const LogFdiOptions& o) {
  LogFdiResult res;
  const logs::RowRange rows = log.SelectTime(o.from_s, o.to_s);
  res.dt = log.CheckUniformTime(rows);
  const Eigen::MatrixXd t = log.Columns({sim::logcol::kTime}, rows);
  // the envelope's source decides the monitor's configuration, so it is looked at first
  Eigen::MatrixXd E;
  namespace col = sim::logcol;
  if (log.Has(col::kEstVelX) && log.Has(col::kEstRoll)) {
    E = log.Columns({col::kEstVelX, col::kEstVelY, col::kEstVelZ, col::kEstPitch, col::kEstRoll}, rows);
    res.envelope_source = "navigation estimate";
  } else if (log.Has(col::kVelX) && log.Has(col::kRoll)) {
    E = log.Columns({col::kVelX, col::kVelY, col::kVelZ, col::kPitch, col::kRoll}, rows);
    res.envelope_source = "true state";
  } else {
    res.envelope_source = "none (the log has neither est_vel_*/est_roll/est_pitch nor vel_*/roll/pitch)";
  }
  fdi::MonitorConfig cfg = config;
  if (E.size() == 0) cfg.envelope.enabled = false;
  fdi::FdiMonitor monitor(bank, cfg, res.dt);
  res.residual_channels = monitor.residual_channels();
  const Eigen::MatrixXd U = log.Columns(monitor.input_names(), rows);
  res.t_first = t(0, 0);
  res.t_last = t(0, t.cols() - 1);

  // the channels the log records (others read NaN; a fault on one of them is an error)
  sensors::Readings base;
  std::vector<int> present;
  for (int c = 0; c < sensors::kNumChannels; ++c) {
    base.value[c] = std::nan("");
    if (log.Has(sensors::ChannelName(static_cast<sensors::Channel>(c)))) present.push_back(c);
  }
  for (size_t i = 0; i < o.inject.size(); ++i)
    for (sensors::Channel c : sensors::ResolveTarget(o.inject[i].target))
      if (!log.Has(sensors::ChannelName(c)))
        throw sim::ScenarioError(log.origin() + ": faults[" + std::to_string(i) + "] targets " +
                                 sensors::ChannelName(c) + ", which the log does not record");
  std::vector<std::string> present_names;
  for (int c : present) present_names.push_back(sensors::ChannelName(static_cast<sensors::Channel>(c)));
  const Eigen::MatrixXd Y = log.Columns(present_names, rows);  // NaN in a recorded channel is an error here
  std::vector<int> out_index;                                  // monitor output j -> row of Y
  for (const auto& name : monitor.output_names()) {
    int r = -1;
    for (size_t i = 0; i < present_names.size(); ++i)
      if (present_names[i] == name) r = static_cast<int>(i);
    if (r < 0) log.ColumnIndex(name);  // throws MissingColumnError listing the columns
    out_index.push_back(r);
  }
  struct Fresh {
    sensors::Group group;
    Eigen::RowVectorXd flags;
  };
  std::vector<Fresh> fresh;
  for (sensors::Group g : {sensors::kGroupGps, sensors::kGroupMag, sensors::kGroupBaro, sensors::kGroupSonar}) {
    const std::string name = sim::logcol::Fresh(g);
    if (log.Has(name)) fresh.push_back({g, log.Columns({name}, rows).row(0)});
  }

  sensors::FaultInjector injector(o.inject, res.dt, o.seed);
  const std::vector<int> faulty = sim::FaultyChannels(o.inject);
  const bool stat_cols = cfg.detector.type != fdi::DetectorType::kThreshold;
  // the columns of log.csv it shares, as log.csv declares them (sim/log_schema.h)
  std::vector<sim::LogColumn> cols = {{sim::logcol::kTime, "s", "time of the sample (the log's t)"}};
  for (const auto& n : monitor.input_names())
    cols.push_back({n, "", "input in force when the row's samples were taken"});
  for (int c : present) cols.push_back(sim::SensorColumn(static_cast<sensors::Channel>(c)));
  for (int c : faulty) cols.push_back(sim::FaultColumn(static_cast<sensors::Channel>(c)));
  sim::AppendFdiColumns(res.residual_channels, stat_cols, &cols);
  if (o.log) o.log->Begin(cols);
  std::vector<double> row(cols.size());

  if (o.calibrator) {
    if (o.calibrator->channels() != res.residual_channels)
      throw fdi::OptionError("the calibrator's channels differ from the monitor's residual channels");
    o.calibrator->BeginRun();
  }
  sim::FdiTrace trace;
  std::array<uint8_t, sensors::kNumChannels> labels{};
  Eigen::VectorXd y(static_cast<Eigen::Index>(out_index.size()));
  const auto wall0 = std::chrono::steady_clock::now();
  for (Eigen::Index k = 0; k < U.cols(); ++k) {
    const double tk = t(0, k);
    sensors::Readings rd = base;
    for (size_t i = 0; i < present.size(); ++i) rd.value[present[i]] = Y(static_cast<Eigen::Index>(i), k);
    for (int g = 0; g < sensors::kNumGroups; ++g) rd.fresh[g] = true;
    for (const auto& f : fresh) rd.fresh[f.group] = f.flags[k] != 0.0;
    injector.Apply(static_cast<long>(k), tk, &rd, &labels);
    for (size_t j = 0; j < out_index.size(); ++j) y[static_cast<Eigen::Index>(j)] = rd.value[present[out_index[j]]];
    const fdi::EnvelopeSample env =
        E.size() ? fdi::MakeEnvelopeSample(E(0, k), E(1, k), E(2, k), E(3, k), E(4, k)) : fdi::EnvelopeSample{};
    const fdi::StepStatus status = monitor.Step(U.col(k), y, env);
    if (status != fdi::StepStatus::kOk) {
      // the log's columns were checked finite when read: what is left is a fault's doing
      const int j = monitor.counters().last_rejection_index;
      const std::string where = log.origin() + ":" + std::to_string(log.LineOf(rows.begin + k)) + ": ";
      if (status == fdi::StepStatus::kRejectedNonFiniteOutput)
        throw logs::NonFiniteError(where + "column " + monitor.output_names()[static_cast<size_t>(j)] +
                                   " is not finite after the injected faults");
      throw logs::NonFiniteError(where + "the monitor rejected the sample (" + fdi::StepStatusName(status) + ")");
    }
    if (o.calibrator) o.calibrator->Add(monitor.persistent_statistic(), monitor.residual());
    sim::TakeMonitorEvents(&monitor, tk, &res.events);
    trace.Record(monitor, labels);
    if (o.log) {
      size_t i = 0;
      row[i++] = tk;
      for (Eigen::Index j = 0; j < U.rows(); ++j) row[i++] = U(j, k);
      for (int c : present) row[i++] = rd.value[c];
      for (int c : faulty) row[i++] = labels[c];
      sim::WriteFdiValues(monitor, stat_cols, &row, &i);
      o.log->Row(row);
    }
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.samples = static_cast<long>(U.cols());
  if (o.log) o.log->End();
  if (o.calibrator) o.calibrator->EndRun();
  for (const auto& e : injector.events()) res.events.push_back({e.t, e.kind, e.channel, e.detail});
  std::stable_sort(res.events.begin(), res.events.end(),
                   [](const sim::RunEvent& a, const sim::RunEvent& b) { return a.t < b.t; });
  trace.Outcomes(o.inject, res.t_first, res.dt, res.t_last, &res.faults, &res.false_alarms);
  return res;
}

}  // namespace helisim::campaign
