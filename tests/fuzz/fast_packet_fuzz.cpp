// Fuzz target: the NMEA 2000 fast-packet reassembler and the PGN 129029 decoder (issue 14).
// Each step takes 12 bytes: op, source, dlc, payload (8), time step. op chooses between a raw
// frame (anything a bus may carry), a frame of a well-formed packet being sent (so the fuzzer
// reaches completion and the decoder), and a poll. Properties: a delivered packet has a length
// of 1..223 and is exactly the bytes a sender split (for the well-formed stream), at most one
// packet per frame-0 taken; decoding any delivered packet is safe; counters never decrease;
// no more streams in assembly than slots.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>

#include "firmware/protocol/fast_packet.hpp"
#include "firmware/protocol/gnss_position_data.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

std::uint64_t total(const dp::protocol::FastPacketCounters& c) {
  return std::uint64_t{c.frames.value()} + c.completed.value() + c.not_started.value() +
         c.out_of_order.value() + c.wrong_sequence.value() + c.restarted.value() +
         c.timed_out.value() + c.bad_length.value() + c.short_frame.value() + c.no_slot.value();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using dp::protocol::FastPacket;
  dp::protocol::FastPacketAssembler a;
  DP_FUZZ_REQUIRE(a.init(750 * dp::kNsPerMs) == dp::Status::kOk);
  dp::fuzz::FuzzInput in{data, size};
  dp::TimeNs now = 0;
  // A well-formed packet from source 200, sent frame by frame when op says so.
  std::array<std::uint8_t, dp::protocol::kMaxFastPacketBytes> good{};
  dp::protocol::FastPacketFrames good_frames{};
  std::size_t good_len = 0U;
  std::size_t good_n = 0U;
  std::size_t good_next = 0U;
  std::uint8_t sequence = 0U;
  std::uint64_t last_total = 0U;
  while (!in.empty()) {
    const std::uint8_t op = in.u8();
    std::uint8_t source = in.u8();
    if (source == 200U) {
      source = 201U;  // 200 is the well-formed stream's alone
    }
    dp::hal::CanRxFrame rx{};
    rx.frame.extended = true;
    rx.frame.dlc = static_cast<std::uint8_t>(in.u8() % 9U);
    for (auto& b : rx.frame.data) {
      b = in.u8();
    }
    now += static_cast<dp::TimeNs>(in.u8()) * 5 * dp::kNsPerMs;
    rx.timestamp_ns = now;
    FastPacket out{};
    if ((op & 3U) == 3U) {
      a.poll(now);
    } else if ((op & 3U) == 1U) {
      if (good_next >= good_n) {  // a new packet: its length and bytes from the input
        good_len = 1U + (rx.frame.data[0] % dp::protocol::kMaxFastPacketBytes);
        for (std::size_t i = 0; i < good_len; ++i) {
          good[i] = static_cast<std::uint8_t>(rx.frame.data[i % 8U] + i);
        }
        sequence = static_cast<std::uint8_t>((sequence + 1U) & 7U);
        good_n = dp::protocol::split_fast_packet(sequence, good.data(), good_len, good_frames);
        DP_FUZZ_REQUIRE(good_n >= 1U && good_n <= dp::protocol::kMaxFastPacketFrames);
        good_next = 0U;
      }
      rx.frame = good_frames[good_next++];
      const dp::Status st = a.on_frame(dp::protocol::kPgnGnssPositionData, 200U, rx, out);
      if (st == dp::Status::kOk) {
        // Only the last frame completes it, and then with the bytes that were split.
        DP_FUZZ_REQUIRE(good_next == good_n);
        DP_FUZZ_REQUIRE(out.length == good_len && out.source == 200U);
        DP_FUZZ_REQUIRE(std::equal(
            good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good_len), out.data.begin()));
      }
    } else {
      const dp::Status st = a.on_frame(dp::protocol::kPgnGnssPositionData, source, rx, out);
      if (st == dp::Status::kOk) {
        DP_FUZZ_REQUIRE(out.length >= 1U && out.length <= dp::protocol::kMaxFastPacketBytes);
      }
    }
    if (out.length > 0U) {
      dp::protocol::GnssPositionData d{};
      if (dp::protocol::decode_gnss_position_data(out, d) == dp::Status::kOk && d.position_valid) {
        DP_FUZZ_REQUIRE(d.latitude_deg >= -90.0 && d.latitude_deg <= 90.0);
        DP_FUZZ_REQUIRE(d.longitude_deg >= -180.0 && d.longitude_deg <= 180.0);
      }
    }
    DP_FUZZ_REQUIRE(a.in_progress() <= dp::protocol::kFastPacketSlots);
    const std::uint64_t t = total(a.counters());
    DP_FUZZ_REQUIRE(t >= last_total);
    last_total = t;
  }
  return 0;
}
