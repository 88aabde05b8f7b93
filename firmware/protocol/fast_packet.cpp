#include "firmware/protocol/fast_packet.hpp"

#include <algorithm>

namespace dp::protocol {

namespace {
constexpr std::size_t kFirstFrameBytes = 6U;  // frame 0: sequence/counter, length, 6 data bytes
constexpr std::size_t kNextFrameBytes = 7U;   // frame n: sequence/counter, 7 data bytes
constexpr std::uint8_t kMaxFrameCounter = 31U;
}  // namespace

std::size_t split_fast_packet(std::uint8_t sequence, const std::uint8_t* data, std::size_t length,
                              FastPacketFrames& out) noexcept {
  if (length == 0U || length > kMaxFastPacketBytes || sequence > 7U || data == nullptr) {
    return 0U;
  }
  std::size_t taken = 0U;
  std::size_t n = 0U;
  while (taken < length) {
    hal::CanFrame& f = out[n];
    f.dlc = 8U;
    f.data.fill(0xFFU);
    f.data[0] = static_cast<std::uint8_t>((std::size_t{sequence} << 5U) | n);
    std::size_t at = 1U;
    if (n == 0U) {
      f.data[1] = static_cast<std::uint8_t>(length);
      at = 2U;
    }
    const std::size_t take = std::min(f.data.size() - at, length - taken);
    std::copy_n(data + taken, take, f.data.begin() + static_cast<std::ptrdiff_t>(at));
    taken += take;
    ++n;
  }
  return n;
}

Status FastPacketAssembler::init(TimeNs timeout_ns) noexcept {
  if (timeout_ns <= 0) {
    return Status::kInvalidArgument;
  }
  slots_ = {};
  timeout_ns_ = timeout_ns;
  initialised_ = true;
  return Status::kOk;
}

FastPacketAssembler::Slot* FastPacketAssembler::find(std::uint32_t pgn,
                                                     std::uint8_t source) noexcept {
  for (Slot& s : slots_) {
    if (s.busy && s.packet.pgn == pgn && s.packet.source == source) {
      return &s;
    }
  }
  return nullptr;
}

FastPacketAssembler::Slot* FastPacketAssembler::free_slot() noexcept {
  for (Slot& s : slots_) {
    if (!s.busy) {
      return &s;
    }
  }
  return nullptr;
}

std::size_t FastPacketAssembler::in_progress() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.busy; }));
}

void FastPacketAssembler::poll(TimeNs now_ns) noexcept {
  for (Slot& s : slots_) {
    if (s.busy && now_ns - s.packet.first_frame_ns > timeout_ns_) {
      s.busy = false;
      counters_.timed_out.increment();
    }
  }
}

Status FastPacketAssembler::on_frame(std::uint32_t pgn, std::uint8_t source,
                                     const hal::CanRxFrame& rx, FastPacket& out) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  counters_.frames.increment();
  const hal::CanFrame& f = rx.frame;
  const std::size_t dlc = std::min<std::size_t>(f.dlc, f.data.size());
  if (dlc < 1U) {
    counters_.short_frame.increment();
    return Status::kInvalidArgument;
  }
  const auto sequence = static_cast<std::uint8_t>(f.data[0] >> 5U);
  const auto frame_no = static_cast<std::uint8_t>(f.data[0] & 0x1FU);
  Slot* slot = find(pgn, source);
  // A stale packet of this stream is dropped before the frame is looked at.
  if (slot != nullptr && rx.timestamp_ns - slot->packet.first_frame_ns > timeout_ns_) {
    slot->busy = false;
    counters_.timed_out.increment();
    slot = nullptr;
  }
  if (frame_no == 0U) {
    if (dlc < 2U) {
      counters_.short_frame.increment();
      return Status::kInvalidArgument;
    }
    const std::size_t length = f.data[1];
    if (length == 0U || length > kMaxFastPacketBytes) {
      counters_.bad_length.increment();
      if (slot != nullptr) {
        slot->busy = false;  // the stream's sender started anew: the old packet is gone
        counters_.restarted.increment();
      }
      return Status::kInvalidArgument;
    }
    if (slot != nullptr) {
      counters_.restarted.increment();  // the unfinished packet is dropped
    } else {
      slot = free_slot();
      if (slot == nullptr) {
        counters_.no_slot.increment();
        return Status::kInvalidArgument;
      }
    }
    slot->busy = true;
    slot->packet.pgn = pgn;
    slot->packet.source = source;
    slot->packet.sequence = sequence;
    slot->packet.first_frame_ns = rx.timestamp_ns;
    slot->packet.length = length;
    const std::size_t take = std::min({kFirstFrameBytes, length, dlc - 2U});
    std::copy_n(f.data.begin() + 2, take, slot->packet.data.begin());
    slot->received = take;
    slot->next_frame = 1U;
  } else {
    if (slot == nullptr) {
      counters_.not_started.increment();
      return Status::kInvalidArgument;
    }
    if (sequence != slot->packet.sequence) {
      slot->busy = false;
      counters_.wrong_sequence.increment();
      return Status::kInvalidArgument;
    }
    if (frame_no != slot->next_frame || frame_no > kMaxFrameCounter) {
      slot->busy = false;
      counters_.out_of_order.increment();
      return Status::kInvalidArgument;
    }
    const std::size_t want = slot->packet.length - slot->received;
    const std::size_t take = std::min({kNextFrameBytes, want, dlc - 1U});
    std::copy_n(f.data.begin() + 1, take,
                slot->packet.data.begin() + static_cast<std::ptrdiff_t>(slot->received));
    slot->received += take;
    slot->next_frame = static_cast<std::uint8_t>(frame_no + 1U);
  }
  if (slot->received < slot->packet.length) {
    // A short frame that is not the last one leaves a gap: the next frame is then "out of
    // order" for the bytes, so it is dropped here instead of delivering shifted data.
    const bool last_capacity = slot->next_frame > kMaxFrameCounter;
    const std::size_t expected =
        kFirstFrameBytes + (static_cast<std::size_t>(slot->next_frame) - 1U) * kNextFrameBytes;
    if (last_capacity || slot->received != std::min(expected, slot->packet.length)) {
      slot->busy = false;
      counters_.short_frame.increment();
      return Status::kInvalidArgument;
    }
    return Status::kWouldBlock;
  }
  out = slot->packet;
  slot->busy = false;
  counters_.completed.increment();
  return Status::kOk;
}

}  // namespace dp::protocol
