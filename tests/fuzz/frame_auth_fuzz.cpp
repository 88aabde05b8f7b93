// Fuzz target: the authenticated-frame verifier (issue 16). Each step takes 12 bytes: op, id
// choice, dlc, payload (8), time step. op picks a raw frame on a secured identifier or its
// authenticator (what a forger without the key can send: its MAC a keyed hash of fuzz bytes, so
// comparison tracing cannot copy the right one in), an authentic pair from the real
// signer, a replay of the last authentic pair, or a poll. Properties: a frame passed on as
// authentic is exactly a data frame the signer signed; every frame is counted once (data
// frames = authentic + unauthenticated + held; authenticators = authentic + rejections); no
// queue grows beyond its bound; counters never decrease.
#include <array>
#include <cstdint>

#include "firmware/security/frame_auth.hpp"
#include "firmware/security/siphash.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

constexpr std::array<std::uint32_t, 2> kIds{0x100U, 0x101U};

dp::security::AuthKey key() {
  dp::security::AuthKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0xA5U ^ i);
  return k;
}

dp::security::SipKey forger_key() {
  dp::security::SipKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x3CU + i);
  return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dp::security::AuthVerifier v;
  dp::security::AuthSigner signer;
  DP_FUZZ_REQUIRE(v.init(key(), kIds, {}) == dp::Status::kOk);
  DP_FUZZ_REQUIRE(signer.init(key()) == dp::Status::kOk);
  dp::fuzz::FuzzInput in{data, size};
  dp::TimeNs now = 1'700'000'000'000 * dp::kNsPerMs;
  std::array<dp::hal::CanFrame, 2> last_pair{};
  bool have_pair = false;
  // The data frames the real signer signed and not yet seen authenticated (the last 8).
  std::array<dp::hal::CanFrame, 8> signed_frames{};
  std::size_t signed_next = 0U;
  std::uint64_t last_total = 0U;
  while (!in.empty()) {
    const std::uint8_t op = in.u8();
    const std::uint32_t id = kIds[in.u8() % kIds.size()];
    dp::hal::CanFrame f{};
    f.id = id;
    f.dlc = static_cast<std::uint8_t>(in.u8() % 9U);
    for (auto& b : f.data) b = in.u8();
    now += static_cast<dp::TimeNs>(in.u8()) * dp::kNsPerMs;
    dp::hal::CanRxFrame out{};
    auto offer = [&](const dp::hal::CanFrame& fr) {
      const auto verdict = v.on_frame(dp::hal::CanRxFrame{fr, now}, now, out);
      if (verdict == dp::security::AuthVerdict::kAuthentic) {
        bool known = false;
        for (const auto& s : signed_frames) {  // bytes beyond the DLC are not the frame's
          bool same = s.id == out.frame.id && s.dlc == out.frame.dlc;
          for (std::size_t i = 0; same && i < s.dlc; ++i) same = s.data[i] == out.frame.data[i];
          known = known || same;
        }
        DP_FUZZ_REQUIRE(known);
      }
    };
    switch (op % 5U) {
      case 0U:  // a forger's data frame
        offer(f);
        break;
      case 1U: {  // a forger's authenticator on id + 0x400: raw freshness, a guessed MAC
        f.id += dp::security::kAuthIdOffset;
        // The guess goes through a hash under the forger's own key: a forger on the bus cannot
        // see the verifier's comparison, but libFuzzer's comparison tracing can, and copied the
        // expected 32-bit MAC into the input (a crash found in CI, 2026-12-21).
        const std::uint64_t guess = dp::security::siphash24(forger_key(), f.data.data(), 8U);
        for (std::size_t i = 0; i < 4U; ++i) {
          f.data[4U + i] = static_cast<std::uint8_t>(guess >> (8U * i));
        }
        offer(f);
        break;
      }
      case 2U: {  // an authentic pair
        dp::hal::CanFrame a{};
        DP_FUZZ_REQUIRE(signer.sign(f, now, a) == dp::Status::kOk);
        signed_frames[signed_next] = f;
        signed_next = (signed_next + 1U) % signed_frames.size();
        last_pair = {f, a};
        have_pair = true;
        offer(f);
        offer(a);
        break;
      }
      case 3U:  // a replay of the last authentic pair
        if (have_pair) {
          offer(last_pair[0]);
          offer(last_pair[1]);
        }
        break;
      default:
        v.poll(now);
        break;
    }
    DP_FUZZ_REQUIRE(v.pending() <= kIds.size() * dp::security::kPendingPerStream);
    std::uint64_t total = 0U;
    std::size_t held = v.pending();
    std::uint64_t data_accounted = 0U;
    std::uint64_t auth_held = 0U;
    for (std::size_t k = 0; k < v.stream_count(); ++k) {
      const auto& c = v.counters(k);
      const std::uint64_t rejected = c.mac_mismatch.value() + c.replayed.value() + c.stale.value() +
                                     c.orphan.value() + c.wrong_length.value();
      // An authenticator still held (it came before its data frame) is the one left over.
      const std::uint64_t auth_left = c.auth_frames.value() - c.authentic.value() - rejected;
      DP_FUZZ_REQUIRE(c.auth_frames.value() >= c.authentic.value() + rejected && auth_left <= 1U);
      auth_held += auth_left;
      data_accounted += c.data_frames.value() - c.authentic.value() - c.unauthenticated.value();
      total += c.data_frames.value() + c.auth_frames.value() + c.unauthenticated.value();
    }
    DP_FUZZ_REQUIRE(data_accounted == held);
    DP_FUZZ_REQUIRE(auth_held == v.pending_authenticators());
    DP_FUZZ_REQUIRE(total >= last_total);
    last_total = total;
  }
  return 0;
}
