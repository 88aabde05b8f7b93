// The frame authenticator: authentic pairs pass; forgery, replay, stale recordings, take-over by
// counter c+1, orphan authenticators and floods are rejected and counted, every frame once.
#include "firmware/security/frame_auth.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace dp::security {
namespace {

constexpr TimeNs kT0 = 1'800'000'000'000 * kNsPerMs;  // a realtime clock reading, 2027

AuthKey key_of(std::uint8_t seed) {
  AuthKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(seed + 7U * i);
  return k;
}

hal::CanRxFrame rx_of(const hal::CanFrame& f, TimeNs t) {
  return hal::CanRxFrame{f, t};
}

hal::CanFrame data_frame(std::uint32_t id, std::uint8_t fill) {
  hal::CanFrame f{};
  f.id = id;
  f.dlc = 8U;
  f.data.fill(fill);
  return f;
}

struct Rig {
  AuthSigner signer;
  AuthVerifier verifier;
  std::array<std::uint32_t, 2> ids{0x100U, 0x101U};
  Rig() {
    EXPECT_EQ(signer.init(key_of(1)), Status::kOk);
    EXPECT_EQ(verifier.init(key_of(1), ids, AuthVerifierConfig{}), Status::kOk);
  }
  /// Sends data + authenticator at time t; returns the verdict of the authenticator.
  AuthVerdict send(const hal::CanFrame& d, TimeNs t, hal::CanRxFrame* out = nullptr) {
    hal::CanFrame a{};
    EXPECT_EQ(signer.sign(d, t, a), Status::kOk);
    hal::CanRxFrame o{};
    EXPECT_EQ(verifier.on_frame(rx_of(d, t), t, o), AuthVerdict::kHeld);
    const AuthVerdict v = verifier.on_frame(rx_of(a, t + 1000), t, o);
    if (out != nullptr) *out = o;
    return v;
  }
};

TEST(FrameAuth, AuthenticPairPassesTheDataFrameUnchanged) {
  Rig r;
  hal::CanRxFrame out{};
  const hal::CanFrame d = data_frame(0x100U, 0x5A);
  ASSERT_EQ(r.send(d, kT0, &out), AuthVerdict::kAuthentic);
  EXPECT_EQ(out.frame.id, 0x100U);
  EXPECT_EQ(out.frame.data, d.data);
  EXPECT_EQ(r.verifier.counters(0).authentic.value(), 1U);
  EXPECT_EQ(r.verifier.pending(), 0U);
  EXPECT_EQ(r.verifier.take_rejections(), 0U);
}

TEST(FrameAuth, AuthenticatorLayoutIsIdPlus0x400FreshnessThenMac) {
  AuthSigner s;
  ASSERT_EQ(s.init(key_of(3)), Status::kOk);
  const hal::CanFrame d = data_frame(0x112U, 0x11);
  hal::CanFrame a{};
  ASSERT_EQ(s.sign(d, kT0, a), Status::kOk);
  EXPECT_EQ(a.id, 0x512U);
  EXPECT_FALSE(a.extended);
  EXPECT_EQ(a.dlc, 8U);
  const std::uint64_t f = freshness_ms_of(kT0);
  auto le32 = [&](std::size_t i) {
    std::uint32_t v = 0U;
    for (std::size_t b = 0; b < 4U; ++b) v |= static_cast<std::uint32_t>(a.data[i + b]) << (8U * b);
    return v;
  };
  const std::uint32_t low = le32(0U);
  EXPECT_EQ(low, static_cast<std::uint32_t>(f));
  const std::uint32_t mac = le32(4U);
  EXPECT_EQ(mac, static_cast<std::uint32_t>(auth_tag(key_of(3), d, f)));
}

TEST(FrameAuth, SignerFreshnessStrictlyIncreasesWithinOneMillisecond) {
  AuthSigner s;
  ASSERT_EQ(s.init(key_of(3)), Status::kOk);
  hal::CanFrame a{};
  for (int i = 0; i < 5; ++i) ASSERT_EQ(s.sign(data_frame(0x110U, 0), kT0, a), Status::kOk);
  EXPECT_EQ(s.last_freshness_ms(), freshness_ms_of(kT0) + 4U);
  ASSERT_EQ(s.sign(data_frame(0x110U, 0), kT0 + 100 * kNsPerMs, a), Status::kOk);
  EXPECT_EQ(s.last_freshness_ms(), freshness_ms_of(kT0) + 100U);
}

TEST(FrameAuth, RefusesUnprovisionedKeysAndUnsecurableFrames) {
  AuthSigner s;
  EXPECT_EQ(s.init(AuthKey{}), Status::kInvalidArgument);
  hal::CanFrame a{};
  EXPECT_EQ(s.sign(data_frame(0x100U, 0), kT0, a), Status::kInvalidArgument);  // not initialised
  ASSERT_EQ(s.init(key_of(1)), Status::kOk);
  EXPECT_EQ(s.sign(data_frame(0x400U, 0), kT0, a), Status::kInvalidArgument);
  hal::CanFrame ext = data_frame(0x100U, 0);
  ext.extended = true;
  EXPECT_EQ(s.sign(ext, kT0, a), Status::kInvalidArgument);

  AuthVerifier v;
  const std::array<std::uint32_t, 2> dup{0x100U, 0x100U};
  const std::array<std::uint32_t, 1> high{0x400U};
  const std::array<std::uint32_t, 1> ok{0x100U};
  EXPECT_EQ(v.init(AuthKey{}, ok, {}), Status::kInvalidArgument);
  EXPECT_EQ(v.init(key_of(1), dup, {}), Status::kInvalidArgument);
  EXPECT_EQ(v.init(key_of(1), high, {}), Status::kInvalidArgument);
  EXPECT_EQ(v.init(key_of(1), ok, AuthVerifierConfig{0, kNsPerS}), Status::kInvalidArgument);
  EXPECT_EQ(v.init(key_of(1), ok, {}), Status::kOk);
}

TEST(FrameAuth, OtherIdentifiersPassThroughUntouched) {
  Rig r;
  hal::CanRxFrame out{};
  EXPECT_EQ(r.verifier.on_frame(rx_of(data_frame(0x120U, 1), kT0), kT0, out),
            AuthVerdict::kNotSecured);
  EXPECT_EQ(r.verifier.on_frame(rx_of(data_frame(0x520U, 1), kT0), kT0, out),
            AuthVerdict::kNotSecured);
  hal::CanFrame ext = data_frame(0x100U, 1);
  ext.extended = true;
  EXPECT_EQ(r.verifier.on_frame(rx_of(ext, kT0), kT0, out), AuthVerdict::kNotSecured);
}

TEST(FrameAuth, ForgedFramesWithoutTheKeyAreRejectedAndCounted) {
  Rig r;
  AuthSigner rogue;
  ASSERT_EQ(rogue.init(key_of(99)), Status::kOk);  // knows the protocol, not the key
  hal::CanRxFrame out{};
  for (int i = 0; i < 40; ++i) {
    const TimeNs t = kT0 + i * 100 * kNsPerMs;
    const hal::CanFrame d = data_frame(0x100U, static_cast<std::uint8_t>(i));
    hal::CanFrame a{};
    ASSERT_EQ(rogue.sign(d, t, a), Status::kOk);
    EXPECT_EQ(r.verifier.on_frame(rx_of(d, t), t, out), AuthVerdict::kHeld);
    EXPECT_EQ(r.verifier.on_frame(rx_of(a, t), t, out), AuthVerdict::kRejected);
    r.verifier.poll(t + 300 * kNsPerMs);
  }
  const AuthStreamCounters& c = r.verifier.counters(0);
  EXPECT_EQ(c.authentic.value(), 0U);
  EXPECT_EQ(c.mac_mismatch.value(), 40U);
  EXPECT_EQ(c.unauthenticated.value(), 40U);  // every forged data frame dropped
  EXPECT_EQ(c.data_frames.value(), 40U);
  EXPECT_EQ(r.verifier.take_rejections(), 1U);
}

TEST(FrameAuth, EveryFlippedBitOfAnAuthenticPairIsRejected) {
  for (std::size_t bit = 0; bit < 128; ++bit) {
    Rig r;
    const hal::CanFrame d = data_frame(0x101U, 0x3C);
    hal::CanFrame a{};
    ASSERT_EQ(r.signer.sign(d, kT0, a), Status::kOk);
    hal::CanFrame dd = d;
    hal::CanFrame aa = a;
    hal::CanFrame& target = bit < 64 ? dd : aa;
    target.data[(bit % 64) / 8] =
        static_cast<std::uint8_t>(target.data[(bit % 64) / 8] ^ (1U << (bit % 8)));
    hal::CanRxFrame out{};
    ASSERT_EQ(r.verifier.on_frame(rx_of(dd, kT0), kT0, out), AuthVerdict::kHeld);
    EXPECT_EQ(r.verifier.on_frame(rx_of(aa, kT0), kT0, out), AuthVerdict::kRejected)
        << "bit " << bit;
  }
}

TEST(FrameAuth, ReplayInsideTheWindowIsRejected) {
  Rig r;
  const hal::CanFrame d = data_frame(0x100U, 7);
  hal::CanFrame a{};
  ASSERT_EQ(r.signer.sign(d, kT0, a), Status::kOk);
  hal::CanRxFrame out{};
  ASSERT_EQ(r.verifier.on_frame(rx_of(d, kT0), kT0, out), AuthVerdict::kHeld);
  ASSERT_EQ(r.verifier.on_frame(rx_of(a, kT0), kT0, out), AuthVerdict::kAuthentic);
  const TimeNs later = kT0 + 500 * kNsPerMs;  // well inside the 2 s window
  ASSERT_EQ(r.verifier.on_frame(rx_of(d, later), later, out), AuthVerdict::kHeld);
  EXPECT_EQ(r.verifier.on_frame(rx_of(a, later), later, out), AuthVerdict::kRejected);
  EXPECT_EQ(r.verifier.counters(0).replayed.value(), 1U);
  r.verifier.poll(later + kNsPerS);
  EXPECT_EQ(r.verifier.counters(0).unauthenticated.value(), 1U);
}

TEST(FrameAuth, RecordingReplayedAfterTheWindowIsStaleEvenForAFreshReceiver) {
  Rig r;
  const hal::CanFrame d = data_frame(0x100U, 7);
  hal::CanFrame a{};
  ASSERT_EQ(r.signer.sign(d, kT0, a), Status::kOk);
  AuthVerifier restarted;  // a receiver that never saw the original
  ASSERT_EQ(restarted.init(key_of(1), r.ids, {}), Status::kOk);
  const TimeNs later = kT0 + 3 * kNsPerS;
  hal::CanRxFrame out{};
  ASSERT_EQ(restarted.on_frame(rx_of(d, later), later, out), AuthVerdict::kHeld);
  EXPECT_EQ(restarted.on_frame(rx_of(a, later), later, out), AuthVerdict::kRejected);
  EXPECT_EQ(restarted.counters(0).stale.value(), 1U);
}

TEST(FrameAuth, CounterPlusOneTakeOverCannotDisplaceTheAuthenticStream) {
  // The rogue sends its own data frame (valid E2E counter c+1) right after each authentic one.
  Rig r;
  int delivered = 0;
  for (int i = 0; i < 20; ++i) {
    const TimeNs t = kT0 + i * 100 * kNsPerMs;
    const hal::CanFrame real = data_frame(0x100U, 0x10);
    hal::CanFrame a{};
    ASSERT_EQ(r.signer.sign(real, t, a), Status::kOk);
    hal::CanRxFrame out{};
    ASSERT_EQ(r.verifier.on_frame(rx_of(real, t), t, out), AuthVerdict::kHeld);
    // The rogue's frame lands between the data frame and its authenticator (worst case).
    ASSERT_EQ(r.verifier.on_frame(rx_of(data_frame(0x100U, 0xEE), t + 100), t, out),
              AuthVerdict::kHeld);
    ASSERT_EQ(r.verifier.on_frame(rx_of(a, t + 200), t, out), AuthVerdict::kAuthentic);
    EXPECT_EQ(out.frame.data[0], 0x10);
    delivered += 1;
    r.verifier.poll(t + 99 * kNsPerMs);
  }
  EXPECT_EQ(delivered, 20);
  r.verifier.poll(kT0 + 10 * kNsPerS);  // the last rogue frame times out too
  EXPECT_EQ(r.verifier.counters(0).unauthenticated.value(), 20U);
  EXPECT_EQ(r.verifier.counters(0).authentic.value(), 20U);
}

TEST(FrameAuth, FloodOfDataFramesNeverGrowsTheQueue) {
  Rig r;
  hal::CanRxFrame out{};
  for (int i = 0; i < 1000; ++i) {
    (void)r.verifier.on_frame(rx_of(data_frame(0x101U, 1), kT0 + i), kT0, out);
  }
  EXPECT_EQ(r.verifier.pending(), kPendingPerStream);
  EXPECT_EQ(r.verifier.counters(1).unauthenticated.value(), 1000U - kPendingPerStream);
  // And the authentic sender still gets through.
  EXPECT_EQ(r.send(data_frame(0x101U, 2), kT0 + 2000), AuthVerdict::kAuthentic);
}

TEST(FrameAuth, OrphanAndShortAuthenticatorsAreCounted) {
  Rig r;
  hal::CanFrame a{};
  ASSERT_EQ(r.signer.sign(data_frame(0x100U, 1), kT0, a), Status::kOk);
  hal::CanRxFrame out{};
  // Kept for the pair timeout (its data frame may come late), then an orphan.
  EXPECT_EQ(r.verifier.on_frame(rx_of(a, kT0), kT0, out), AuthVerdict::kHeld);
  EXPECT_EQ(r.verifier.pending_authenticators(), 1U);
  r.verifier.poll(kT0 + 150 * kNsPerMs);
  EXPECT_EQ(r.verifier.counters(0).orphan.value(), 0U);
  r.verifier.poll(kT0 + 250 * kNsPerMs);
  EXPECT_EQ(r.verifier.counters(0).orphan.value(), 1U);
  EXPECT_EQ(r.verifier.pending_authenticators(), 0U);
  EXPECT_EQ(r.verifier.take_rejections(), 0U) << "one orphan is a lost frame, not a forgery";
  a.dlc = 7U;
  EXPECT_EQ(r.verifier.on_frame(rx_of(a, kT0), kT0, out), AuthVerdict::kRejected);
  EXPECT_EQ(r.verifier.counters(0).wrong_length.value(), 1U);
  EXPECT_EQ(r.verifier.take_rejections(), 1U);
}

// A path with a jitter (netem on vcan, a gateway) can deliver the authenticator first: it is
// kept, and verifies its data frame when that comes, also after the data frame of the next pair
// of another stream. A replayed authenticator that comes first verifies nothing.
TEST(FrameAuth, AnAuthenticatorThatComesFirstVerifiesItsDataFrame) {
  Rig r;
  hal::CanRxFrame out{};
  for (int i = 0; i < 10; ++i) {
    const TimeNs t = kT0 + i * 100 * kNsPerMs;
    const hal::CanFrame d = data_frame(0x100U, static_cast<std::uint8_t>(i));
    hal::CanFrame a{};
    ASSERT_EQ(r.signer.sign(d, t, a), Status::kOk);
    ASSERT_EQ(r.verifier.on_frame(rx_of(a, t), t, out), AuthVerdict::kHeld);
    ASSERT_EQ(r.verifier.on_frame(rx_of(d, t + 5 * kNsPerMs), t, out), AuthVerdict::kAuthentic);
    EXPECT_EQ(out.frame.data[0], i);
    r.verifier.poll(t + 50 * kNsPerMs);
  }
  const AuthStreamCounters& c = r.verifier.counters(0);
  EXPECT_EQ(c.authentic.value(), 10U);
  EXPECT_EQ(c.reordered.value(), 10U);
  EXPECT_EQ(c.orphan.value() + c.unauthenticated.value(), 0U);
  EXPECT_EQ(r.verifier.take_rejections(), 0U);
  // The last pair again, authenticator first: a replay.
  const hal::CanFrame d = data_frame(0x100U, 9);
  const TimeNs t9 = kT0 + 900 * kNsPerMs;
  AuthSigner old_signer;
  ASSERT_EQ(old_signer.init(key_of(1)), Status::kOk);
  hal::CanFrame replay{};
  ASSERT_EQ(old_signer.sign(d, t9 - 500 * kNsPerMs, replay), Status::kOk);  // older than the last
  const TimeNs now = kT0 + 1000 * kNsPerMs;
  ASSERT_EQ(r.verifier.on_frame(rx_of(replay, now), now, out), AuthVerdict::kHeld);
  EXPECT_EQ(r.verifier.on_frame(rx_of(d, now), now, out), AuthVerdict::kRejected);
  EXPECT_EQ(c.replayed.value(), 1U);
  EXPECT_EQ(r.verifier.take_rejections(), 1U);
}

// Frames whose partner never came are what a lossy bus makes: a stream losing one frame in five
// is never flagged; a stream whose frames nobody signs is, at its kUnpairedRunToFlag-th frame.
TEST(FrameAuth, UnpairedFramesAreFlaggedOnlyInARun) {
  Rig r;
  hal::CanRxFrame out{};
  for (int i = 0; i < 100; ++i) {
    const TimeNs t = kT0 + i * 100 * kNsPerMs;
    const hal::CanFrame d = data_frame(0x100U, static_cast<std::uint8_t>(i));
    hal::CanFrame a{};
    ASSERT_EQ(r.signer.sign(d, t, a), Status::kOk);
    if (i % 5 != 1) (void)r.verifier.on_frame(rx_of(d, t), t, out);  // data lost: orphan
    if (i % 5 != 3) (void)r.verifier.on_frame(rx_of(a, t), t, out);  // auth lost: timeout
    r.verifier.poll(t + 99 * kNsPerMs);
  }
  r.verifier.poll(kT0 + 20 * kNsPerS);
  EXPECT_EQ(r.verifier.counters(0).orphan.value(), 20U);
  EXPECT_EQ(r.verifier.counters(0).unauthenticated.value(), 20U);
  EXPECT_EQ(r.verifier.counters(0).authentic.value(), 60U);
  EXPECT_EQ(r.verifier.take_rejections(), 0U);
  EXPECT_EQ(r.verifier.counters(0).unpaired_flags.value(), 0U);
  for (std::uint32_t i = 1; i <= kUnpairedRunToFlag; ++i) {
    const TimeNs t = kT0 + (30 + i) * kNsPerS;
    (void)r.verifier.on_frame(rx_of(data_frame(0x101U, 1), t), t, out);
    r.verifier.poll(t + 300 * kNsPerMs);
    EXPECT_EQ(r.verifier.take_rejections(), i < kUnpairedRunToFlag ? 0U : 2U) << i;
  }
  EXPECT_EQ(r.verifier.counters(1).unpaired_flags.value(), 1U);
}

TEST(FrameAuth, AnotherIdentifiersAuthenticatorDoesNotVerify) {
  // The MAC covers the identifier: a valid pair for 0x101 cannot be moved to 0x100.
  Rig r;
  hal::CanFrame d = data_frame(0x101U, 1);
  hal::CanFrame a{};
  ASSERT_EQ(r.signer.sign(d, kT0, a), Status::kOk);
  d.id = 0x100U;
  a.id = 0x500U;
  hal::CanRxFrame out{};
  ASSERT_EQ(r.verifier.on_frame(rx_of(d, kT0), kT0, out), AuthVerdict::kHeld);
  EXPECT_EQ(r.verifier.on_frame(rx_of(a, kT0), kT0, out), AuthVerdict::kRejected);
  EXPECT_EQ(r.verifier.counters(0).mac_mismatch.value(), 1U);
}

TEST(FrameAuth, HeldFramesTimeOut) {
  Rig r;
  hal::CanRxFrame out{};
  ASSERT_EQ(r.verifier.on_frame(rx_of(data_frame(0x100U, 1), kT0), kT0, out), AuthVerdict::kHeld);
  r.verifier.poll(kT0 + 150 * kNsPerMs);
  EXPECT_EQ(r.verifier.pending(), 1U);
  r.verifier.poll(kT0 + 250 * kNsPerMs);
  EXPECT_EQ(r.verifier.pending(), 0U);
  EXPECT_EQ(r.verifier.counters(0).unauthenticated.value(), 1U);
}

TEST(FrameAuth, ExpandFreshnessTakesTheValueNearestTheClock) {
  const std::uint64_t now = 0x1'2345'6789ULL;
  EXPECT_EQ(expand_freshness(0x2345'6789U, now), now);
  EXPECT_EQ(expand_freshness(0x2345'6789U + 10U, now), now + 10U);
  EXPECT_EQ(expand_freshness(0xFFFF'FFF0U, 0x2'0000'0005ULL), 0x1'FFFF'FFF0ULL);  // across a wrap
  EXPECT_EQ(expand_freshness(0x0000'0005U, 0x1'FFFF'FFF0ULL), 0x2'0000'0005ULL);
  EXPECT_EQ(expand_freshness(5U, 3U), 5U);
}

TEST(FrameAuth, SkewInsideTheWindowIsAccepted) {
  Rig r;
  // Sender's clock 1.5 s ahead of the receiver's: inside the 2 s window.
  const hal::CanFrame d = data_frame(0x100U, 1);
  hal::CanFrame a{};
  ASSERT_EQ(r.signer.sign(d, kT0 + 1500 * kNsPerMs, a), Status::kOk);
  hal::CanRxFrame out{};
  ASSERT_EQ(r.verifier.on_frame(rx_of(d, kT0), kT0, out), AuthVerdict::kHeld);
  EXPECT_EQ(r.verifier.on_frame(rx_of(a, kT0), kT0, out), AuthVerdict::kAuthentic);
}

}  // namespace
}  // namespace dp::security
