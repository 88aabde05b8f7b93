// SidSequence: lost frames of one NMEA 2000 stream (one PGN from one source), from its SID
// (sequence identifier, 0..252, byte 0 of PGNs 127250, 127251, 127257, 130306). A device that
// counts its SID up by one per message lets a receiver count the messages that never came
// (issue 13: a bus that loses frames is one alert, not the timeouts of the sensors behind it).
//
// A frame missing from the sequence is counted lost only once the stream has moved
// kReorderDepth SIDs beyond it without it arriving: a frame delayed behind its successor (a
// gateway or a delay with jitter reorders them) fills its gap and is counted as reordered, not
// lost. A step larger than kMaxStep (an outage the sensor's timeout reports, a restart of the
// device, or a device that does not count its SID: NMEA 2000 leaves that to the device) is a
// resynchronisation: nothing is counted lost, the stream starts again from there. Only a stream
// whose last kTrustSteps steps were in sequence counts losses, so a device that sends a constant
// or random SID never counts any. O(1) per frame, no heap.
#pragma once

#include <cstdint>

namespace dp::protocol {

inline constexpr std::uint32_t kSidModulo = 253U;  ///< SIDs 0..252 (253..255 are reserved)

class SidSequence {
 public:
  static constexpr std::uint32_t kReorderDepth = 8U;  ///< SIDs a late frame may trail by
  /// Larger steps resynchronise: up to 3 frames missing in a row are lost frames, more are an
  /// outage of the stream (a sensor's dropout, its timeout's business, not the bus's). A bus
  /// that loses 30 % of the frames starts a run of 4 or more at 0.6 % of its frames (0.7 x 0.3^4).
  static constexpr std::uint32_t kMaxStep = 4U;
  static constexpr std::uint32_t kTrustSteps = 4U;  ///< in-sequence steps before losses count

  /// Outcome of one frame.
  struct Step {
    std::uint32_t lost{0U};  ///< frames now known lost (they left the reorder window)
    bool counted{false};     ///< the frame was in a trusted sequence (it counts as received)
    bool reordered{false};   ///< it filled an earlier gap
    bool duplicate{false};   ///< its SID was seen already (or not in the window)
    bool resync{false};      ///< too large a step: the sequence starts again
  };

  /// One frame with `sid` (values above 252 are "not available": ignored, returns an empty
  /// step). O(kMaxStep).
  Step on_frame(std::uint32_t sid) noexcept {
    Step s{};
    if (sid >= kSidModulo) {
      return s;
    }
    if (!have_) {
      have_ = true;
      last_ = sid;
      missing_ = 0U;
      trusted_steps_ = 0U;
      return s;
    }
    const std::uint32_t ahead = (sid + kSidModulo - last_) % kSidModulo;
    if (ahead >= 1U && ahead <= kMaxStep) {
      // The frames between last_ and sid are missing for now; bits that leave the window are lost.
      std::uint64_t shifted = missing_;
      std::uint32_t lost = 0U;
      for (std::uint32_t i = 0U; i < ahead; ++i) {
        if ((shifted & (std::uint64_t{1U} << (kReorderDepth - 1U))) != 0U) {
          ++lost;
        }
        shifted = (shifted << 1U) & kWindowMask;
        if (i >= 1U) {
          shifted |= 1U;  // bit 0 is now SID last_ + i, which was skipped
        }
      }
      missing_ = shifted;
      last_ = sid;
      const bool trusted = trusted_steps_ >= kTrustSteps;
      trusted_steps_ = ahead == 1U
                           ? (trusted_steps_ < kTrustSteps ? trusted_steps_ + 1U : kTrustSteps)
                           : trusted_steps_;
      s.counted = trusted;
      s.lost = trusted ? lost : 0U;
      return s;
    }
    const std::uint32_t behind = (last_ + kSidModulo - sid) % kSidModulo;
    if (behind == 0U) {
      s.duplicate = true;
      return s;
    }
    if (behind <= kReorderDepth) {
      // Bit (behind - 1) is SID last_ - behind.
      const std::uint64_t bit = std::uint64_t{1U} << (behind - 1U);
      if ((missing_ & bit) != 0U) {
        missing_ &= ~bit;
        s.reordered = true;
        s.counted = trusted_steps_ >= kTrustSteps;
      } else {
        s.duplicate = true;
      }
      return s;
    }
    // Neither ahead nor just behind: start again from here.
    last_ = sid;
    missing_ = 0U;
    trusted_steps_ = 0U;
    s.resync = true;
    return s;
  }

  /// Forgets the stream (the device left or restarted). O(1).
  void reset() noexcept {
    have_ = false;
    missing_ = 0U;
    trusted_steps_ = 0U;
  }

 private:
  static constexpr std::uint64_t kWindowMask = (std::uint64_t{1U} << kReorderDepth) - 1U;
  bool have_{false};
  std::uint32_t last_{0U};
  std::uint64_t missing_{0U};  ///< bit k: SID last_ - 1 - k has not come (k < kReorderDepth)
  std::uint32_t trusted_steps_{0U};
};

}  // namespace dp::protocol
