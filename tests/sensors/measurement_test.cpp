// The shared channel layout: names, units, groups and target resolution.

#include "sensors/measurement.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace helisim::sensors {
namespace {

TEST(MeasurementTest, NamesAreTheLogColumnsAndRoundTrip) {
  const char* expected[] = {"gyro_x", "gyro_y", "gyro_z", "acc_x",  "acc_y",  "acc_z",  "mag_x", "mag_y", "mag_z",
                            "gps_x",  "gps_y",  "gps_z",  "gps_vx", "gps_vy", "gps_vz", "sonar", "rpm",   "baro_alt"};
  ASSERT_EQ(kNumChannels, 18);
  for (int c = 0; c < kNumChannels; ++c) {
    const auto ch = static_cast<Channel>(c);
    EXPECT_STREQ(ChannelName(ch), expected[c]);
    ASSERT_TRUE(ParseChannel(expected[c]).has_value());
    EXPECT_EQ(*ParseChannel(expected[c]), ch);
  }
  EXPECT_FALSE(ParseChannel("gyro_w").has_value());
  EXPECT_FALSE(ParseChannel("Gyro_x").has_value());
  EXPECT_STREQ(ChannelUnit(kMagY), "uT");
  EXPECT_STREQ(ChannelUnit(kAccZ), "m/s^2");
  EXPECT_STREQ(ChannelUnit(kRpm), "rad/s");
  EXPECT_STREQ(ChannelUnit(kBaroAlt), "m");
}

TEST(MeasurementTest, GroupsPartitionTheChannels) {
  std::set<int> seen;
  for (int g = 0; g < kNumGroups; ++g) {
    const auto grp = static_cast<Group>(g);
    EXPECT_EQ(*ParseGroup(GroupName(grp)), grp);
    for (Channel c : ChannelsOfGroup(grp)) {
      EXPECT_EQ(GroupOf(c), grp);
      EXPECT_TRUE(seen.insert(c).second);
    }
  }
  EXPECT_EQ(static_cast<int>(seen.size()), kNumChannels);
  EXPECT_EQ(ChannelsOfGroup(kGroupGps).size(), 6u);
  EXPECT_STREQ(GroupName(kGroupBaro), "baro");
}

TEST(MeasurementTest, ResolveTarget) {
  EXPECT_EQ(ResolveTarget("gyro_z"), std::vector<Channel>{kGyroZ});
  EXPECT_EQ(ResolveTarget("gyro"), (std::vector<Channel>{kGyroX, kGyroY, kGyroZ}));
  EXPECT_EQ(ResolveTarget("gps").size(), 6u);
  EXPECT_EQ(ResolveTarget("gps_pos"), (std::vector<Channel>{kGpsX, kGpsY, kGpsZ}));
  EXPECT_EQ(ResolveTarget("gps_vel"), (std::vector<Channel>{kGpsVx, kGpsVy, kGpsVz}));
  EXPECT_EQ(ResolveTarget("baro"), std::vector<Channel>{kBaroAlt});
  EXPECT_TRUE(ResolveTarget("lidar").empty());
  EXPECT_TRUE(ResolveTarget("").empty());
}

}  // namespace
}  // namespace helisim::sensors
