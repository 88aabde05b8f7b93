// Authenticated control-bus frames (issue 16), the AUTOSAR SecOC pattern on classic CAN with a
// separate authenticator frame (SecOC's "cryptographic PDU"):
//
//   data frame      identifier D (< 0x400), unchanged, still E2E-protected (the safety layer);
//   authenticator   identifier D + 0x400, 8 bytes, sent right after the data frame:
//                     bytes 0-3  Freshness: low 32 bits of the sender's freshness value F,
//                     bytes 4-7  Mac: low 32 bits of SipHash-2-4 under the sender's key of
//                                D (4 bytes, little endian) | DLC | data bytes | F (8 bytes, LE).
//
// F is milliseconds on the freshness clock, a clock all nodes share (CLOCK_REALTIME on a ship
// kept by NTP or the GNSS time; the simulation's clock in lock-step SIL), made strictly
// increasing per sender: F = max(previous F + 1, now). A receiver rebuilds the full F from the
// 32 bits nearest its own clock and accepts an authenticator only if F lies within the window of
// its clock (a recording replayed later is stale, also across a receiver restart) and is newer
// than the last F it accepted on that identifier (a replay inside the window). A forger without
// the key passes the 32-bit MAC with probability 2^-32 per try; every try is counted.
//
// The authenticator's identifier is higher than the data's, so it never wins arbitration
// against its own data frame: on any controller the data frame is on the bus first. A path that
// delays frames with a jitter (a gateway; netem on vcan in HIL) can still deliver the pair the
// other way round: an authenticator that matches no held data frame, while none held is fresh
// (fresh_pair_ns), is kept for the pair timeout and verifies the data frame when it comes.
//
// Rejections come in two kinds. Evidence against the frames (a MAC that matches none of the
// held frames while one is fresh, a replay, a stale or malformed authenticator) is flagged at
// once (take_rejections). A frame
// whose partner never came (an orphan authenticator, a data frame that timed out or was pushed
// out) is what a lossy bus makes too: counted, and flagged only when a stream has
// kUnpairedRunToFlag of them in a row with no authentic pair between (a sender without the key,
// or one that never signs); a lossy bus is its frame-loss alarm's, not a forgery.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/security/siphash.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/time/clock.hpp"

namespace dp::security {

using AuthKey = SipKey;

inline constexpr std::uint32_t kAuthIdOffset = 0x400U;  ///< authenticator = data id + this
inline constexpr std::size_t kMaxAuthStreams = 10U;     ///< identifiers one verifier checks
inline constexpr std::size_t kPendingPerStream = 2U;    ///< data frames awaiting authenticator
inline constexpr std::uint8_t kAuthFrameDlc = 8U;
/// Unpaired frames in a row on one stream that are flagged: at 10 % frame loss a pair breaks
/// with p = 0.19, ten in a row with 6e-8 (a 10 Hz stream losing 10 % without end: once in
/// about 19 days); a stream nobody signs is flagged at its tenth frame.
inline constexpr std::uint32_t kUnpairedRunToFlag = 10U;

/// False for the all-zero key (never provisioned). O(1).
[[nodiscard]] bool key_provisioned(const AuthKey& key) noexcept;

/// The full 64-bit SipHash-2-4 tag over identifier, length, data and freshness; the frame
/// carries its low 32 bits. O(dlc).
[[nodiscard]] std::uint64_t auth_tag(const AuthKey& key, const hal::CanFrame& data,
                                     std::uint64_t freshness_ms) noexcept;

/// Freshness in ms from a freshness-clock reading (ns); at least 1. O(1).
[[nodiscard]] constexpr std::uint64_t freshness_ms_of(TimeNs clock_ns) noexcept {
  return clock_ns < kNsPerMs ? 1U : static_cast<std::uint64_t>(clock_ns / kNsPerMs);
}

/// The freshness clock's time: `clock`'s, or the caller's own time when none is given (lock-step
/// simulation, where every node runs on the same clock). O(1).
[[nodiscard]] inline TimeNs freshness_time(const hal::Clock* clock, TimeNs own_ns) noexcept {
  return clock != nullptr ? clock->now_ns() : own_ns;
}

/// Rebuilds a full freshness value from its low 32 bits: the value nearest `now_ms`. O(1).
[[nodiscard]] std::uint64_t expand_freshness(std::uint32_t low, std::uint64_t now_ms) noexcept;

/// One sender's signing side (one key, one freshness sequence over all its identifiers).
class AuthSigner {
 public:
  /// kInvalidArgument for an unprovisioned key. O(1).
  [[nodiscard]] Status init(const AuthKey& key) noexcept;

  /// Writes into `auth` the authenticator of `data` (standard identifier below 0x400) at
  /// freshness-clock time `clock_ns`. kInvalidArgument for a data frame that cannot be secured
  /// or before init; `auth` is then untouched. O(dlc).
  [[nodiscard]] Status sign(const hal::CanFrame& data, TimeNs clock_ns,
                            hal::CanFrame& auth) noexcept;

  [[nodiscard]] std::uint64_t last_freshness_ms() const noexcept { return last_ms_; }
  /// Frames signed with F more than 1 s ahead of the clock (sending faster than 1 per ms).
  [[nodiscard]] const EventCounter& ahead_of_clock() const noexcept { return ahead_; }

 private:
  AuthKey key_{};
  bool initialised_{false};
  std::uint64_t last_ms_{0U};
  EventCounter ahead_{};
};

struct AuthVerifierConfig {
  /// |F - receiver's clock| accepted: the clock skew between nodes plus the delivery delay.
  std::int64_t window_ms{2000};
  /// A data frame without its authenticator after this is dropped as unauthenticated.
  TimeNs pair_timeout_ns{200 * kNsPerMs};
  /// An authenticator that matches none of the held data frames is evidence against them when
  /// one came within this (a sender's pair is on the bus within a millisecond); when they are
  /// all older, their own authenticators are overdue (lost) and it is kept as one whose data
  /// frame was lost or is late. (0, pair_timeout_ns].
  TimeNs fresh_pair_ns{50 * kNsPerMs};
};

/// Every frame offered is counted once: data frames as authentic, unauthenticated or (for now)
/// pending; authenticators as authentic, one of the rejections or (for now) held. Never
/// decrease.
struct AuthStreamCounters {
  EventCounter data_frames;      ///< data frames offered
  EventCounter auth_frames;      ///< authenticators offered
  EventCounter authentic;        ///< pairs verified: the data frame was passed on
  EventCounter reordered;        ///< of those, the authenticator came first (kept, then matched)
  EventCounter unauthenticated;  ///< data frames dropped: no valid authenticator in time
  EventCounter mac_mismatch;     ///< authenticator matching no held data frame
  EventCounter replayed;         ///< good MAC, freshness not newer than the last accepted
  EventCounter stale;            ///< freshness outside the window of the receiver's clock
  EventCounter orphan;           ///< authenticator whose data frame never came in time
  EventCounter wrong_length;     ///< authenticator not 8 bytes, or extended identifier
  EventCounter unpaired_flags;   ///< times a stream reached kUnpairedRunToFlag in a row
};

enum class AuthVerdict : std::uint8_t {
  kNotSecured,  ///< not an identifier of this verifier: pass the frame on unchanged
  kHeld,        ///< a secured data frame, held until its authenticator arrives
  kAuthentic,   ///< an authenticator verified a held frame: decode the frame returned
  kRejected,    ///< counted (and flagged for the alarm); nothing to pass on
};

/// One sender's frames at one receiver: one stream per data identifier.
class AuthVerifier {
 public:
  /// kInvalidArgument for an unprovisioned key, no or more than kMaxAuthStreams identifiers, an
  /// identifier twice or at/above kAuthIdOffset, a window <= 0, a timeout <= 0 or a fresh-pair
  /// time outside (0, timeout].
  /// O(identifiers^2).
  [[nodiscard]] Status init(const AuthKey& key, std::span<const std::uint32_t> data_ids,
                            const AuthVerifierConfig& config) noexcept;

  /// Offers one control-bus frame; `clock_ns` is the freshness clock now. On kAuthentic `out`
  /// holds the verified data frame (with its own receive time): after its authenticator, or
  /// for a data frame whose authenticator came first. kHeld: a data frame awaiting its
  /// authenticator, or an authenticator awaiting its data frame. O(streams + pending x dlc).
  [[nodiscard]] AuthVerdict on_frame(const hal::CanRxFrame& rx, TimeNs clock_ns,
                                     hal::CanRxFrame& out) noexcept;

  /// The receive stage in one call: true if `rx` is to be used (not secured, or the data frame
  /// an authenticator just verified, which then replaces `rx`); false if held or rejected
  /// (counted). O(streams + pending x dlc).
  [[nodiscard]] bool admit(hal::CanRxFrame& rx, TimeNs clock_ns) noexcept;

  /// Once per cycle: drops held data frames and authenticators older than the pair timeout.
  /// O(streams).
  void poll(TimeNs now_ns) noexcept;

  /// Bit k: stream k rejected a frame on evidence, or reached kUnpairedRunToFlag unpaired
  /// frames in a row, since the previous call (see the file comment). O(1).
  [[nodiscard]] std::uint32_t take_rejections() noexcept;

  [[nodiscard]] std::size_t stream_count() const noexcept { return count_; }
  [[nodiscard]] std::uint32_t data_id(std::size_t stream) const noexcept {
    return stream < count_ ? streams_[stream].data_id : 0U;
  }
  /// Stream of a data identifier, or stream_count() if none. O(streams).
  [[nodiscard]] std::size_t stream_of(std::uint32_t data_id) const noexcept;
  [[nodiscard]] const AuthStreamCounters& counters(std::size_t stream) const noexcept {
    return streams_[stream < count_ ? stream : 0U].counters;
  }
  /// The freshness value of the last authenticator accepted on `stream` (0: none yet). O(1).
  [[nodiscard]] std::uint64_t last_accepted_ms(std::size_t stream) const noexcept {
    return stream < count_ ? streams_[stream].last_ms : 0U;
  }
  /// Data frames held now, over all streams. O(streams).
  [[nodiscard]] std::size_t pending() const noexcept;
  /// Authenticators held now (came before their data frame), over all streams: at most one
  /// per stream. O(streams).
  [[nodiscard]] std::size_t pending_authenticators() const noexcept;

 private:
  struct Held {
    bool used{false};
    hal::CanRxFrame rx{};
  };
  /// An authenticator that came before its data frame: its freshness and MAC.
  struct HeldAuth {
    bool used{false};
    TimeNs rx_ns{0};
    std::uint64_t freshness_ms{0U};
    std::uint32_t mac{0U};
  };
  struct Stream {
    std::uint32_t data_id{0U};
    std::uint64_t last_ms{0U};  ///< newest accepted freshness
    std::array<Held, kPendingPerStream> held{};
    HeldAuth held_auth{};
    std::uint32_t unpaired_run{0U};  ///< unpaired frames since the last authentic pair
    AuthStreamCounters counters{};
  };

  AuthVerdict on_data(std::size_t index, const hal::CanRxFrame& rx, hal::CanRxFrame& out) noexcept;
  AuthVerdict on_auth(std::size_t index, const hal::CanRxFrame& rx, TimeNs clock_ns,
                      hal::CanRxFrame& out) noexcept;
  /// A pair verified: `rx` (held data, or just arrived) passes with freshness f. O(pending).
  AuthVerdict accept(std::size_t index, const hal::CanRxFrame& rx, std::uint64_t f,
                     hal::CanRxFrame& out) noexcept;
  AuthVerdict reject(std::size_t index, EventCounter& counter) noexcept;
  /// A frame whose partner never came: counted, flagged only in a run (kUnpairedRunToFlag).
  void unpaired(std::size_t index, EventCounter& counter) noexcept;

  AuthKey key_{};
  AuthVerifierConfig config_{};
  bool initialised_{false};
  std::array<Stream, kMaxAuthStreams> streams_{};
  std::size_t count_{0U};
  std::uint32_t rejections_{0U};
};

}  // namespace dp::security
