// End-to-end protection of control-bus frames (the AUTOSAR E2E pattern, profile-1-like):
//   byte 0        CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over the 16-bit data ID
//                 (low byte, then high byte) and payload bytes 1..dlc-1;
//   byte 1 [3:0]  4-bit alive counter, +1 per transmission, wrapping 15 -> 0.
// The data ID is the frame's CAN identifier, so a frame copied to another identifier fails
// the CRC. A receiver keeps one state per source and lets data through only while the source
// is valid.
#pragma once

#include <cstdint>

#include "firmware/protocol/signal_codec.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::protocol {

/// CRC-8/SAE-J1850 of data ID and payload[1..dlc-1]. O(dlc).
[[nodiscard]] std::uint8_t e2e_crc8(std::uint16_t data_id, const Payload& payload,
                                    std::uint8_t dlc) noexcept;

/// CRC-8/SAE-J1850 of an arbitrary byte string ("123456789" gives 0x4B). O(len).
[[nodiscard]] std::uint8_t crc8_sae_j1850(const std::uint8_t* bytes, std::size_t len) noexcept;

/// Sender side: one per transmitted message.
class E2eSender {
 public:
  explicit constexpr E2eSender(std::uint16_t data_id) noexcept : data_id_{data_id} {}
  /// Writes the next alive counter and the CRC into a payload whose other bytes are final.
  /// kInvalidArgument for dlc < 2. O(dlc).
  Status protect(Payload& payload, std::uint8_t dlc) noexcept;
  /// The next frame carries `counter` + 1: a redundant controller taking over a stream its peer
  /// sent continues the peer's sequence, so the receivers stay in sequence. O(1).
  void continue_after(std::uint8_t counter) noexcept {
    counter_ = static_cast<std::uint8_t>((counter + 1U) & 0x0FU);
  }
  [[nodiscard]] std::uint16_t data_id() const noexcept { return data_id_; }

 private:
  std::uint16_t data_id_;
  std::uint8_t counter_{0U};
};

enum class E2eState : std::uint8_t {
  kInitial,        ///< Nothing received yet.
  kOk,             ///< Fresh, in sequence, CRC good.
  kRepeated,       ///< Same counter as the last accepted frame: not fresh.
  kWrongSequence,  ///< Counter jumped by more than max_delta (frames lost or reordered).
  kError,          ///< CRC or length wrong.
  kTimedOut,       ///< No valid frame for longer than the timeout.
};

[[nodiscard]] constexpr const char* to_string(E2eState s) noexcept {
  switch (s) {
    case E2eState::kInitial:
      return "initial";
    case E2eState::kOk:
      return "ok";
    case E2eState::kRepeated:
      return "repeated";
    case E2eState::kWrongSequence:
      return "wrong_sequence";
    case E2eState::kError:
      return "error";
    case E2eState::kTimedOut:
      return "timed_out";
  }
  return "unknown";
}

struct E2eReceiverConfig {
  std::uint16_t data_id{0U};
  std::uint8_t expected_dlc{8U};
  std::uint8_t max_delta{2U};    ///< counter steps accepted as OK (1 = no loss tolerated)
  std::uint8_t sync_frames{2U};  ///< in-sequence frames needed to become valid again
  TimeNs timeout_ns{500 * kNsPerMs};
};

struct E2eCounters {
  EventCounter ok;
  EventCounter repeated;
  EventCounter wrong_sequence;
  EventCounter crc_errors;
  EventCounter length_errors;
  EventCounter timeouts;     ///< transitions into kTimedOut
  EventCounter lost_frames;  ///< counter gaps inside max_delta (accepted, but counted)
  EventCounter resyncs;      ///< gaps of unknown length (resync()): a new sequence began
};

/// Receiver side: one per (message, source). O(dlc) per frame, O(1) per poll.
class E2eReceiver {
 public:
  /// kInvalidArgument for a zero timeout, max_delta outside 1..14 or dlc outside 2..8.
  Status init(const E2eReceiverConfig& config) noexcept;

  /// Checks a received frame and returns its verdict. The data may be used only if the
  /// verdict is kOk *and* valid() is true (a source re-synchronising after a sequence error
  /// delivers kOk frames before it is valid again).
  E2eState on_frame(const Payload& payload, std::uint8_t dlc, TimeNs now_ns) noexcept;

  /// Call once per cycle: times the source out when it has been silent for too long.
  void poll(TimeNs now_ns) noexcept;

  /// Frames of this source may have been lost unseen (the receive queue overflowed): the 4-bit
  /// counter cannot tell 16 + k lost frames from k, so the next frame starts a new sequence, as
  /// after a timeout (valid again after sync_frames). O(1).
  void resync() noexcept;

  [[nodiscard]] bool valid() const noexcept { return valid_; }
  [[nodiscard]] E2eState state() const noexcept { return state_; }
  [[nodiscard]] const E2eCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] TimeNs last_ok_ns() const noexcept { return last_ok_ns_; }

 private:
  E2eReceiverConfig config_{};
  bool initialised_{false};
  E2eState state_{E2eState::kInitial};
  bool valid_{false};
  bool have_counter_{false};
  std::uint8_t last_counter_{0U};
  std::uint8_t in_sequence_{0U};
  TimeNs last_ok_ns_{0};
  E2eCounters counters_{};
};

}  // namespace dp::protocol
