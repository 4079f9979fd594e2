#include "sensors/measurement.h"

namespace helisim::sensors {
namespace {

constexpr std::array<const char*, kNumChannels> kChannelNames = {
    "gyro_x", "gyro_y", "gyro_z", "acc_x",  "acc_y",  "acc_z",  "mag_x", "mag_y", "mag_z",
    "gps_x",  "gps_y",  "gps_z",  "gps_vx", "gps_vy", "gps_vz", "sonar", "rpm",   "baro_alt"};

constexpr std::array<const char*, kNumChannels> kChannelUnits = {"rad/s", "rad/s", "rad/s", "m/s^2", "m/s^2", "m/s^2",
                                                                 "uT",    "uT",    "uT",    "m",     "m",     "m",
                                                                 "m/s",   "m/s",   "m/s",   "m",     "rad/s", "m"};

constexpr std::array<Group, kNumChannels> kChannelGroup = {
    kGroupGyro, kGroupGyro, kGroupGyro, kGroupAcc, kGroupAcc, kGroupAcc, kGroupMag,   kGroupMag, kGroupMag,
    kGroupGps,  kGroupGps,  kGroupGps,  kGroupGps, kGroupGps, kGroupGps, kGroupSonar, kGroupRpm, kGroupBaro};

constexpr std::array<const char*, kNumGroups> kGroupNames = {"gyro", "acc", "mag", "gps", "sonar", "rpm", "baro"};

}  // namespace

const char* ChannelName(Channel c) { return (c >= 0 && c < kNumChannels) ? kChannelNames[c] : "?"; }
const char* ChannelUnit(Channel c) { return (c >= 0 && c < kNumChannels) ? kChannelUnits[c] : "?"; }

std::optional<Channel> ParseChannel(std::string_view name) {
  for (int c = 0; c < kNumChannels; ++c) {
    if (name == kChannelNames[c]) return static_cast<Channel>(c);
  }
  return std::nullopt;
}

const char* GroupName(Group g) { return (g >= 0 && g < kNumGroups) ? kGroupNames[g] : "?"; }

std::optional<Group> ParseGroup(std::string_view name) {
  for (int g = 0; g < kNumGroups; ++g) {
    if (name == kGroupNames[g]) return static_cast<Group>(g);
  }
  return std::nullopt;
}

Group GroupOf(Channel c) { return kChannelGroup[c]; }

std::vector<Channel> ChannelsOfGroup(Group g) {
  std::vector<Channel> out;
  for (int c = 0; c < kNumChannels; ++c) {
    if (kChannelGroup[c] == g) out.push_back(static_cast<Channel>(c));
  }
  return out;
}

std::vector<Channel> ResolveTarget(std::string_view name) {
  if (auto c = ParseChannel(name)) return {*c};
  if (auto g = ParseGroup(name)) return ChannelsOfGroup(*g);
  if (name == "gps_pos") return {kGpsX, kGpsY, kGpsZ};
  if (name == "gps_vel") return {kGpsVx, kGpsVy, kGpsVz};
  return {};
}

const char* KnownTargetsText() {
  return "gyro_x, gyro_y, gyro_z, acc_x, acc_y, acc_z, mag_x, mag_y, mag_z, gps_x, gps_y, gps_z, "
         "gps_vx, gps_vy, gps_vz, sonar, rpm, baro_alt; groups gyro, acc, mag, gps, gps_pos, gps_vel, "
         "sonar, rpm, baro";
}

}  // namespace helisim::sensors
