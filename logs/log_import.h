#pragma once
/// \file
/// Import of real autopilot logs (PX4 ULog, or a folder of per-topic CSV files as the ALFA dataset
/// ships them) into helisim's CSV log format (read by LogTable).
///
/// A *map* (YAML, scenarios/maps/*.yaml) says which topic field becomes which helisim channel, with
/// scale, offset, sign and frame conversion:
///   value = scale * raw + offset   (sign folded into scale: `sign: -1` multiplies scale by -1),
/// vectors converted between frames after scaling (body FLU -> FRD: (x, -y, -z); world ENU -> NED:
/// (y, x, -z)), latitude/longitude/altitude converted to local NED metres about the first valid fix
/// (tangent plane, WGS-84 radii of curvature at the first fix: N = (lat - lat0) (R_M + h0),
/// E = (lon - lon0) (R_N + h0) cos(lat0), D = -(h - h0)), static pressure to ISA altitude
/// (h = 44330.77 (1 - (p / 101325 Pa)^0.190263) m).
///
/// The resampler is causal: on a uniform grid t_k = t_0 + k / rate, every channel holds the last
/// sample with timestamp <= t_k (never a later one); `<group>_new` = 1 when the group received a
/// sample in (t_{k-1}, t_k]. t_0 is the first instant at which every mapped group has a sample (or
/// the --from time if later); the grid ends at the earliest last sample over the groups (or --to).
/// Columns: `t` (s from the first row), `t_log` (s from the log start time: the ULog header start
/// time, for a CSV folder the earliest `%time` of its files), the channels, the flags, label columns
/// (0/1, latched from the first matching sample on) and `airborne` (0/1).

#include <array>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "logs/errors.h"
#include "logs/ulog.h"

namespace helisim::logs {

/// A map file is malformed (file:line:col and the key path in the message; read by common/yaml.h).
struct LogMapError : InputError {
  using InputError::InputError;
};

/// One scalar channel: column `name` = scale * field + offset (after `transform`).
struct MapChannel {
  std::string name;
  std::string field;
  double scale = 1.0;
  double offset = 0.0;
  /// "" or "pressure_to_altitude" (raw value first scaled to Pa, then ISA altitude in m, up).
  std::string transform;
};

/// Source frame of a 3-vector.
enum class VectorFrame { kSame, kFluToFrd, kEnuToNed };

/// A 3-vector: the three fields (x, y, z of the source frame) scaled, then converted to the target.
struct MapVector {
  std::array<std::string, 3> names;   ///< target columns (x, y, z in FRD or NED)
  std::array<std::string, 3> fields;  ///< source fields (x, y, z in the source frame)
  double scale = 1.0;
  VectorFrame frame = VectorFrame::kSame;
};

/// Latitude/longitude/altitude -> local NED position (m) about the first valid fix.
struct MapGeodetic {
  std::array<std::string, 3> names{{"gps_x", "gps_y", "gps_z"}};
  std::string lat, lon, alt;  ///< fields
  double deg_scale = 1.0;     ///< raw * deg_scale = degrees (1e-7 for PX4 int32 lat/lon)
  double alt_scale = 1.0;     ///< raw * alt_scale = metres (1e-3 for PX4 int32 alt in mm)
};

/// A group of channels from one topic; its freshness flag column is `<group>_new` (when `flag`).
struct MapGroup {
  std::string group;
  std::vector<std::string> topics;  ///< alternatives: the first present in the log is used
  int instance = 0;                 ///< multi_id of a multi-instance ULog topic
  bool flag = false;
  bool optional = false;  ///< a missing topic does not rule the map out (the group is left out)
  std::vector<MapChannel> channels;
  std::vector<MapVector> vectors;
  std::optional<MapGeodetic> geodetic;
  std::string valid_field;  ///< samples with valid_field < valid_min are ignored ("": none)
  double valid_min = 0.0;
};

/// A ground-truth label column: 0 before, 1 from the first sample where field == equals on.
struct MapLabel {
  std::string name;
  std::vector<std::string> topics;
  std::string field;
  double equals = 1.0;
};

/// A state from a topic field: true while field == equals (or != equals when `negate`).
struct MapState {
  std::vector<std::string> topics;
  std::string field;
  double equals = 0.0;
  bool negate = false;
};

/// How airborne segments are found: the land detector if present; otherwise armed AND altitude above
/// ground by a margin; otherwise whichever of the two is present.
struct AirborneSpec {
  std::optional<MapState> airborne_when;  ///< e.g. vehicle_land_detected.landed == 0
  std::optional<MapState> armed;          ///< e.g. vehicle_status.arming_state == 2
  std::optional<MapState> altitude;       ///< topic/field of an altitude (equals unused)
  double altitude_scale = 1.0;            ///< raw * scale = altitude up (m) (-1 for NED z)
  double margin_m = 1.0;                  ///< above ground by more than this
  bool ground_is_zero = false;            ///< ground = 0 (a home-relative frame), else the first sample
};

/// A whole map.
struct LogMap {
  std::string name;
  std::string origin;  ///< file it came from
  std::string description;
  int priority = 0;                          ///< auto-selection tries higher priorities first
  std::string source = "ulog";               ///< "ulog" or "csv_folder"
  std::vector<std::string> requires_topics;  ///< topics that must have data for the map to fit (`requires:`)
  std::string rate_group;                    ///< group whose mean rate sets the default grid rate (an IMU group)
  std::vector<MapGroup> groups;
  std::vector<MapLabel> labels;
  AirborneSpec airborne;
};

/// Parses a map from YAML text (`origin` names it in errors). Throws LogMapError.
LogMap ParseLogMap(const std::string& yaml_text, const std::string& origin);
/// Reads a map file. Throws LogMapError.
LogMap ReadLogMap(const std::string& path);
/// Reads every *.yaml in a folder, sorted by priority (highest first), then name.
std::vector<LogMap> ReadLogMapDir(const std::string& dir);

/// Reads a log: a ULog file, or a folder of per-topic CSV files (ALFA). Keeps the series of every
/// topic mentioned by one of `maps` (all topics of a CSV folder). CSV folder: each `*.csv` is a topic
/// named by its file name without the prefix common to all files and the extension (e.g.
/// `mavros-imu-data_raw`); the first column `%time` (ns, the recorder's receive clock) is the time of
/// every row, stored in us; other cells are parsed as numbers (non-numeric cells become NaN); rows with
/// a wrong field count are skipped and reported (offset = line number). t_log origin
/// (summary.header.start_time_us) = the earliest `%time` of all files. Throws LogFormatError when
/// nothing usable is left.
ulog::ULogContents ReadLog(const std::string& path, const std::vector<LogMap>& maps);
/// Reads a folder of per-topic CSV files (see ReadLog).
ulog::ULogContents ReadCsvFolder(const std::string& dir);

/// Why a map does or does not fit a log: empty when it fits, else the first missing topic/field.
std::string MapMismatch(const LogMap& map, const ulog::ULogContents& log);
/// The first of `maps` (in order) that fits `log` and has the log's source kind; throws InputError
/// listing each map and why it does not fit.
const LogMap& SelectMap(const std::vector<LogMap>& maps, const ulog::ULogContents& log, bool csv_folder);

/// An airborne segment, in s from the log start (t_log).
struct Segment {
  double from_s = 0.0;
  double to_s = 0.0;
};

/// Airborne segments of a log from `spec` (see AirborneSpec); `method` receives what was used.
std::vector<Segment> DetectAirborne(const ulog::ULogContents& log, const AirborneSpec& spec,
                                    std::string* method = nullptr);

/// Options of Resample.
struct ImportOptions {
  std::optional<double>
      rate_hz;  ///< grid rate (Hz); default: the rate group's mean rate, rounded down to 1/2/2.5/4/5 x 10^k
  std::optional<double> from_s;  ///< first grid time, s from the log start (t_log)
  std::optional<double> to_s;    ///< last grid time, s from the log start (t_log)
};

/// Result of an import: columns of equal length.
struct ImportedLog {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  ///< columns[j][k]
  double rate_hz = 0.0;
  std::string map_name;
  std::vector<Segment> airborne;
  std::string airborne_method;
  std::vector<std::string> notes;  ///< which topic each group used, omitted groups/labels
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  /// Column by name (InputError if absent).
  const std::vector<double>& Column(const std::string& name) const;
};

/// Rounds a measured rate (Hz) down to the largest of {1, 2, 2.5, 4, 5} x 10^k <= 1.05 * rate.
double NiceRate(double rate_hz);

/// Resamples `log` through `map` onto a uniform grid (see the file comment). Throws InputError when a
/// required group is missing or no instant has data for every group.
ImportedLog Resample(const ulog::ULogContents& log, const LogMap& map, const ImportOptions& options);

/// Writes the CSV (header row, then rows; shortest round-trip number format).
void WriteImportCsv(const ImportedLog& log, std::ostream& out);

}  // namespace helisim::logs
