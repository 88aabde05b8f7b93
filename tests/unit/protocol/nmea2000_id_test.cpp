#include <gtest/gtest.h>

#include "firmware/protocol/message_spec.hpp"

namespace {

using namespace dp::protocol;

TEST(Nmea2000Id, BroadcastPgnRoundTrip) {
  // 129025 Position Rapid Update, priority 2, source 0x17 (reference README / canboat).
  const std::uint32_t id = make_nmea2000_id(2, kPgnPositionRapid, 0x17);
  EXPECT_EQ(id, 0x09F80117U);
  const Nmea2000Id n = parse_nmea2000_id(id);
  EXPECT_EQ(n.priority, 2);
  EXPECT_EQ(n.pgn, kPgnPositionRapid);
  EXPECT_EQ(n.source, 0x17);
  EXPECT_EQ(n.destination, 0xFF);
}

TEST(Nmea2000Id, AddressedPgnTakesPsAsDestination) {
  // PF = 0xEA (< 240): ISO Request 59904 addressed to 0x23 from 0x01.
  const Nmea2000Id n = parse_nmea2000_id((6U << 26U) | (0xEAU << 16U) | (0x23U << 8U) | 0x01U);
  EXPECT_EQ(n.pgn, 59904U);
  EXPECT_EQ(n.destination, 0x23);
  EXPECT_EQ(n.source, 0x01);
}

TEST(MatchFrame, SensorFramesMatchByPgnWhateverPriorityAndSource) {
  for (const int src : {0x00, 0x01, 0x42, 0xFE}) {
    for (const int prio : {2, 3, 6}) {
      const MessageSpec* m =
          match_frame(make_nmea2000_id(static_cast<std::uint8_t>(prio), kPgnVesselHeading,
                                       static_cast<std::uint8_t>(src)),
                      true);
      ASSERT_NE(m, nullptr);
      EXPECT_STREQ(m->name, "VesselHeading");
    }
  }
  EXPECT_EQ(match_frame(make_nmea2000_id(2, 127245U /* rudder */, 1), true), nullptr);
}

TEST(MatchFrame, ControlFramesMatchExactly) {
  const MessageSpec* m = match_frame(kIdThrusterCommandBase + 3U, false);
  ASSERT_NE(m, nullptr);
  EXPECT_STREQ(m->name, "ThrusterCommand3");
  EXPECT_EQ(match_frame(0x555, false), nullptr);
  // The same number as an extended id is a different frame.
  EXPECT_EQ(match_frame(kIdOperatorCommand, true), nullptr);
}

}  // namespace
