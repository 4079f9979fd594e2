#include "sim/log_schema.h"

#include <cmath>

#include "dynamics/state.h"
#include "fdi/monitor.h"
#include "sim/run.h"
#include "sim/scenario.h"

namespace helisim::sim {

namespace logcol {
std::string Fault(sensors::Channel c) { return std::string("fault_") + sensors::ChannelName(c); }
std::string Fresh(sensors::Group g) { return std::string(sensors::GroupName(g)) + "_new"; }
std::string Residual(const std::string& ch) { return "res_" + ch; }
std::string Statistic(const std::string& ch) { return "stat_" + ch; }
std::string Alarm(const std::string& ch) { return "alarm_" + ch; }
}  // namespace logcol

namespace {

using S = TickSignals;

double Time(const S& s, int) { return s.t; }
double Input(const S& s, int i) { return dynamics::ControlAt(s.u_prev, i); }
double StateAt(const S& s, int index) { return s.x[index]; }
double VelocityW(const S& s, int j) { return s.v_W[j]; }
double EulerAngle(const S& s, int j) { return s.euler[j]; }
double WindW(const S& s, int j) { return s.wind_prev.v_W[j]; }
double Reading(const S& s, int c) { return s.readings.value[static_cast<size_t>(c)]; }
double FreshFlag(const S& s, int g) { return s.readings.fresh[static_cast<size_t>(g)] ? 1.0 : 0.0; }
double NavEuler(const S& s, int j) { return s.nav_euler[j]; }
double NavVelocity(const S& s, int j) { return s.nav.v_W[j]; }
double NavPosition(const S& s, int j) { return s.nav.p_W[j]; }
double RefPosition(const S& s, int j) { return s.ref.p_W[j]; }
double RefVelocity(const S& s, int j) { return s.ref.v_W[j]; }
double RefYaw(const S& s, int) { return s.ref.heading; }
double Label(const S& s, int c) { return s.labels[static_cast<size_t>(c)]; }
bool Stepped(const S& s) { return s.monitor && s.monitor->samples() > 0; }
double FdiResidual(const S& s, int r) { return Stepped(s) ? s.monitor->residual()[r] : std::nan(""); }
double FdiStatistic(const S& s, int r) { return Stepped(s) ? s.monitor->statistic()[r] : std::nan(""); }
double FdiAlarm(const S& s, int r) {
  return Stepped(s) ? static_cast<double>(s.monitor->alarm()[static_cast<size_t>(r)]) : 0.0;
}
double FdiEnvelope(const S& s, int) { return s.monitor && s.monitor->inside_envelope() ? 1.0 : 0.0; }

const char* const kResidualDoc = "FDI residual R_k (seed paper eq. 4.1) of the channel at t";
const char* const kStatisticDoc = "FDI detector statistic of the channel at t (compared with its threshold)";
const char* const kAlarmDoc = "FDI state of the channel at t: 0 none, 1 warning (outside the envelope), 2 alarm";
const char* const kEnvelopeDoc = "1 while the vehicle is inside the identification envelope";

std::vector<LogField> MakeBaseFields() {
  const char* const nav_doc = "navigation estimate at t (what the controller used)";
  std::vector<LogField> f = {
      {{logcol::kTime, "s", "time of the tick"}, Time},
      {{"u_col", "rad", "collective pitch in force at t (applied over the interval ending at t), saturated"}, Input, 0},
      {{"u_lat", "rad", "lateral cyclic in force at t, saturated (+ rolls right)"}, Input, 1},
      {{"u_lon", "rad", "longitudinal cyclic in force at t, saturated (+ pitches nose up)"}, Input, 2},
      {{"u_ped", "rad", "tail rotor pitch command in force at t, saturated"}, Input, 3},
      {{logcol::kPosX, "m", "true c.g. position, north (world NED)"}, StateAt, dynamics::kPosN},
      {{logcol::kPosY, "m", "true c.g. position, east (world NED)"}, StateAt, dynamics::kPosE},
      {{logcol::kPosZ, "m", "true c.g. position, down (world NED; altitude = -pos_z)"}, StateAt, dynamics::kPosD},
      {{logcol::kVelX, "m/s", "true velocity over ground, north (world NED)"}, VelocityW, 0},
      {{logcol::kVelY, "m/s", "true velocity over ground, east (world NED)"}, VelocityW, 1},
      {{logcol::kVelZ, "m/s", "true velocity over ground, down (world NED)"}, VelocityW, 2},
      {{logcol::kRoll, "rad", "true roll angle (ZYX Euler angles of body FRD in NED)"}, EulerAngle, 0},
      {{logcol::kPitch, "rad", "true pitch angle (+ nose up)"}, EulerAngle, 1},
      {{logcol::kYaw, "rad", "true yaw (heading) angle, (-pi, pi], 0 = north, + clockwise seen from above"},
       EulerAngle,
       2},
      {{logcol::kP, "rad/s", "true body roll rate (FRD)"}, StateAt, dynamics::kP},
      {{logcol::kQ, "rad/s", "true body pitch rate (FRD)"}, StateAt, dynamics::kQ},
      {{logcol::kR, "rad/s", "true body yaw rate (FRD)"}, StateAt, dynamics::kR},
      {{logcol::kA1, "rad", "longitudinal tip-path-plane flapping (+ disc tilted aft)"}, StateAt, dynamics::kA1},
      {{logcol::kB1, "rad", "lateral tip-path-plane flapping (+ disc tilted right)"}, StateAt, dynamics::kB1},
      {{logcol::kOmegaRotor, "rad/s", "main rotor speed"}, StateAt, dynamics::kOmega},
      {{logcol::kWindX, "m/s",
        "air-mass velocity at the vehicle, north (world NED), held over the interval ending at t"},
       WindW,
       0},
      {{logcol::kWindY, "m/s", "air-mass velocity at the vehicle, east (world NED)"}, WindW, 1},
      {{logcol::kWindZ, "m/s", "air-mass velocity at the vehicle, down (world NED)"}, WindW, 2},
  };
  for (int c = 0; c < sensors::kNumChannels; ++c)
    f.push_back({SensorColumn(static_cast<sensors::Channel>(c)), Reading, c});
  for (sensors::Group g : kFreshGroups)
    f.push_back({{logcol::Fresh(g), "0/1", "a fresh sample arrived at t"}, FreshFlag, g});
  f.push_back({{logcol::kEstRoll, "rad", nav_doc}, NavEuler, 0});
  f.push_back({{logcol::kEstPitch, "rad", nav_doc}, NavEuler, 1});
  f.push_back({{logcol::kEstYaw, "rad", nav_doc}, NavEuler, 2});
  f.push_back({{logcol::kEstVelX, "m/s", nav_doc}, NavVelocity, 0});
  f.push_back({{logcol::kEstVelY, "m/s", nav_doc}, NavVelocity, 1});
  f.push_back({{logcol::kEstVelZ, "m/s", nav_doc}, NavVelocity, 2});
  f.push_back({{logcol::kEstPosX, "m", nav_doc}, NavPosition, 0});
  f.push_back({{logcol::kEstPosY, "m", nav_doc}, NavPosition, 1});
  f.push_back({{logcol::kEstPosZ, "m", nav_doc}, NavPosition, 2});
  return f;
}

}  // namespace

const std::vector<LogField>& BaseLogFields() {
  static const std::vector<LogField> fields = MakeBaseFields();
  return fields;
}

LogColumn SensorColumn(sensors::Channel c) {
  return {sensors::ChannelName(c), sensors::ChannelUnit(c), "sensor reading held by the flight software at t"};
}

LogColumn FaultColumn(sensors::Channel c) {
  return {logcol::Fault(c), "0/1", "1 where a fault is active on the channel at t"};
}

void AppendFdiColumns(const std::vector<std::string>& residual_channels, bool with_statistic,
                      std::vector<LogColumn>* columns) {
  for (const auto& ch : residual_channels) {
    columns->push_back({logcol::Residual(ch), "-", kResidualDoc});
    if (with_statistic) columns->push_back({logcol::Statistic(ch), "-", kStatisticDoc});
    columns->push_back({logcol::Alarm(ch), "0/1/2", kAlarmDoc});
  }
  columns->push_back({logcol::kFdiEnvelope, "0/1", kEnvelopeDoc});
}

void WriteFdiValues(const fdi::FdiMonitor& monitor, bool with_statistic, std::vector<double>* row, size_t* i) {
  const bool have = monitor.samples() > 0;
  for (size_t r = 0; r < monitor.residual_channels().size(); ++r) {
    const auto e = static_cast<Eigen::Index>(r);
    (*row)[(*i)++] = have ? monitor.residual()[e] : std::nan("");
    if (with_statistic) (*row)[(*i)++] = have ? monitor.statistic()[e] : std::nan("");
    (*row)[(*i)++] = have ? static_cast<double>(monitor.alarm()[r]) : 0.0;
  }
  (*row)[(*i)++] = monitor.inside_envelope() ? 1.0 : 0.0;
}

LogSchema::LogSchema(const Scenario& s) {
  fields_ = BaseLogFields();
  for (int c : FaultyChannels(s)) fields_.push_back({FaultColumn(static_cast<sensors::Channel>(c)), Label, c});
  if (s.moving_reference()) {  // a hover's log keeps its columns
    const char* const doc = "the reference trajectory at t (sim/reference.h)";
    fields_.push_back({{logcol::kRefPosX, "m", doc}, RefPosition, 0});
    fields_.push_back({{logcol::kRefPosY, "m", doc}, RefPosition, 1});
    fields_.push_back({{logcol::kRefPosZ, "m", doc}, RefPosition, 2});
    fields_.push_back({{logcol::kRefVelX, "m/s", doc}, RefVelocity, 0});
    fields_.push_back({{logcol::kRefVelY, "m/s", doc}, RefVelocity, 1});
    fields_.push_back({{logcol::kRefVelZ, "m/s", doc}, RefVelocity, 2});
    fields_.push_back({{logcol::kRefYaw, "rad", doc}, RefYaw, 0});
  }
  if (s.fdi.enabled) {
    const bool with_statistic = s.fdi.monitor.detector.type != fdi::DetectorType::kThreshold;
    const std::vector<std::string> residuals = fdi::ResidualChannels(s.fdi.bank, s.fdi.monitor);
    for (size_t r = 0; r < residuals.size(); ++r) {
      const int i = static_cast<int>(r);
      fields_.push_back({{logcol::Residual(residuals[r]), "-", kResidualDoc}, FdiResidual, i});
      if (with_statistic) fields_.push_back({{logcol::Statistic(residuals[r]), "-", kStatisticDoc}, FdiStatistic, i});
      fields_.push_back({{logcol::Alarm(residuals[r]), "0/1/2", kAlarmDoc}, FdiAlarm, i});
    }
    fields_.push_back({{logcol::kFdiEnvelope, "0/1", kEnvelopeDoc}, FdiEnvelope});
  }
  columns_.reserve(fields_.size());
  for (const auto& f : fields_) columns_.push_back(f.column);
}

void LogSchema::Fill(const TickSignals& s, std::vector<double>* row) const {
  for (size_t i = 0; i < fields_.size(); ++i) (*row)[i] = fields_[i].value(s, fields_[i].arg);
}

}  // namespace helisim::sim
