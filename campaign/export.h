#pragma once
/// \file
/// Labelled training data from a campaign (`--export-training DIR2`).
///
/// Per run, DIR2/runs/run_<run, 6 digits>.csv: `t`, the inputs in force (u_col, u_lat, u_lon,
/// u_ped), every sensor reading the flight software held (gyro_x ... ), the fresh flags
/// (<group>_new), one label per sensor channel (label_<channel>: 1 where a fault is active on it at
/// t, else 0) and, when the campaign asks (outputs.residuals), the FDI residuals res_<channel>.
/// A file appears complete or not at all (written beside, renamed when the run ends).
///
/// At the end, DIR2/training.h5 (HDF5, built one run at a time from those files):
/// | dataset           | shape / type                | content                                       |
/// |-------------------|-----------------------------|-----------------------------------------------|
/// | time              | [S] float64                 | s, t of sample k (k / control_rate)           |
/// | inputs            | [R, S, 4] float64           | u_col, u_lat, u_lon, u_ped (rad); NaN if absent |
/// | sensors           | [R, S, C] float64           | readings; NaN where the run had ended          |
/// | fresh             | [R, S, G] uint8             | <group>_new flags                              |
/// | labels            | [R, S, C] uint8             | 1 where a fault is active on the channel       |
/// | residuals         | [R, S, Q] float64           | res_<channel> (only with outputs.residuals)    |
/// | mask              | [R, S] uint8                | 1 where the sample exists (0 after an early end) |
/// | input_names, sensor_names, sensor_units, fresh_names, residual_names | [n] strings |  |
/// | run, seed         | [R] int64 / uint64          | run number and seed (rows of runs.csv)        |
/// | method, case, fault_channel, status | [R] strings | from runs.csv                            |
/// | detection_time_s  | [R] float64                 | from runs.csv (-1 none)                        |
/// Root attributes: campaign (name), format_version (1), control_rate (Hz).

#include <cstdio>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "sim/log.h"

namespace helisim::campaign {

/// A LogSink that writes the training columns of a run to `path` (via path + ".part").
class TrainingCsvWriter final : public sim::LogSink {
 public:
  TrainingCsvWriter(const std::string& path, bool residuals);
  ~TrainingCsvWriter() override;
  void Begin(const std::vector<sim::LogColumn>& columns) override;
  void Row(const std::vector<double>& values) override;
  void End() override;
  /// Renames the finished file into place. Throws OutputError.
  void Commit();
  /// Removes the partial file.
  void Discard();

 private:
  std::string path_;
  bool residuals_;
  std::FILE* file_ = nullptr;
  std::vector<int> source_;  // per output column: the log column index, -1 = label 0
  std::string buffer_;
};

/// The training CSV columns for a log with these columns (names only).
std::vector<std::string> TrainingColumns(const std::vector<sim::LogColumn>& log_columns, bool residuals);

/// Builds training_dir/training.h5 from training_dir/runs/*.csv and out_dir/runs.csv. Memory: one
/// run at a time. Returns the path. Throws OutputError.
std::string BuildTrainingHdf5(const Campaign& campaign, const std::string& out_dir, const std::string& training_dir);

}  // namespace helisim::campaign
