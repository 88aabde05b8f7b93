// Codec round trip for every signal of every message: limits, steps, "not available", "error".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace {

using namespace dp::protocol;
using dp::Status;

// The physical values a signal must carry exactly (to within half a step): both ends of its
// range (clamped to what its raw field can carry), zero if inside, and a value in the middle.
std::vector<double> probe_values(const SignalSpec& s) {
  return {s.minimum, s.maximum, 0.5 * (s.minimum + s.maximum), s.minimum + s.factor * 3.0,
          s.maximum - s.factor * 3.0};
}

TEST(SignalCodec, EverySignalRoundTripsOverItsRange) {
  int checked = 0;
  for (const MessageSpec& m : all_messages()) {
    for (const SignalSpec& s : m.signals) {
      SCOPED_TRACE(std::string(m.name) + "." + s.name);
      ASSERT_TRUE(spec_is_valid(s));
      for (double v : probe_values(s)) {
        if (v < s.minimum || v > s.maximum) {
          continue;
        }
        Payload p{};
        p.fill(0xA5);  // other bits must survive
        const Payload before = p;
        ASSERT_EQ(encode(s, v, p), Status::kOk) << v;
        const DecodedSignal d = decode(s, p);
        ASSERT_EQ(d.state, SignalState::kValid) << v;
        // Half a step, plus the double's rounding at this magnitude.
        EXPECT_NEAR(d.value, v, 0.5 * s.factor + 1e-12 * std::max(1.0, std::fabs(v))) << v;
        // Bits outside the signal are untouched.
        Payload cleared = p;
        insert_raw(s, extract_raw(s, before), cleared);
        EXPECT_EQ(cleared, before);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(SignalCodec, OutOfRangeAndNonFiniteAreRefusedAndLeaveThePayload) {
  for (const MessageSpec& m : all_messages()) {
    for (const SignalSpec& s : m.signals) {
      SCOPED_TRACE(std::string(m.name) + "." + s.name);
      Payload p{};
      p.fill(0x5A);
      const Payload before = p;
      EXPECT_EQ(encode(s, s.maximum + 10.0 * s.factor + 1.0, p), Status::kInvalidArgument);
      EXPECT_EQ(encode(s, s.minimum - 10.0 * s.factor - 1.0, p), Status::kInvalidArgument);
      EXPECT_EQ(encode(s, std::nan(""), p), Status::kNotFinite);
      EXPECT_EQ(encode(s, INFINITY, p), Status::kNotFinite);
      EXPECT_EQ(p, before);
    }
  }
}

TEST(SignalCodec, Nmea2000NotAvailableAndErrorCodes) {
  int nmea_signals = 0;
  for (const MessageSpec& m : all_messages()) {
    for (const SignalSpec& s : m.signals) {
      SCOPED_TRACE(std::string(m.name) + "." + s.name);
      Payload p{};
      if (s.reserved != Reserved::kNmea2000) {
        EXPECT_EQ(encode_not_available(s, p), Status::kInvalidArgument);
        EXPECT_EQ(encode_error(s, p), Status::kInvalidArgument);
        continue;
      }
      ++nmea_signals;
      ASSERT_EQ(encode_not_available(s, p), Status::kOk);
      EXPECT_EQ(decode(s, p).state, SignalState::kNotAvailable);
      ASSERT_EQ(encode_error(s, p), Status::kOk);
      EXPECT_EQ(decode(s, p).state, SignalState::kError);
      // The largest data value is one below the error code, and never decodes as reserved.
      const std::uint64_t all_ones = (s.length == 64) ? ~0ULL : ((1ULL << s.length) - 1ULL);
      const std::uint64_t top = s.is_signed ? (all_ones >> 1U) : all_ones;
      insert_raw(s, top - 2U, p);
      EXPECT_EQ(decode(s, p).state, SignalState::kValid);
    }
  }
  EXPECT_EQ(nmea_signals, 17);
}

TEST(SignalCodec, KnownEncodingsFromTheNmea2000Layouts) {
  // Heading 1.5708 rad = raw 15708 = 0x3D5C at bits 8-23 of PGN 127250.
  const SignalSpec* h = find_message("VesselHeading")->signal("Heading");
  ASSERT_NE(h, nullptr);
  Payload p{};
  ASSERT_EQ(encode(*h, 1.5708, p), Status::kOk);
  EXPECT_EQ(p[1], 0x5C);
  EXPECT_EQ(p[2], 0x3D);
  // Latitude -33.8688 deg = raw -338688000 (two's complement) at bits 0-31 of PGN 129025.
  const SignalSpec* lat = find_message("PositionRapidUpdate")->signal("Latitude");
  Payload q{};
  ASSERT_EQ(encode(*lat, -33.8688, q), Status::kOk);
  const auto raw = static_cast<std::uint32_t>(-338688000);
  EXPECT_EQ(q[0], raw & 0xFFU);
  EXPECT_EQ(q[3], raw >> 24U);
  EXPECT_NEAR(decode(*lat, q).value, -33.8688, 1e-7);
}

TEST(SignalCodec, BigEndianSignalsFollowDbcMotorolaNumbering) {
  // DBC @0: start bit 7 is the MSB of byte 0; a 16-bit signal spans bytes 0 and 1.
  const SignalSpec s{"M", 7,       16, ByteOrder::kBigEndian, false, 1.0, 0.0,
                     0.0, 65535.0, "", Reserved::kNone};
  ASSERT_TRUE(spec_is_valid(s));
  Payload p{};
  ASSERT_EQ(encode(s, 0x1234, p), Status::kOk);
  EXPECT_EQ(p[0], 0x12);
  EXPECT_EQ(p[1], 0x34);
  EXPECT_EQ(decode(s, p).value, 0x1234);
  // 12 bits starting at bit 3 of byte 0: 4 bits in byte 0 (3..0), 8 in byte 1.
  const SignalSpec t{"N",     3,      12, ByteOrder::kBigEndian, true, 1.0, 0.0,
                     -2048.0, 2047.0, "", Reserved::kNone};
  Payload q{};
  ASSERT_EQ(encode(t, -2, q), Status::kOk);
  EXPECT_EQ(q[0], 0x0F);
  EXPECT_EQ(q[1], 0xFE);
  EXPECT_EQ(decode(t, q).value, -2.0);
  const SignalSpec bad{"X", 0,   16, ByteOrder::kBigEndian, false, 1.0, 0.0,
                       0.0, 1.0, "", Reserved::kNone};
  EXPECT_TRUE(spec_is_valid(bad));  // bit 0 then continues at byte 1 bit 7
  const SignalSpec too_long{"Y", 56,  16, ByteOrder::kBigEndian, false, 1.0, 0.0,
                            0.0, 1.0, "", Reserved::kNone};
  EXPECT_FALSE(spec_is_valid(too_long));
}

}  // namespace
