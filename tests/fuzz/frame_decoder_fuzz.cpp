// Fuzz target: FrameDecoder::decode on arbitrary frame sequences of both buses.
// Each frame takes 15 bytes: mode, id (4), dlc, data (8), time step. The mode byte picks either
// a raw identifier or one of the DBC's messages (so that the fuzzer reaches the signal decoding
// and, with a fixed-up CRC and counter, the E2E-accepted paths). Properties checked on every
// input: every frame offered is counted, and every sample the decoder marks fresh is finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using dp::app::Inputs;

bool finite_inputs(const Inputs& in) {
  for (const auto& s : in.position) {
    if (s.ever() &&
        !(std::isfinite(s.value.latitude_deg) && std::isfinite(s.value.longitude_deg))) {
      return false;
    }
  }
  for (const auto& s : in.heading) {
    if (s.ever() && !std::isfinite(s.value.heading_rad)) {
      return false;
    }
  }
  for (const auto& s : in.thruster) {
    if (s.ever() && !(std::isfinite(s.value.thrust_ratio) && std::isfinite(s.value.azimuth_rad))) {
      return false;
    }
  }
  const auto& op = in.operator_command;
  return !op.ever() || (std::isfinite(op.value.north_m) && std::isfinite(op.value.east_m) &&
                        std::isfinite(op.value.heading_rad));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dp::app::DecoderConfig cfg;
  cfg.sources[dp::app::kGnssDevice] = {1U, 2U, 3U};
  cfg.sources[dp::app::kGyroDevice] = {4U, 5U, 6U};
  cfg.sources[dp::app::kMruDevice][0] = 7U;
  cfg.sources[dp::app::kWindDevice][0] = 8U;
  cfg.thruster_count = 6U;
  dp::app::FrameDecoder decoder;
  DP_FUZZ_REQUIRE(decoder.init(cfg) == dp::Status::kOk);
  static Inputs inputs;  // large (heartbeat slots): keep it off the fuzzer's stack
  inputs = Inputs{};

  const auto messages = dp::protocol::all_messages();
  dp::fuzz::FuzzInput in{data, size};
  dp::TimeNs now = 0;
  std::uint64_t offered = 0U;
  std::uint8_t counter = 0U;
  while (!in.empty()) {
    const std::uint8_t mode = in.u8();
    dp::hal::CanRxFrame rx;
    const std::uint32_t raw_id = in.u32();
    rx.frame.dlc = static_cast<std::uint8_t>(in.u8() % 10U);  // 8 and 9 are invalid lengths
    for (auto& b : rx.frame.data) {
      b = in.u8();
    }
    now += static_cast<dp::TimeNs>(in.u8()) * dp::kNsPerMs;
    rx.timestamp_ns = now;
    const auto bus = (mode & 1U) != 0U ? dp::protocol::Bus::kControl : dp::protocol::Bus::kSensor;
    if ((mode & 2U) != 0U && !messages.empty()) {
      const auto& m = messages[raw_id % messages.size()];
      rx.frame.extended = m.extended;
      rx.frame.id = m.extended ? dp::protocol::make_nmea2000_id(
                                     static_cast<std::uint8_t>(mode >> 5U),
                                     dp::protocol::parse_nmea2000_id(m.id).pgn,
                                     static_cast<std::uint8_t>((raw_id >> 8U) % 10U))
                               : m.id;
      if ((mode & 4U) != 0U) {
        rx.frame.dlc = m.dlc;
      }
      if (m.e2e && (mode & 8U) != 0U && rx.frame.dlc >= 2U) {
        counter = static_cast<std::uint8_t>((counter + 1U) & 0x0FU);
        rx.frame.data[1] = static_cast<std::uint8_t>((rx.frame.data[1] & 0xF0U) | counter);
        rx.frame.data[0] =
            dp::protocol::e2e_crc8(static_cast<std::uint16_t>(m.id), rx.frame.data, rx.frame.dlc);
      }
    } else {
      rx.frame.extended = (mode & 16U) != 0U;
      rx.frame.id = raw_id & (rx.frame.extended ? dp::hal::kCanExtIdMask : dp::hal::kCanStdIdMask);
    }
    (void)decoder.decode(rx, bus, inputs);  // a rejection is a valid outcome; it is counted
    ++offered;
    decoder.poll(now);
    DP_FUZZ_REQUIRE(finite_inputs(inputs));
  }
  DP_FUZZ_REQUIRE(decoder.counters().frames.value() == offered);
  return 0;
}
