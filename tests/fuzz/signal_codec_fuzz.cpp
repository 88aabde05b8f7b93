// Fuzz target: every signal of every DBC message on arbitrary payloads. Properties: decoding
// never yields a non-finite value; re-encoding a decoded valid, in-range value gives back the same
// payload: the same raw bits (the codec is its own inverse on the wire) and no bit outside the
// signal touched.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dp::fuzz::FuzzInput in{data, size};
  const auto messages = dp::protocol::all_messages();
  while (!in.empty()) {
    const auto& m = messages[in.u8() % messages.size()];
    dp::protocol::Payload p{};
    for (auto& b : p) {
      b = in.u8();
    }
    for (const auto& s : m.signals) {
      const auto d = dp::protocol::decode(s, p);
      DP_FUZZ_REQUIRE(std::isfinite(d.value));
      // Raw codes outside the DBC's [min|max] decode to a value the codec refuses to encode
      // (documented; the frame decoder counts them as out of range): only in-range values
      // must survive the round trip.
      if (d.state != dp::protocol::SignalState::kValid || d.value < s.minimum ||
          d.value > s.maximum) {
        continue;
      }
      dp::protocol::Payload q = p;
      // Clamping is the codec's documented behaviour; a decoded value is always in range.
      const dp::Status st = dp::protocol::encode(s, d.value, q);
      if (st != dp::Status::kOk) {
        std::fprintf(stderr, "%s.%s raw %llu value %.17g: %d\n", m.name, s.name,
                     static_cast<unsigned long long>(dp::protocol::extract_raw(s, p)), d.value,
                     static_cast<int>(st));
      }
      DP_FUZZ_REQUIRE(st == dp::Status::kOk);
      DP_FUZZ_REQUIRE(q == p);  // same raw bits, and nothing outside the signal touched
    }
  }
  return 0;
}
