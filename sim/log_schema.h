#pragma once
/// \file
/// log.csv's schema: every column declared once, with its name, unit, meaning and how its value is
/// taken from the tick's signals (sim/signals.h). The loop's log stage writes rows from it; the
/// replay, the plots and the training export read columns back by the names declared here; the
/// column table of docs/file-formats.md is checked against it by a test.
///
/// Columns, in order: t; the inputs in force at t (u_col, u_lat, u_lon, u_ped); the true state (pos_,
/// vel_, roll, pitch, yaw, p, q, r, a1, b1, omega_rotor); the wind in force (wind_); every sensor
/// channel; the fresh flags (gps_new, mag_new, baro_new, sonar_new); the navigation estimate (est_);
/// fault_<channel> for every channel a fault of the scenario targets; with an fdi: section, per
/// residual channel res_<ch>, stat_<ch> (CUSUM, GLR) and alarm_<ch>, then fdi_envelope.

#include <string>
#include <vector>

#include "sensors/measurement.h"
#include "sim/log.h"
#include "sim/signals.h"

namespace helisim::fdi {
class FdiMonitor;
}

namespace helisim::sim {

struct Scenario;

/// The names of log.csv's columns, for every program that reads a log back.
namespace logcol {
inline constexpr const char* kTime = "t";
inline constexpr const char* kPosX = "pos_x";
inline constexpr const char* kPosY = "pos_y";
inline constexpr const char* kPosZ = "pos_z";
inline constexpr const char* kVelX = "vel_x";
inline constexpr const char* kVelY = "vel_y";
inline constexpr const char* kVelZ = "vel_z";
inline constexpr const char* kRoll = "roll";
inline constexpr const char* kPitch = "pitch";
inline constexpr const char* kYaw = "yaw";
inline constexpr const char* kP = "p";
inline constexpr const char* kQ = "q";
inline constexpr const char* kR = "r";
inline constexpr const char* kA1 = "a1";
inline constexpr const char* kB1 = "b1";
inline constexpr const char* kOmegaRotor = "omega_rotor";
inline constexpr const char* kWindX = "wind_x";
inline constexpr const char* kWindY = "wind_y";
inline constexpr const char* kWindZ = "wind_z";
inline constexpr const char* kEstRoll = "est_roll";
inline constexpr const char* kEstPitch = "est_pitch";
inline constexpr const char* kEstYaw = "est_yaw";
inline constexpr const char* kEstVelX = "est_vel_x";
inline constexpr const char* kEstVelY = "est_vel_y";
inline constexpr const char* kEstVelZ = "est_vel_z";
inline constexpr const char* kEstPosX = "est_pos_x";
inline constexpr const char* kEstPosY = "est_pos_y";
inline constexpr const char* kEstPosZ = "est_pos_z";
inline constexpr const char* kFdiEnvelope = "fdi_envelope";
inline constexpr const char* kRefPosX = "ref_pos_x";
inline constexpr const char* kRefPosY = "ref_pos_y";
inline constexpr const char* kRefPosZ = "ref_pos_z";
inline constexpr const char* kRefVelX = "ref_vel_x";
inline constexpr const char* kRefVelY = "ref_vel_y";
inline constexpr const char* kRefVelZ = "ref_vel_z";
inline constexpr const char* kRefYaw = "ref_yaw";
/// fault_<channel>: 1 where a fault is active on the channel.
std::string Fault(sensors::Channel c);
/// <group>_new: a fresh sample of the group arrived.
std::string Fresh(sensors::Group g);
/// res_<ch>, stat_<ch>, alarm_<ch> of an FDI residual channel ("gyro_x", "gyro_x.flat").
std::string Residual(const std::string& residual_channel);
std::string Statistic(const std::string& residual_channel);
std::string Alarm(const std::string& residual_channel);
}  // namespace logcol

/// One column of log.csv: its declaration and how the loop takes its value from the tick's signals.
struct LogField {
  LogColumn column;
  double (*value)(const TickSignals& s, int arg) = nullptr;
  int arg = 0;  ///< passed to value (a channel, a group, a residual index)
};

/// The fresh-flag groups, in column order.
inline constexpr sensors::Group kFreshGroups[] = {sensors::kGroupGps, sensors::kGroupMag, sensors::kGroupBaro,
                                                  sensors::kGroupSonar};

class LogSchema {
 public:
  /// The columns of the scenario's log.csv.
  explicit LogSchema(const Scenario& scenario);

  const std::vector<LogColumn>& columns() const { return columns_; }
  const std::vector<LogField>& fields() const { return fields_; }
  /// The row of the tick: row->size() == columns().size().
  void Fill(const TickSignals& s, std::vector<double>* row) const;

 private:
  std::vector<LogField> fields_;
  std::vector<LogColumn> columns_;
};

/// The columns every log.csv has, up to the navigation estimate (no fault labels, no FDI).
const std::vector<LogField>& BaseLogFields();

/// Declarations of columns shared with other writers of helisim-style logs (the FDI on a recorded
/// log): the same names, units and meanings as log.csv's.
LogColumn SensorColumn(sensors::Channel c);
LogColumn FaultColumn(sensors::Channel c);
/// Per residual channel res_, stat_ (with_statistic: CUSUM, GLR) and alarm_, then fdi_envelope.
void AppendFdiColumns(const std::vector<std::string>& residual_channels, bool with_statistic,
                      std::vector<LogColumn>* columns);
/// Those columns' values after monitor.Step() into row[*i ...], advancing *i; before the first Step()
/// the residuals and statistics are NaN and the alarms 0.
void WriteFdiValues(const fdi::FdiMonitor& monitor, bool with_statistic, std::vector<double>* row, size_t* i);

}  // namespace helisim::sim
