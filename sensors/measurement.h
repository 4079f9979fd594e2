#pragma once
/// \file
/// The flat measurement layout shared by the whole project: one index per sensor channel (the log
/// column names), the sensor groups (one fresh flag each), and the readings the flight software
/// holds at every control tick.
///
/// | channel              | unit | meaning                                                          |
/// |----------------------|------|------------------------------------------------------------------|
/// | gyro_x, gyro_y, gyro_z | rad/s | angular rate w_WB in the IMU sensor frame S                    |
/// | acc_x, acc_y, acc_z  | m/s^2 | specific force at the IMU, sensor frame S (level at rest: z = -g) |
/// | mag_x, mag_y, mag_z  | uT (microtesla) | magnetic flux density in the magnetometer frame       |
/// | gps_x, gps_y, gps_z  | m    | DGPS antenna position, local NED (W)                              |
/// | gps_vx, gps_vy, gps_vz | m/s | DGPS antenna velocity, local NED (W)                            |
/// | sonar                | m    | slant range along the body +z axis (down) to the terrain          |
/// | rpm                  | rad/s | main rotor speed (despite the historical name: rad/s, not rev/min) |
/// | baro_alt             | m    | barometric altitude above the start point (up positive)           |
///
/// Groups (one sampling rate, one fresh flag each): gyro, acc, mag, gps (the six gps channels),
/// sonar, rpm, baro. Fault targets may also name the aliases gps_pos (gps_x..z) and gps_vel
/// (gps_vx..vz).

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace helisim::sensors {

enum Channel : int {
  kGyroX = 0,
  kGyroY,
  kGyroZ,
  kAccX,
  kAccY,
  kAccZ,
  kMagX,
  kMagY,
  kMagZ,
  kGpsX,
  kGpsY,
  kGpsZ,
  kGpsVx,
  kGpsVy,
  kGpsVz,
  kSonar,
  kRpm,
  kBaroAlt,
  kNumChannels
};

/// Sensor groups: the channels of a group are sampled together and share one fresh flag.
enum Group : int { kGroupGyro = 0, kGroupAcc, kGroupMag, kGroupGps, kGroupSonar, kGroupRpm, kGroupBaro, kNumGroups };

/// "gyro_x", ..., "baro_alt" (the log column names).
const char* ChannelName(Channel c);
/// Unit of a channel as written in logs and docs ("rad/s", "m/s^2", "uT", "m", "m/s").
const char* ChannelUnit(Channel c);
/// Exact, case-sensitive inverse of ChannelName; nullopt for anything else.
std::optional<Channel> ParseChannel(std::string_view name);

/// "gyro", "acc", "mag", "gps", "sonar", "rpm", "baro". The log's fresh columns are
/// GroupName(g) + "_new" (gps_new, mag_new, baro_new, sonar_new, ...).
const char* GroupName(Group g);
std::optional<Group> ParseGroup(std::string_view name);
/// The group a channel belongs to.
Group GroupOf(Channel c);
/// The channels of a group, in channel order.
std::vector<Channel> ChannelsOfGroup(Group g);

/// Resolves a fault or noise target: a channel name ("gyro_z") gives that channel; a group name
/// ("gyro", "gps") its channels; the aliases "gps_pos" and "gps_vel" the three position or velocity
/// channels. Empty for an unknown name.
std::vector<Channel> ResolveTarget(std::string_view name);

/// Comma-separated list of every valid target (channels, groups, aliases), for error messages.
const char* KnownTargetsText();

/// What the flight software holds at one control tick: the latest sample of every channel (a
/// slower sensor holds its last sample) and, per group, whether a fresh sample arrived this tick.
struct Readings {
  std::array<double, kNumChannels> value{};  ///< units: see the channel table above
  std::array<bool, kNumGroups> fresh{};      ///< per group: a new sample arrived at this tick
};

}  // namespace helisim::sensors
