// NMEA 2000 fast packets and PGN 129029 (issue 14). The PGN 129029 vector is a real receiver's
// packet (canboat/canboatjs test data for pgn 129029: src 3, 2017-04-15 14:57:56.895,
// 39.0700875 N 76.4640319 W, GPS+SBAS, DGNSS fix, 18 satellites, HDOP 0.65).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>

#include "firmware/protocol/fast_packet.hpp"
#include "firmware/protocol/gnss_position_data.hpp"

namespace dp::protocol {
namespace {

constexpr std::array<std::uint8_t, 43> kCanboat129029{
    0x9b, 0x77, 0x43, 0x36, 0xf6, 0x1c, 0x20, 0x00, 0x2e, 0xcf, 0x33, 0x60, 0x0c, 0x6c, 0x05,
    0xff, 0x49, 0x10, 0x5d, 0xae, 0x73, 0x63, 0xf5, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
    0x7f, 0x23, 0xfc, 0x12, 0x41, 0x00, 0xff, 0x7f, 0xff, 0xff, 0xff, 0x7f, 0x00};

hal::CanRxFrame at(const hal::CanFrame& f, TimeNs t) {
  hal::CanRxFrame rx{};
  rx.frame = f;
  rx.timestamp_ns = t;
  return rx;
}

FastPacketFrames frames_of(std::uint8_t sequence, std::size_t& n) {
  FastPacketFrames fr{};
  n = split_fast_packet(sequence, kCanboat129029.data(), kCanboat129029.size(), fr);
  return fr;
}

TEST(FastPacket, SplitsAndReassemblesTheReceiversPacket) {
  std::size_t n = 0;
  const FastPacketFrames fr = frames_of(5U, n);
  ASSERT_EQ(n, 7U);  // 6 + 6 x 7 >= 43
  EXPECT_EQ(fr[0].data[0], 5U << 5U);
  EXPECT_EQ(fr[0].data[1], 43U);
  EXPECT_EQ(fr[6].data[0], (5U << 5U) | 6U);
  EXPECT_EQ(fr[6].data[2], 0x00U);  // 43 = 6 + 5 x 7 + 2: the last two bytes, then padding
  EXPECT_EQ(fr[6].data[3], 0xFFU);
  FastPacketAssembler a;
  ASSERT_EQ(a.init(750 * kNsPerMs), Status::kOk);
  FastPacket p{};
  for (std::size_t k = 0; k + 1 < n; ++k) {
    ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[k], 0), p), Status::kWouldBlock);
  }
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[n - 1], 0), p), Status::kOk);
  EXPECT_EQ(p.length, 43U);
  EXPECT_EQ(p.source, 3U);
  EXPECT_TRUE(std::equal(kCanboat129029.begin(), kCanboat129029.end(), p.data.begin()));
  EXPECT_EQ(a.counters().completed.value(), 1U);
  EXPECT_EQ(a.in_progress(), 0U);

  GnssPositionData d{};
  ASSERT_EQ(decode_gnss_position_data(p, d), Status::kOk);
  EXPECT_EQ(d.sid, 155U);
  ASSERT_TRUE(d.position_valid);
  EXPECT_NEAR(d.latitude_deg, 39.0700875, 1e-7);
  EXPECT_NEAR(d.longitude_deg, -76.4640319, 1e-7);
  EXPECT_EQ(d.gnss_type, 3U);  // GPS+SBAS/WAAS
  EXPECT_EQ(d.method, GnssMethod::kDgnss);
  EXPECT_STREQ(to_string(d.method), "dgnss");
  EXPECT_EQ(d.integrity, 0U);
  ASSERT_TRUE(d.satellites_valid);
  EXPECT_EQ(d.satellites, 18U);
  ASSERT_TRUE(d.hdop_valid);
  EXPECT_NEAR(d.hdop, 0.65, 1e-12);
  EXPECT_FALSE(d.pdop_valid);  // 0x7fff: not available
  EXPECT_EQ(d.reference_stations, 0U);
}

// The encoder writes what the decoder reads: the receiver's packet from its decoded fields and
// its date and time (2017-04-15 = day 17271, 14:57:56.895) is the same 43 bytes, latitude and
// longitude aside (1e-16 deg is finer than a double carries: equal to 1e-9 deg).
TEST(GnssPositionData, EncoderWritesTheLayoutTheDecoderReads) {
  FastPacket p{};
  p.pgn = kPgnGnssPositionData;
  p.length = kCanboat129029.size();
  std::copy(kCanboat129029.begin(), kCanboat129029.end(), p.data.begin());
  GnssPositionData d{};
  ASSERT_EQ(decode_gnss_position_data(p, d), Status::kOk);
  // The fix's date and time, decoded (frame age, issue 13).
  EXPECT_TRUE(d.time_valid);
  EXPECT_EQ(d.days_since_1970, 17271U);
  EXPECT_NEAR(d.seconds_of_day, 53876.895, 1e-4);
  std::array<std::uint8_t, kGnssPositionDataFixedBytes> out{};
  ASSERT_EQ(encode_gnss_position_data(d, GnssFixTime{17271U, 53876.895}, out), Status::kOk);
  for (std::size_t b = 0; b < out.size(); ++b) {
    if (b >= 7U && b < 23U) continue;  // latitude, longitude
    EXPECT_EQ(out[b], kCanboat129029[b]) << "byte " << b;
  }
  FastPacket back = p;
  std::copy(out.begin(), out.end(), back.data.begin());
  GnssPositionData e{};
  ASSERT_EQ(decode_gnss_position_data(back, e), Status::kOk);
  EXPECT_NEAR(e.latitude_deg, d.latitude_deg, 1e-9);
  EXPECT_NEAR(e.longitude_deg, d.longitude_deg, 1e-9);
  // Not available stays not available; nonsense is refused.
  d.hdop_valid = false;
  d.satellites_valid = false;
  d.position_valid = false;
  ASSERT_EQ(encode_gnss_position_data(d, GnssFixTime{}, out), Status::kOk);
  std::copy(out.begin(), out.end(), back.data.begin());
  ASSERT_EQ(decode_gnss_position_data(back, e), Status::kOk);
  EXPECT_FALSE(e.hdop_valid);
  EXPECT_FALSE(e.satellites_valid);
  EXPECT_FALSE(e.position_valid);
  // A time "not available" (0xFFFFFFFF) is no time.
  std::fill(back.data.begin() + 3, back.data.begin() + 7, std::uint8_t{0xFFU});
  ASSERT_EQ(decode_gnss_position_data(back, e), Status::kOk);
  EXPECT_FALSE(e.time_valid);
  EXPECT_EQ(encode_gnss_position_data(d, GnssFixTime{0U, 86400.0}, out), Status::kInvalidArgument);
  d.position_valid = true;
  d.latitude_deg = 91.0;
  EXPECT_EQ(encode_gnss_position_data(d, GnssFixTime{}, out), Status::kInvalidArgument);
}

TEST(FastPacket, TwoSourcesInterleavedAreKeptApart) {
  std::size_t n = 0;
  const FastPacketFrames a3 = frames_of(1U, n);
  const FastPacketFrames a4 = frames_of(2U, n);
  FastPacketAssembler a;
  ASSERT_EQ(a.init(750 * kNsPerMs), Status::kOk);
  FastPacket p{};
  int done = 0;
  for (std::size_t k = 0; k < n; ++k) {
    done += a.on_frame(kPgnGnssPositionData, 3U, at(a3[k], 0), p) == Status::kOk ? 1 : 0;
    done += a.on_frame(kPgnGnssPositionData, 4U, at(a4[k], 0), p) == Status::kOk ? 1 : 0;
  }
  EXPECT_EQ(done, 2);
  EXPECT_EQ(a.counters().completed.value(), 2U);
}

TEST(FastPacket, ALostOrForeignFrameDropsThePacket) {
  std::size_t n = 0;
  const FastPacketFrames fr = frames_of(3U, n);
  const FastPacketFrames other = frames_of(4U, n);
  FastPacketAssembler a;
  ASSERT_EQ(a.init(750 * kNsPerMs), Status::kOk);
  FastPacket p{};
  // Frame 2 lost: frame 3 is out of order, the rest have no packet.
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[0], 0), p), Status::kWouldBlock);
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[1], 0), p), Status::kWouldBlock);
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[3], 0), p), Status::kInvalidArgument);
  EXPECT_EQ(a.counters().out_of_order.value(), 1U);
  for (std::size_t k = 4; k < n; ++k) {
    EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[k], 0), p), Status::kInvalidArgument);
  }
  EXPECT_EQ(a.counters().not_started.value(), n - 4U);
  // A frame of another packet (sequence id) in the middle.
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[0], 0), p), Status::kWouldBlock);
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(other[1], 0), p), Status::kInvalidArgument);
  EXPECT_EQ(a.counters().wrong_sequence.value(), 1U);
  // A new frame 0 while one is unfinished: restarted, and the new one completes.
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[0], 0), p), Status::kWouldBlock);
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(other[0], 0), p), Status::kWouldBlock);
  EXPECT_EQ(a.counters().restarted.value(), 1U);
  Status last = Status::kWouldBlock;
  for (std::size_t k = 1; k < n; ++k) {
    last = a.on_frame(kPgnGnssPositionData, 3U, at(other[k], 0), p);
  }
  EXPECT_EQ(last, Status::kOk);
  EXPECT_EQ(a.counters().completed.value(), 1U);  // never a partial one
}

TEST(FastPacket, TimeoutLengthAndSlotsAreCounted) {
  std::size_t n = 0;
  const FastPacketFrames fr = frames_of(0U, n);
  FastPacketAssembler a;
  EXPECT_EQ(a.init(0), Status::kInvalidArgument);
  FastPacket p{};
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[0], 0), p), Status::kNotInitialised);
  ASSERT_EQ(a.init(750 * kNsPerMs), Status::kOk);
  // The rest of the packet comes 800 ms after its first frame: dropped.
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[0], 0), p), Status::kWouldBlock);
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[1], 800 * kNsPerMs), p),
            Status::kInvalidArgument);
  EXPECT_EQ(a.counters().timed_out.value(), 1U);
  // poll() drops a stale one too.
  ASSERT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(fr[0], kNsPerS), p), Status::kWouldBlock);
  a.poll(2 * kNsPerS);
  EXPECT_EQ(a.counters().timed_out.value(), 2U);
  EXPECT_EQ(a.in_progress(), 0U);
  // Length 0 and 224.
  hal::CanFrame bad = fr[0];
  bad.data[1] = 0U;
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(bad, 0), p), Status::kInvalidArgument);
  bad.data[1] = 224U;
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 3U, at(bad, 0), p), Status::kInvalidArgument);
  EXPECT_EQ(a.counters().bad_length.value(), 2U);
  // Nine streams at once: the ninth has no slot.
  for (std::uint8_t src = 10U; src < 10U + kFastPacketSlots; ++src) {
    ASSERT_EQ(a.on_frame(kPgnGnssPositionData, src, at(fr[0], 3 * kNsPerS), p),
              Status::kWouldBlock);
  }
  EXPECT_EQ(a.on_frame(kPgnGnssPositionData, 99U, at(fr[0], 3 * kNsPerS), p),
            Status::kInvalidArgument);
  EXPECT_EQ(a.counters().no_slot.value(), 1U);
  // A short frame in the middle leaves a gap: dropped, not delivered shifted.
  FastPacketAssembler b;
  ASSERT_EQ(b.init(750 * kNsPerMs), Status::kOk);
  ASSERT_EQ(b.on_frame(kPgnGnssPositionData, 3U, at(fr[0], 0), p), Status::kWouldBlock);
  hal::CanFrame shorter = fr[1];
  shorter.dlc = 4U;
  EXPECT_EQ(b.on_frame(kPgnGnssPositionData, 3U, at(shorter, 0), p), Status::kInvalidArgument);
  EXPECT_EQ(b.counters().short_frame.value(), 1U);
}

TEST(GnssPositionData, RefusesWhatIsNotAWholePacket) {
  FastPacket p{};
  p.pgn = kPgnGnssPositionData;
  p.length = kCanboat129029.size();
  std::copy(kCanboat129029.begin(), kCanboat129029.end(), p.data.begin());
  GnssPositionData d{};
  ASSERT_EQ(decode_gnss_position_data(p, d), Status::kOk);
  FastPacket other = p;
  other.pgn = 129025U;
  EXPECT_EQ(decode_gnss_position_data(other, d), Status::kInvalidArgument);
  FastPacket shorter = p;
  shorter.length = 42U;
  EXPECT_EQ(decode_gnss_position_data(shorter, d), Status::kInvalidArgument);
  FastPacket stations = p;
  stations.data[42] = 2U;  // two reference stations announced, none in the packet
  EXPECT_EQ(decode_gnss_position_data(stations, d), Status::kInvalidArgument);
  stations.length = 51U;
  EXPECT_EQ(decode_gnss_position_data(stations, d), Status::kOk);
  EXPECT_EQ(d.reference_stations, 2U);
  FastPacket unknown = p;
  for (std::size_t i = 7; i < 23; ++i) unknown.data[i] = 0xFFU;
  unknown.data[14] = 0x7FU;  // latitude and longitude "not available"
  unknown.data[22] = 0x7FU;
  unknown.data[31] = 0xF3U;  // method not available
  ASSERT_EQ(decode_gnss_position_data(unknown, d), Status::kOk);
  EXPECT_FALSE(d.position_valid);
  EXPECT_EQ(d.method, GnssMethod::kNotAvailable);
}

}  // namespace
}  // namespace dp::protocol
