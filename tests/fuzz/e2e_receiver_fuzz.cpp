// Fuzz target: the E2E receiver's state machine. Each step takes 11 bytes: op, dlc, payload
// (8), time step; op decides between a raw frame, a correctly protected frame with a chosen
// counter jump, and a poll. Properties: a frame is only reported kOk if its CRC is right; a
// timed-out receiver is never valid; counters never decrease.
#include <cstdint>
#include <cstdlib>

#include "firmware/protocol/e2e.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::uint16_t kDataId = 0x120U;
  dp::protocol::E2eReceiverConfig cfg;
  cfg.data_id = kDataId;
  cfg.expected_dlc = 8U;
  dp::protocol::E2eReceiver rx;
  DP_FUZZ_REQUIRE(rx.init(cfg) == dp::Status::kOk);
  dp::fuzz::FuzzInput in{data, size};
  dp::TimeNs now = 0;
  std::uint8_t counter = 0U;
  std::uint64_t last_ok = 0U;
  std::uint64_t last_errors = 0U;
  while (!in.empty()) {
    const std::uint8_t op = in.u8();
    auto dlc = static_cast<std::uint8_t>(in.u8() % 9U);
    dp::protocol::Payload p{};
    for (auto& b : p) {
      b = in.u8();
    }
    now += static_cast<dp::TimeNs>(in.u8()) * 10 * dp::kNsPerMs;
    if ((op & 3U) == 3U) {
      rx.poll(now);
    } else {
      if ((op & 3U) == 1U) {  // a well-formed frame, counter advanced by 0..3
        dlc = 8U;
        counter = static_cast<std::uint8_t>((counter + (op >> 2U) % 4U) & 0x0FU);
        p[1] = static_cast<std::uint8_t>((p[1] & 0xF0U) | counter);
        p[0] = dp::protocol::e2e_crc8(kDataId, p, dlc);
      }
      const auto verdict = rx.on_frame(p, dlc, now);
      if (verdict == dp::protocol::E2eState::kOk) {
        DP_FUZZ_REQUIRE(dlc == 8U && p[0] == dp::protocol::e2e_crc8(kDataId, p, dlc));
      }
    }
    // A corrupted frame alone does not end validity (the design: a source is lost by a
    // sequence error or by silence); a timed-out source is never valid, and after a poll a
    // valid source has had a good frame within the timeout.
    if (rx.state() == dp::protocol::E2eState::kTimedOut) {
      DP_FUZZ_REQUIRE(!rx.valid());
    }
    if ((op & 3U) == 3U && rx.valid()) {
      DP_FUZZ_REQUIRE(now - rx.last_ok_ns() <= cfg.timeout_ns);
    }
    const auto& c = rx.counters();
    const std::uint64_t errors = c.crc_errors.value() + c.length_errors.value();
    DP_FUZZ_REQUIRE(c.ok.value() >= last_ok && errors >= last_errors);
    last_ok = c.ok.value();
    last_errors = errors;
  }
  return 0;
}
