// ReplayBus: a recorded control bus as a hal::CanBus, so that dp-station's replay runs the same
// OperatorPanel decoding as the live station. Frames become receivable when the replay time
// reaches their log timestamp and carry that timestamp. A replay cannot command: send() refuses
// every frame (counted in tx_rejected_invalid).
#pragma once

#include <cstddef>
#include <vector>

#include "hal/can/can_bus.hpp"
#include "sim_host/station/bus_log.hpp"

namespace dp::station {

class ReplayBus final : public hal::CanBus {
 public:
  /// The frames must be in time order (read_bus_log). O(1).
  explicit ReplayBus(std::vector<hal::CanRxFrame> frames) : frames_(std::move(frames)) {}

  /// Makes every frame up to log time t receivable. O(1).
  void advance_to(TimeNs t) noexcept { until_ns_ = t; }
  /// Back to the start of the log (for a seek backwards). O(1).
  void rewind() noexcept {
    next_ = 0U;
    until_ns_ = -1;
  }
  [[nodiscard]] TimeNs first_ns() const noexcept {
    return frames_.empty() ? 0 : frames_.front().timestamp_ns;
  }
  [[nodiscard]] TimeNs last_ns() const noexcept {
    return frames_.empty() ? 0 : frames_.back().timestamp_ns;
  }
  [[nodiscard]] std::size_t size() const noexcept { return frames_.size(); }
  [[nodiscard]] std::size_t position() const noexcept { return next_; }

  /// Refused: a log has no one to send to. O(1).
  Status send(const hal::CanFrame& /*frame*/, TimeNs /*deadline_ns*/) noexcept override {
    stats_.tx_rejected_invalid.increment();
    return Status::kInvalidArgument;
  }
  Status flush(TimeNs /*now_ns*/) noexcept override { return Status::kOk; }
  /// The next frame at or before the replay time. O(1).
  Status receive(hal::CanRxFrame& out) noexcept override {
    if (next_ >= frames_.size() || frames_[next_].timestamp_ns > until_ns_) {
      return Status::kWouldBlock;
    }
    out = frames_[next_++];
    stats_.rx_frames.increment();
    return Status::kOk;
  }
  [[nodiscard]] hal::CanBusState state() const noexcept override {
    return hal::CanBusState::kActive;
  }
  [[nodiscard]] const hal::CanBusStats& stats() const noexcept override { return stats_; }

 private:
  std::vector<hal::CanRxFrame> frames_;
  std::size_t next_{0U};
  TimeNs until_ns_{-1};
  hal::CanBusStats stats_{};
};

/// The control bus of a log: the frames of the interface that carries DpStatus (0x180), or of
/// `interface_name` if given. Throws std::runtime_error if there is none. O(frames).
[[nodiscard]] std::vector<hal::CanRxFrame> control_bus_frames(const std::vector<LoggedFrame>& log,
                                                              const std::string& interface_name,
                                                              std::string& chosen);

/// The sensor bus of a log: the frames of `interface_name`, or (empty name) of the interface
/// that carries 29-bit (NMEA 2000) frames and is not `control`; empty if the log has none (the
/// page then shows no wind). O(frames).
[[nodiscard]] std::vector<hal::CanRxFrame> sensor_bus_frames(const std::vector<LoggedFrame>& log,
                                                             const std::string& interface_name,
                                                             const std::string& control,
                                                             std::string& chosen);

}  // namespace dp::station
