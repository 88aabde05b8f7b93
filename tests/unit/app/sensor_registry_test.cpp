// The sensor registry (issue 19): the built-in table is valid and matches the DBC; a new PGN
// added through a table of its own reaches the config reader, the kernel filters and the
// decoder with no other change; broken tables are refused.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/app/sensor_registry.hpp"
#include "firmware/programs/dpfw_config.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace {

using namespace dp::app;
using dp::Status;
using dp::hal::CanRxFrame;
using dp::protocol::Bus;
using dp::protocol::MessageSpec;
using dp::protocol::SignalSpec;

// ---- the example: a proprietary heading PGN, as a third heading reference ----
// Layout after canboat (docs/canboat.json), PGN 65359 "Seatalk: Pilot Heading" (Raymarine):
// manufacturer code 11 bits, reserved 2, industry code 3, SID 8, heading true and magnetic
// 16 bits each at 1e-4 rad, reserved 8. Only the test uses it.
constexpr std::uint32_t kPgnPilotHeading = 65359U;
constexpr auto kLe = dp::protocol::ByteOrder::kLittleEndian;
constexpr auto kNa = dp::protocol::Reserved::kNmea2000;
constexpr std::array kPilotHeadingSignals{
    SignalSpec{"ManufacturerCode", 0, 11, kLe, false, 1.0, 0.0, 0.0, 2046.0, "", kNa},
    SignalSpec{"IndustryCode", 13, 3, kLe, false, 1.0, 0.0, 0.0, 7.0, "", kNa},
    SignalSpec{"Sid", 16, 8, kLe, false, 1.0, 0.0, 0.0, 253.0, "", kNa},
    SignalSpec{"HeadingTrue", 24, 16, kLe, false, 1e-4, 0.0, 0.0, 6.5532, "rad", kNa},
    SignalSpec{"HeadingMagnetic", 40, 16, kLe, false, 1e-4, 0.0, 0.0, 6.5532, "rad", kNa},
};
const MessageSpec kPilotHeadingLayout{"SeatalkPilotHeading",
                                      dp::protocol::make_nmea2000_id(0U, kPgnPilotHeading, 0U),
                                      true,
                                      8,
                                      Bus::kSensor,
                                      false,
                                      100,
                                      kPilotHeadingSignals};

constexpr std::size_t kPilotSlot = 2U;  // the pilot's heading is the third heading reference

bool decode_pilot_heading(FieldReader& f, std::size_t /*unit*/, dp::TimeNs t, Inputs& in) noexcept {
  HeadingSample h{};
  if (!f.read("HeadingTrue", h.heading_rad)) {
    return false;
  }
  in.heading[kPilotSlot].set(h, t);
  return true;
}

// The built-in rows plus one device and one message: all it takes.
struct ExtendedRegistry {
  std::vector<SensorDevice> devices;
  std::vector<SensorMessage> messages;
  SensorRegistry registry{};
  std::size_t pilot_device{0U};
  ExtendedRegistry() {
    const SensorRegistry& b = builtin_sensor_registry();
    devices.assign(b.devices.begin(), b.devices.end());
    messages.assign(b.messages.begin(), b.messages.end());
    pilot_device = devices.size();
    devices.push_back(SensorDevice{"pilot_heading_source", 1U});
    messages.push_back(
        SensorMessage{kPgnPilotHeading, pilot_device, decode_pilot_heading, &kPilotHeadingLayout});
    registry = SensorRegistry{devices, messages};
  }
};

CanRxFrame frame(const MessageSpec& m, std::uint8_t priority, std::uint8_t source,
                 std::initializer_list<std::pair<const char*, double>> values, dp::TimeNs t) {
  CanRxFrame rx;
  rx.frame.id =
      dp::protocol::make_nmea2000_id(priority, dp::protocol::parse_nmea2000_id(m.id).pgn, source);
  rx.frame.extended = true;
  rx.frame.dlc = 8;
  rx.frame.data.fill(0xFF);
  for (auto [name, v] : values) {
    EXPECT_EQ(dp::protocol::encode(*m.signal(name), v, rx.frame.data), Status::kOk) << name;
  }
  rx.timestamp_ns = t;
  return rx;
}

dp::Status parse(const std::string& text, const SensorRegistry& sensors,
                 dp::programs::DpfwConfig& c, dp::programs::ErrorText& e) {
  if (dp::programs::default_dpfw_config(c) != Status::kOk ||
      dp::vessel::default_vessel_node_config(c.node) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  c.node.decoder.sensors = &sensors;
  return dp::programs::parse_dpfw_config(text.data(), text.size(), c, e);
}

bool accepts(const SensorFilter& f, std::uint32_t id) {
  return (id & f.mask) == f.id;
}

TEST(SensorRegistryTest, BuiltinTableIsValidAndEveryRowHasItsDbcMessage) {
  const SensorRegistry& r = builtin_sensor_registry();
  ASSERT_EQ(validate_sensor_registry(r), Status::kOk);
  EXPECT_EQ(r.messages.size(), 5U);
  EXPECT_STREQ(r.devices[kGnssDevice].config_key, "gnss_sources");
  EXPECT_STREQ(r.devices[kGyroDevice].config_key, "gyro_sources");
  EXPECT_STREQ(r.devices[kMruDevice].config_key, "mru_source");
  EXPECT_STREQ(r.devices[kWindDevice].config_key, "wind_source");
  for (const SensorMessage& m : r.messages) {
    const MessageSpec* layout = sensor_layout(m);
    ASSERT_NE(layout, nullptr) << m.pgn;
    EXPECT_EQ(layout, dp::protocol::match_frame(dp::protocol::make_nmea2000_id(3, m.pgn, 9), true))
        << "the built-in rows take their layout from the DBC table";
  }
}

TEST(SensorRegistryTest, KernelFilterTakesItsPgnAtAnyPriorityAndSourceAndNothingElse) {
  for (const SensorMessage& m : builtin_sensor_registry().messages) {
    const SensorFilter f = sensor_filter(m.pgn);
    for (std::uint8_t prio = 0; prio < 8U; prio = static_cast<std::uint8_t>(prio + 1U)) {
      for (const std::uint8_t src :
           {std::uint8_t{0}, std::uint8_t{10}, std::uint8_t{127}, std::uint8_t{253}}) {
        EXPECT_TRUE(accepts(f, dp::protocol::make_nmea2000_id(prio, m.pgn, src))) << m.pgn;
      }
    }
    for (const SensorMessage& other : builtin_sensor_registry().messages) {
      if (other.pgn != m.pgn) {
        EXPECT_FALSE(accepts(f, dp::protocol::make_nmea2000_id(2, other.pgn, 10)));
      }
    }
  }
  // PDU1 (PF < 240): the destination byte is not part of the PGN and is ignored.
  const std::uint32_t pdu1_pgn = 0x1EF00U;  // 126720 proprietary, addressed
  const SensorFilter f = sensor_filter(pdu1_pgn);
  EXPECT_TRUE(accepts(f, (2U << 26U) | (pdu1_pgn << 8U) | (0x23U << 8U) | 0x05U));
}

TEST(SensorRegistryTest, ANewPgnAddedThroughTheTableIsAllItTakes) {
  ExtendedRegistry x;
  ASSERT_EQ(validate_sensor_registry(x.registry), Status::kOk);

  // Config reader: the new device's key is a known field, read and range-checked.
  dp::programs::DpfwConfig c;
  dp::programs::ErrorText e{};
  ASSERT_EQ(parse(R"({"pilot_heading_source": {"value": 50}, "gyro_sources": [20, 21]})",
                  x.registry, c, e),
            Status::kOk)
      << e.data();
  EXPECT_EQ(c.node.decoder.sources[x.pilot_device][0], 50U);
  EXPECT_EQ(c.node.decoder.sources[kGyroDevice][2], kNoSource);
  EXPECT_EQ(parse(R"({"pilot_heading_source": 300})", x.registry, c, e), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "pilot_heading_source"), nullptr) << e.data();
  // The same field without the row is a typo.
  EXPECT_EQ(parse(R"({"pilot_heading_source": 50})", builtin_sensor_registry(), c, e),
            Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "unknown field"), nullptr) << e.data();
  ASSERT_EQ(parse(R"({"pilot_heading_source": 50})", x.registry, c, e), Status::kOk);

  // Kernel filter.
  EXPECT_TRUE(accepts(sensor_filter(kPgnPilotHeading),
                      dp::protocol::make_nmea2000_id(6, kPgnPilotHeading, 50)));

  // Decoder: the new PGN from its source fills its slot; others are refused and counted.
  FrameDecoder dec;
  ASSERT_EQ(dec.init(c.node.decoder), Status::kOk);
  Inputs in;
  EXPECT_EQ(
      dec.decode(frame(kPilotHeadingLayout, 6, 50, {{"HeadingTrue", 1.25}}, 7), Bus::kSensor, in),
      Status::kOk);
  EXPECT_TRUE(in.heading[kPilotSlot].fresh);
  EXPECT_EQ(in.heading[kPilotSlot].received_ns, 7);
  EXPECT_NEAR(in.heading[kPilotSlot].value.heading_rad, 1.25, 1e-4);
  EXPECT_EQ(
      dec.decode(frame(kPilotHeadingLayout, 6, 51, {{"HeadingTrue", 1.0}}, 8), Bus::kSensor, in),
      Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().unknown_source.value(), 1U);
  EXPECT_EQ(dec.decode(frame(kPilotHeadingLayout, 6, 50, {}, 9), Bus::kSensor, in),
            Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().not_available.value(), 1U);
  EXPECT_EQ(
      dec.decode(frame(kPilotHeadingLayout, 6, 50, {{"HeadingTrue", 1.0}}, 8), Bus::kControl, in),
      Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().wrong_bus.value(), 1U);
  // The built-in sensors still decode.
  const MessageSpec& pos = *dp::protocol::find_message("PositionRapidUpdate");
  EXPECT_EQ(dec.decode(frame(pos, 2, c.node.decoder.sources[kGnssDevice][0],
                             {{"Latitude", 60.0}, {"Longitude", 2.5}}, 10),
                       Bus::kSensor, in),
            Status::kOk);
  EXPECT_TRUE(in.position[0].fresh);

  // Without the row the frame is not in any table.
  FrameDecoder builtin;
  DecoderConfig plain{};
  ASSERT_EQ(builtin.init(plain), Status::kOk);
  EXPECT_EQ(builtin.decode(frame(kPilotHeadingLayout, 6, 50, {{"HeadingTrue", 1.0}}, 8),
                           Bus::kSensor, in),
            Status::kInvalidArgument);
  EXPECT_EQ(builtin.counters().unknown_id.value(), 1U);
}

TEST(SensorRegistryTest, BrokenTablesAreRefused) {
  auto refused = [](const std::function<void(ExtendedRegistry&)>& breakit) {
    ExtendedRegistry x;
    breakit(x);
    x.registry = SensorRegistry{x.devices, x.messages};
    DecoderConfig c{};
    c.sensors = &x.registry;
    FrameDecoder dec;
    return validate_sensor_registry(x.registry) == Status::kInvalidArgument &&
           dec.init(c) == Status::kInvalidArgument;
  };
  EXPECT_TRUE(refused([](ExtendedRegistry& x) {
    x.messages.back().pgn = dp::protocol::kPgnRateOfTurn;
  })) << "PGN twice";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) { x.messages.back().device = 99U; }))
      << "no such device";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) { x.messages.back().decode = nullptr; }))
      << "no decode function";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) { x.messages.back().layout = nullptr; }))
      << "PGN neither in the DBC table nor with a layout of its own";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) { x.devices.back().config_key = "gyro_sources"; }))
      << "config key twice";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) { x.devices.back().units = 0U; })) << "no units";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) { x.devices.back().units = kMaxSensorUnits + 1U; }))
      << "more units than an address list holds";
  EXPECT_TRUE(refused([](ExtendedRegistry& x) {
    while (x.messages.size() <= kMaxSensorMessages) {
      x.messages.push_back(x.messages.back());
      x.messages.back().pgn += 1U;
    }
  })) << "more PGNs than the decoder holds";
}

TEST(SensorRegistryTest, DecoderRefusesAddressesTheRegistryHasNoUnitFor) {
  DecoderConfig c{};
  c.sources[kMruDevice] = {30, 31, kNoSource};  // the MRU row has one unit
  FrameDecoder dec;
  EXPECT_EQ(dec.init(c), Status::kInvalidArgument);
  c.sources[kMruDevice] = {30, kNoSource, kNoSource};
  c.sources[kWindDevice + 1U][0] = 40;  // a row the built-in table does not have
  EXPECT_EQ(dec.init(c), Status::kInvalidArgument);
  c.sources[kWindDevice + 1U][0] = kNoSource;
  EXPECT_EQ(dec.init(c), Status::kOk);
}

}  // namespace
