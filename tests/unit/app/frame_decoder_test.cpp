// Frames accepted, filtered and rejected as specified: every rejected frame has its counter.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/app/frame_encoder.hpp"
#include "firmware/protocol/fast_packet.hpp"
#include "firmware/protocol/gnss_position_data.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {

using namespace dp::app;
using dp::kNsPerMs;
using dp::Status;
using dp::hal::CanRxFrame;
using dp::protocol::Bus;

constexpr std::uint8_t kGnssA = 0x11, kGnssB = 0x12, kGyroA = 0x21, kMru = 0x31, kWind = 0x41;

DecoderConfig config() {
  DecoderConfig c;
  c.sources[kGnssDevice] = {kGnssA, kGnssB, kNoSource};
  c.sources[kGyroDevice] = {kGyroA, kNoSource, kNoSource};
  c.sources[kMruDevice][0] = kMru;
  c.sources[kWindDevice][0] = kWind;
  c.thruster_count = 3;
  c.e2e_timeout_ns = 300 * kNsPerMs;
  return c;
}

CanRxFrame nmea(const char* msg, std::uint8_t source,
                std::initializer_list<std::pair<const char*, double>> values, dp::TimeNs t) {
  const auto* m = dp::protocol::find_message(msg);
  CanRxFrame rx;
  rx.frame.id =
      dp::protocol::make_nmea2000_id(2, dp::protocol::parse_nmea2000_id(m->id).pgn, source);
  rx.frame.extended = true;
  rx.frame.dlc = 8;
  rx.frame.data.fill(0xFF);  // reserved bits and unset fields: "not available"
  for (auto [name, v] : values) {
    EXPECT_EQ(dp::protocol::encode(*m->signal(name), v, rx.frame.data), Status::kOk) << name;
  }
  rx.timestamp_ns = t;
  return rx;
}

class DecoderTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(dec.init(config()), Status::kOk); }
  FrameDecoder dec;
  Inputs in;
};

TEST_F(DecoderTest, RedundantGnssAreToldApartBySourceAddress) {
  ASSERT_EQ(dec.decode(
                nmea("PositionRapidUpdate", kGnssA, {{"Latitude", 63.4}, {"Longitude", 10.4}}, 100),
                Bus::kSensor, in),
            Status::kOk);
  ASSERT_EQ(dec.decode(
                nmea("PositionRapidUpdate", kGnssB, {{"Latitude", 63.5}, {"Longitude", 10.5}}, 200),
                Bus::kSensor, in),
            Status::kOk);
  EXPECT_NEAR(in.position[0].value.latitude_deg, 63.4, 1e-7);
  EXPECT_NEAR(in.position[1].value.longitude_deg, 10.5, 1e-7);
  EXPECT_EQ(in.position[1].received_ns, 200);
  EXPECT_TRUE(in.position[0].fresh);
  EXPECT_FALSE(in.position[2].ever());
  // An unconfigured source is dropped and counted.
  EXPECT_EQ(
      dec.decode(nmea("PositionRapidUpdate", 0x77, {{"Latitude", 1.0}, {"Longitude", 1.0}}, 300),
                 Bus::kSensor, in),
      Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().unknown_source.value(), 1U);
}

TEST_F(DecoderTest, NotAvailableAndErrorFieldsAreNotZeros) {
  // Heading left at 0xFFFF: not available.
  EXPECT_EQ(dec.decode(nmea("VesselHeading", kGyroA, {{"Reference", 0}}, 100), Bus::kSensor, in),
            Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().not_available.value(), 1U);
  EXPECT_FALSE(in.heading[0].ever());
  CanRxFrame err = nmea("VesselHeading", kGyroA, {{"Reference", 0}}, 100);
  ASSERT_EQ(dp::protocol::encode_error(
                *dp::protocol::find_message("VesselHeading")->signal("Heading"), err.frame.data),
            Status::kOk);
  EXPECT_EQ(dec.decode(err, Bus::kSensor, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().field_error.value(), 1U);
  ASSERT_EQ(dec.decode(nmea("VesselHeading", kGyroA, {{"Heading", 1.0}, {"Reference", 0}}, 100),
                       Bus::kSensor, in),
            Status::kOk);
  EXPECT_NEAR(in.heading[0].value.heading_rad, 1.0, 1e-4);
  EXPECT_FALSE(in.heading[0].value.magnetic);
}

TEST_F(DecoderTest, AttitudeRateAndWindFromTheirSources) {
  ASSERT_EQ(
      dec.decode(nmea("Attitude", kMru, {{"Roll", 0.05}, {"Pitch", -0.02}}, 1), Bus::kSensor, in),
      Status::kOk);
  EXPECT_NEAR(in.attitude.value.roll_rad, 0.05, 1e-4);
  ASSERT_EQ(dec.decode(nmea("RateOfTurn", kGyroA, {{"Rate", -0.01}}, 2), Bus::kSensor, in),
            Status::kOk);
  EXPECT_NEAR(in.rate_of_turn[0].value.rate_rad_s, -0.01, 1e-7);
  ASSERT_EQ(dec.decode(nmea("WindData", kWind,
                            {{"WindSpeed", 10.0}, {"WindAngle", 1.5}, {"Reference", 2}}, 3),
                       Bus::kSensor, in),
            Status::kOk);
  EXPECT_EQ(in.wind.value.reference, WindReference::kApparent);
  EXPECT_EQ(
      dec.decode(nmea("Attitude", kGyroA, {{"Roll", 0.0}, {"Pitch", 0.0}}, 4), Bus::kSensor, in),
      Status::kInvalidArgument);
}

TEST_F(DecoderTest, UnknownWrongBusAndWrongLengthFramesAreCounted) {
  CanRxFrame rx;
  rx.frame.id = 0x555;
  rx.frame.dlc = 8;
  EXPECT_EQ(dec.decode(rx, Bus::kControl, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().unknown_id.value(), 1U);
  // A sensor PGN arriving on the control bus.
  EXPECT_EQ(
      dec.decode(nmea("Attitude", kMru, {{"Roll", 0.0}, {"Pitch", 0.0}}, 1), Bus::kControl, in),
      Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().wrong_bus.value(), 1U);
  CanRxFrame short_frame = nmea("Attitude", kMru, {{"Roll", 0.0}, {"Pitch", 0.0}}, 1);
  short_frame.frame.dlc = 6;
  EXPECT_EQ(dec.decode(short_frame, Bus::kSensor, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().wrong_length.value(), 1U);
  EXPECT_EQ(dec.counters().frames.value(), 3U);
}

// Builds thruster feedback frames like a drive would (E2E-protected).
class Drive {
 public:
  explicit Drive(std::size_t k)
      : k_(k), tx_(static_cast<std::uint16_t>(dp::protocol::kIdThrusterFeedbackBase + k)) {}
  CanRxFrame frame(double thrust, dp::TimeNs t) {
    const auto* m = dp::protocol::match_frame(
        dp::protocol::kIdThrusterFeedbackBase + static_cast<std::uint32_t>(k_), false);
    CanRxFrame rx;
    rx.frame.id = m->id;
    rx.frame.dlc = 8;
    EXPECT_EQ(dp::protocol::encode(*m->signal("Ready"), 1, rx.frame.data), Status::kOk);
    EXPECT_EQ(dp::protocol::encode(*m->signal("ThrustRatio"), thrust, rx.frame.data), Status::kOk);
    EXPECT_EQ(tx_.protect(rx.frame.data, 8), Status::kOk);
    rx.timestamp_ns = t;
    return rx;
  }

 private:
  std::size_t k_;
  dp::protocol::E2eSender tx_;
};

TEST_F(DecoderTest, ThrusterFeedbackIsUsedOnlyWhileItsSourceIsValid) {
  Drive d1(1);
  // First frame synchronises only.
  EXPECT_EQ(dec.decode(d1.frame(0.5, 100 * kNsPerMs), Bus::kControl, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().e2e_not_yet_valid.value(), 1U);
  EXPECT_FALSE(in.thruster[1].ever());
  ASSERT_EQ(dec.decode(d1.frame(0.5, 200 * kNsPerMs), Bus::kControl, in), Status::kOk);
  EXPECT_NEAR(in.thruster[1].value.thrust_ratio, 0.5, 1e-4);
  EXPECT_TRUE(in.thruster[1].value.ready);
  // A corrupted frame is refused and the last good value stays.
  CanRxFrame bad = d1.frame(-0.9, 300 * kNsPerMs);
  bad.frame.data[3] ^= 0x40;
  EXPECT_EQ(dec.decode(bad, Bus::kControl, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().e2e_rejected.value(), 1U);
  EXPECT_NEAR(in.thruster[1].value.thrust_ratio, 0.5, 1e-4);
  // Silence times the source out.
  dec.poll(900 * kNsPerMs);
  EXPECT_FALSE(dec.thruster_e2e(1).valid());
  // Feedback for thruster 5 when only 3 are configured.
  Drive d5(5);
  EXPECT_EQ(dec.decode(d5.frame(0.1, 1), Bus::kControl, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().unexpected_thruster.value(), 1U);
}

TEST_F(DecoderTest, OwnFramesEchoedBackAreNotForUs) {
  FrameEncoder enc;
  CanRxFrame rx;
  ASSERT_EQ(enc.thruster_command(0, ThrusterCommand{true, 0.3, 0.0}, rx.frame), Status::kOk);
  EXPECT_EQ(dec.decode(rx, Bus::kControl, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().not_for_us.value(), 1U);
}

TEST_F(DecoderTest, DecodingAllocatesNothing) {
  Drive d0(0);
  const auto pos =
      nmea("PositionRapidUpdate", kGnssA, {{"Latitude", 63.4}, {"Longitude", 10.4}}, 1);
  const dp::test::AllocationWindow window;
  for (int i = 0; i < 1000; ++i) {
    (void)dec.decode(pos, Bus::kSensor, in);
    (void)dec.decode(d0.frame(0.2, i * 100 * kNsPerMs), Bus::kControl, in);
    dec.poll(i * 100 * kNsPerMs);
  }
  EXPECT_EQ(window.allocations(), 0U);
}

TEST(DecoderConfig, DuplicateSourcesAndTooManyThrustersAreRefused) {
  FrameDecoder dec;
  DecoderConfig c = config();
  c.sources[kGnssDevice] = {kGnssA, kGnssA, kNoSource};
  EXPECT_EQ(dec.init(c), Status::kInvalidArgument);
  c = config();
  c.thruster_count = 9;
  EXPECT_EQ(dec.init(c), Status::kInvalidArgument);
  Inputs in;
  EXPECT_EQ(dec.decode(CanRxFrame{}, Bus::kSensor, in), Status::kNotInitialised);
}

}  // namespace

// Issue 14: PGN 129029 (a fast packet) from a GNSS unit becomes that unit's fix quality; from an
// unknown source it is counted; a lost frame loses the packet, not a part of it.
namespace {

std::array<std::uint8_t, 43> gnss_position_data(std::uint8_t method, double hdop) {
  std::array<std::uint8_t, 43> d{};
  d.fill(0xFFU);
  d[0] = 1U;
  d[31] = static_cast<std::uint8_t>(method << 4U);
  d[32] = 0xFCU;
  d[33] = 12U;
  const auto h = static_cast<std::uint16_t>(std::lround(hdop * 100.0));
  d[34] = static_cast<std::uint8_t>(h & 0xFFU);
  d[35] = static_cast<std::uint8_t>(h >> 8U);
  d[42] = 0U;
  return d;
}

Status send_packet(FrameDecoder& dec, Inputs& in, std::uint8_t source,
                   const std::array<std::uint8_t, 43>& d, dp::TimeNs t, int skip = -1) {
  dp::protocol::FastPacketFrames fr{};
  const std::size_t n = dp::protocol::split_fast_packet(2U, d.data(), d.size(), fr);
  Status last = Status::kOk;
  for (std::size_t k = 0; k < n; ++k) {
    if (static_cast<int>(k) == skip) continue;
    CanRxFrame rx;
    rx.frame = fr[k];
    rx.frame.id = dp::protocol::make_nmea2000_id(3, dp::protocol::kPgnGnssPositionData, source);
    rx.frame.extended = true;
    rx.timestamp_ns = t;
    last = dec.decode(rx, Bus::kSensor, in);
  }
  return last;
}

}  // namespace

TEST_F(DecoderTest, GnssPositionDataGivesTheUnitsFixQuality) {
  ASSERT_EQ(send_packet(dec, in, kGnssB, gnss_position_data(4U, 0.8), 1000), Status::kOk);
  EXPECT_FALSE(in.gnss_quality[0].ever());
  ASSERT_TRUE(in.gnss_quality[1].fresh);
  EXPECT_EQ(in.gnss_quality[1].value.method, 4U);  // RTK fixed
  EXPECT_TRUE(in.gnss_quality[1].value.hdop_valid);
  EXPECT_NEAR(in.gnss_quality[1].value.hdop, 0.8, 1e-12);
  EXPECT_EQ(in.gnss_quality[1].value.satellites, 12U);
  EXPECT_EQ(dec.counters().gnss_quality.value(), 1U);
  // Unknown source: every frame counted, nothing taken.
  EXPECT_EQ(send_packet(dec, in, 0x55, gnss_position_data(1U, 1.0), 2000),
            Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().unknown_source.value(), 7U);
  // Frame 3 lost: no packet, the drop counted by the reassembler.
  EXPECT_EQ(send_packet(dec, in, kGnssA, gnss_position_data(1U, 1.0), 3000, 3),
            Status::kInvalidArgument);
  EXPECT_FALSE(in.gnss_quality[0].ever());
  EXPECT_EQ(dec.fast_packets().counters().out_of_order.value(), 1U);
  EXPECT_EQ(dec.counters().gnss_quality.value(), 1U);
}
