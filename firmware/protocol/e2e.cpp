#include "firmware/protocol/e2e.hpp"

namespace dp::protocol {

namespace {
constexpr std::uint8_t kCounterMask = 0x0FU;

std::uint8_t crc8_update(std::uint8_t crc, std::uint8_t byte) noexcept {
  crc = static_cast<std::uint8_t>(crc ^ byte);
  for (int i = 0; i < 8; ++i) {
    const unsigned shifted = static_cast<unsigned>(crc) << 1U;
    crc = static_cast<std::uint8_t>((crc & 0x80U) != 0U ? (shifted ^ 0x1DU) : shifted);
  }
  return crc;
}
}  // namespace

std::uint8_t crc8_sae_j1850(const std::uint8_t* bytes, std::size_t len) noexcept {
  std::uint8_t crc = 0xFFU;
  for (std::size_t i = 0U; i < len; ++i) {
    crc = crc8_update(crc, bytes[i]);
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

std::uint8_t e2e_crc8(std::uint16_t data_id, const Payload& payload, std::uint8_t dlc) noexcept {
  std::uint8_t crc = 0xFFU;
  crc = crc8_update(crc, static_cast<std::uint8_t>(data_id & 0xFFU));
  crc = crc8_update(crc, static_cast<std::uint8_t>(data_id >> 8U));
  for (std::size_t i = 1U; i < dlc && i < payload.size(); ++i) {
    crc = crc8_update(crc, payload[i]);
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

Status E2eSender::protect(Payload& payload, std::uint8_t dlc) noexcept {
  if (dlc < 2U || dlc > payload.size()) {
    return Status::kInvalidArgument;
  }
  payload[1] = static_cast<std::uint8_t>((payload[1] & ~kCounterMask) | counter_);
  counter_ = static_cast<std::uint8_t>((counter_ + 1U) & kCounterMask);
  payload[0] = e2e_crc8(data_id_, payload, dlc);
  return Status::kOk;
}

Status E2eReceiver::init(const E2eReceiverConfig& config) noexcept {
  if (config.timeout_ns <= 0 || config.max_delta < 1U || config.max_delta > 14U ||
      config.expected_dlc < 2U || config.expected_dlc > 8U) {
    return Status::kInvalidArgument;
  }
  config_ = config;
  initialised_ = true;
  state_ = E2eState::kInitial;
  valid_ = false;
  have_counter_ = false;
  in_sequence_ = 0U;
  return Status::kOk;
}

E2eState E2eReceiver::on_frame(const Payload& payload, std::uint8_t dlc, TimeNs now_ns) noexcept {
  if (!initialised_) {
    return E2eState::kError;
  }
  if (dlc != config_.expected_dlc) {
    counters_.length_errors.increment();
    state_ = E2eState::kError;
    return state_;
  }
  if (e2e_crc8(config_.data_id, payload, dlc) != payload[0]) {
    counters_.crc_errors.increment();
    state_ = E2eState::kError;
    return state_;
  }
  const auto counter = static_cast<std::uint8_t>(payload[1] & kCounterMask);
  if (!have_counter_) {
    // First frame (or first after a timeout): accepted as the start of a sequence, but the
    // source becomes valid only after sync_frames in-sequence frames.
    have_counter_ = true;
    last_counter_ = counter;
    in_sequence_ = 1U;
    last_ok_ns_ = now_ns;
    counters_.ok.increment();
    state_ = E2eState::kOk;
    valid_ = in_sequence_ >= config_.sync_frames;
    return state_;
  }
  const auto delta = static_cast<std::uint8_t>((counter - last_counter_) & kCounterMask);
  if (delta == 0U) {
    counters_.repeated.increment();
    state_ = E2eState::kRepeated;
    return state_;  // stale copy: neither fresh data nor a reason to drop validity
  }
  last_counter_ = counter;
  if (delta > config_.max_delta) {
    counters_.wrong_sequence.increment();
    state_ = E2eState::kWrongSequence;
    valid_ = false;
    in_sequence_ = 1U;  // this frame starts a new sequence
    return state_;
  }
  if (delta > 1U) {
    counters_.lost_frames.add(static_cast<std::uint32_t>(delta - 1U));
  }
  counters_.ok.increment();
  last_ok_ns_ = now_ns;
  if (in_sequence_ < 255U) {
    ++in_sequence_;
  }
  valid_ = in_sequence_ >= config_.sync_frames;
  state_ = E2eState::kOk;
  return state_;
}

void E2eReceiver::resync() noexcept {
  if (initialised_ && have_counter_) {
    counters_.resyncs.increment();
    have_counter_ = false;
    in_sequence_ = 0U;
  }
}

void E2eReceiver::poll(TimeNs now_ns) noexcept {
  if (!initialised_ || state_ == E2eState::kTimedOut) {
    return;
  }
  const bool ever = have_counter_;
  if (ever && now_ns - last_ok_ns_ > config_.timeout_ns) {
    counters_.timeouts.increment();
    state_ = E2eState::kTimedOut;
    valid_ = false;
    have_counter_ = false;  // the next frame starts a new sequence
    in_sequence_ = 0U;
  }
}

}  // namespace dp::protocol
