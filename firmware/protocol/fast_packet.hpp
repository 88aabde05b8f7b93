// NMEA 2000 fast packet reassembly (issue 14): a PGN of up to 223 bytes sent as up to 32 CAN
// frames of one (source, PGN) stream. Every frame's byte 0 is the sequence id (bits 5-7, the
// same in all frames of one packet, the next packet's differs) and the frame counter (bits 0-4);
// frame 0 carries the total length in byte 1 and the first 6 data bytes, frame n >= 1 the next
// 7 (NMEA 2000 Appendix B / IEC 61162-3; the layout as canboat documents it). A packet is
// delivered only whole: every frame of it in order, one sequence id, within the timeout of its
// first frame. Anything else is dropped and counted, never delivered in part:
//   - a frame n >= 1 with no packet started for its stream, or out of order, or with another
//     sequence id (a lost frame, or a frame of another packet): the packet being assembled is
//     dropped too;
//   - a frame 0 while a packet of that stream is unfinished: the old one is dropped (counted),
//     the new one starts;
//   - a length above kMaxFastPacketBytes or zero; more streams at once than kFastPacketSlots.
// Fixed storage, no heap; the counters never decrease (libcanard's rule).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::protocol {

/// The fast-packet maximum: 6 bytes in frame 0 and 7 in each of frames 1..31.
inline constexpr std::size_t kMaxFastPacketBytes = 223U;
/// Streams assembled at once (source address x PGN): the sensor bus's GNSS units with room.
inline constexpr std::size_t kFastPacketSlots = 8U;

struct FastPacket {
  std::uint32_t pgn{0U};
  std::uint8_t source{0U};
  std::uint8_t sequence{0U};  ///< the packet's sequence id, 0..7
  TimeNs first_frame_ns{0};   ///< receive time of frame 0
  std::size_t length{0U};     ///< bytes in data
  std::array<std::uint8_t, kMaxFastPacketBytes> data{};
};

struct FastPacketCounters {
  EventCounter frames;          ///< every frame offered
  EventCounter completed;       ///< packets delivered whole
  EventCounter not_started;     ///< a frame n >= 1 with no packet of its stream in assembly
  EventCounter out_of_order;    ///< a frame not the next one expected (a loss): packet dropped
  EventCounter wrong_sequence;  ///< a frame of another sequence id: packet dropped
  EventCounter restarted;       ///< a frame 0 while a packet of the stream was unfinished
  EventCounter timed_out;       ///< a packet unfinished after the timeout: dropped
  EventCounter bad_length;      ///< frame 0 saying 0 or more than kMaxFastPacketBytes bytes
  EventCounter short_frame;     ///< DLC below 2 (frame 0) or 1 (frame n): nothing to take
  EventCounter no_slot;         ///< a new stream while kFastPacketSlots are assembling
};

/// The frames of one packet, as a sender sends them (the identifier is the caller's).
inline constexpr std::size_t kMaxFastPacketFrames = 32U;
using FastPacketFrames = std::array<hal::CanFrame, kMaxFastPacketFrames>;

/// Splits `length` bytes into fast-packet frames with sequence id `sequence` (0..7): frame 0
/// with the length and 6 bytes, then 7 per frame, the last padded with 0xFF, every frame DLC 8.
/// Returns the frame count, 0 if length is 0 or above kMaxFastPacketBytes or sequence > 7.
/// O(length).
[[nodiscard]] std::size_t split_fast_packet(std::uint8_t sequence, const std::uint8_t* data,
                                            std::size_t length, FastPacketFrames& out) noexcept;

class FastPacketAssembler {
 public:
  /// `timeout_ns`: how long after its frame 0 a packet may take to complete (> 0). The standard
  /// allows 750 ms between frames of one packet; senders send them back to back. O(slots).
  [[nodiscard]] Status init(TimeNs timeout_ns) noexcept;

  /// One frame of `pgn` from `source` (the caller knows the PGN is a fast packet). Returns
  /// kOk and fills `out` when this frame completes a packet, kWouldBlock when the frame was
  /// taken and the packet is not complete yet, kInvalidArgument when the frame was dropped
  /// (counted); kNotInitialised before init(). O(slots + 8).
  [[nodiscard]] Status on_frame(std::uint32_t pgn, std::uint8_t source, const hal::CanRxFrame& rx,
                                FastPacket& out) noexcept;

  /// Drops the packets whose first frame is older than the timeout (counted). O(slots).
  void poll(TimeNs now_ns) noexcept;

  [[nodiscard]] const FastPacketCounters& counters() const noexcept { return counters_; }
  /// Streams with a packet in assembly. O(slots).
  [[nodiscard]] std::size_t in_progress() const noexcept;

 private:
  struct Slot {
    bool busy{false};
    std::uint8_t next_frame{0U};  ///< the frame counter expected next
    std::size_t received{0U};     ///< data bytes taken so far
    FastPacket packet{};
  };
  [[nodiscard]] Slot* find(std::uint32_t pgn, std::uint8_t source) noexcept;
  [[nodiscard]] Slot* free_slot() noexcept;

  std::array<Slot, kFastPacketSlots> slots_{};
  TimeNs timeout_ns_{0};
  bool initialised_{false};
  FastPacketCounters counters_{};
};

}  // namespace dp::protocol
