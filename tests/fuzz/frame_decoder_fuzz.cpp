// Fuzz target: FrameDecoder::decode on arbitrary frame sequences of both buses.
// Each frame takes 15 bytes: mode, id (4), dlc, data (8), time step. The mode byte picks either
// a raw identifier or one of the DBC's messages (so that the fuzzer reaches the signal decoding
// and, with a fixed-up CRC and counter, the E2E-accepted paths). Properties checked on every
// input: every frame offered is counted, and every sample the decoder marks fresh is finite.
// Address claims (issue 14): the sensors are bound by NAME, and a claim frame may carry one of
// those NAMEs (mode bit 3), so the address book's moves, takeovers and displacements are
// reached; after every frame no address is held by two units of one device, and none is the
// null or global address.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/iso_address_claim.hpp"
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
  // A redundant pair's peer state: a role the arbiter knows, a finite setpoint (issue 13).
  const auto& peer = in.peer;
  if (peer.ever() &&
      (static_cast<unsigned>(peer.value.role) > 2U ||
       !(std::isfinite(peer.value.setpoint_north_m) && std::isfinite(peer.value.setpoint_east_m) &&
         std::isfinite(peer.value.setpoint_heading_rad)))) {
    return false;
  }
  if (in.peer_datum.ever() && !(std::isfinite(in.peer_datum.value.latitude_deg) &&
                                std::isfinite(in.peer_datum.value.longitude_deg))) {
    return false;
  }
  for (const auto& q : in.gnss_quality) {
    if (q.ever() && q.value.time_valid &&
        !(q.value.seconds_of_day >= 0.0 && q.value.seconds_of_day < 86400.0)) {
      return false;
    }
  }
  const auto& op = in.operator_command;
  return !op.ever() || (std::isfinite(op.value.north_m) && std::isfinite(op.value.east_m) &&
                        std::isfinite(op.value.heading_rad));
}

// Within a device, one address is one unit; no unit holds 254 or 255.
bool addresses_consistent(const dp::app::AddressBook& book) {
  for (std::size_t d = 0U; d < dp::app::kMaxSensorDevices; ++d) {
    for (std::size_t u = 0U; u < dp::app::kMaxSensorUnits; ++u) {
      const std::uint8_t a = book.address(d, u);
      if (a == dp::protocol::kNullAddress) {
        return false;
      }
      for (std::size_t v = u + 1U; v < dp::app::kMaxSensorUnits; ++v) {
        if (a != dp::app::kNoSource && a == book.address(d, v)) {
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dp::app::DecoderConfig cfg;
  cfg.sources[dp::app::kGnssDevice] = {1U, 2U, 3U};
  cfg.sources[dp::app::kGyroDevice] = {4U, 5U, 6U};
  cfg.sources[dp::app::kMruDevice][0] = 7U;
  cfg.sources[dp::app::kWindDevice][0] = 8U;
  cfg.thruster_count = 6U;
  constexpr std::array<dp::protocol::IsoName, 4> kNames{
      0xC0789100FFC186A1ULL, 0xC0789101FFC186A2ULL, 0xC050A000FFC18705ULL, 0xC0788C00FFC18769ULL};
  cfg.names[dp::app::kGnssDevice] = {kNames[0], kNames[1], 0U};
  cfg.names[dp::app::kGyroDevice] = {kNames[2], 0U, 0U};
  cfg.names[dp::app::kMruDevice][0] = kNames[3];
  cfg.peer_state_id = dp::protocol::kIdDpRedundancyBase + 1U;  // instance A: its peer is B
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
      if (!m.e2e && (mode & 8U) != 0U &&
          dp::protocol::parse_nmea2000_id(m.id).pgn == dp::protocol::kPgnIsoAddressClaim) {
        const dp::protocol::IsoName n = kNames[rx.frame.data[0] % kNames.size()];
        for (std::size_t b = 0U; b < 8U; ++b) {
          rx.frame.data[b] = static_cast<std::uint8_t>(n >> (8U * b));
        }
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
    DP_FUZZ_REQUIRE(addresses_consistent(decoder.address_book()));
  }
  DP_FUZZ_REQUIRE(decoder.counters().frames.value() == offered);
  return 0;
}
