// FrameEncoder: the "encode" stage. Typed outputs to control-bus frames with E2E protection
// (one alive counter per message). Values are clamped to the frame's range and counted, and a
// non-finite thruster demand becomes a disabled zero command (counted): a drive must never
// receive a frame it would have to guess about.
#pragma once

#include <array>

#include "firmware/app/alert_manager.hpp"
#include "firmware/app/outputs.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/version/version_fields.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::app {

struct EncoderCounters {
  EventCounter frames;
  EventCounter clamped;     ///< a value outside its signal's range was clamped
  EventCounter non_finite;  ///< a NaN/inf replaced by a safe value
};

class FrameEncoder {
 public:
  FrameEncoder() noexcept;

  /// ThrusterCommand<k>. kInvalidArgument for k >= 8. O(signals).
  Status thruster_command(std::size_t k, const ThrusterCommand& cmd, hal::CanFrame& out) noexcept;
  Status dp_status(const DpStatus& s, hal::CanFrame& out) noexcept;
  Status estimate_position(const EstimateReport& e, hal::CanFrame& out) noexcept;
  Status estimate_motion(const EstimateReport& e, hal::CanFrame& out) noexcept;
  Status cycle_stats(const CycleStatsReport& c, hal::CanFrame& out) noexcept;
  /// DpSetpoint: the setpoint held (heading wrapped to [0, 2 pi)). O(signals).
  Status setpoint(const SetpointReport& s, hal::CanFrame& out) noexcept;
  /// DpCommandEcho: the outcome of the operator command taken this cycle. O(signals).
  Status command_echo(const CommandEchoReport& c, hal::CanFrame& out) noexcept;
  /// DpAlertEvent of one alert: a change (repeat false) or a standing alert repeated. The
  /// time goes out modulo the field's range (19.4 days). O(signals).
  Status alert_event(const AlertChange& c, bool repeat, hal::CanFrame& out) noexcept;
  /// DpEnvironment: the observer's bias (issue 18). O(signals).
  Status environment(const EnvironmentReport& e, hal::CanFrame& out) noexcept;
  /// DpDatum: the local NED origin (issue 14). O(signals).
  Status datum(const DatumReport& d, hal::CanFrame& out) noexcept;
  /// DpVersion: the software version and commit (issue 15). O(signals).
  [[nodiscard]] Status version(const VersionFields& v, hal::CanFrame& out) noexcept;
  /// DpRedundancyA/B (instance 0/1) of a redundant pair (redundancy.hpp). kInvalidArgument for
  /// an instance beyond B. O(signals).
  Status redundancy(std::uint8_t instance, const RedundancyReport& r, hal::CanFrame& out) noexcept;
  /// A redundant pair's standby saw its peer send frame `id` with alive counter `counter`: the
  /// stream of that identifier continues after it when this node sends it. false for an
  /// identifier this encoder does not send. O(streams).
  bool follow(std::uint32_t id, std::uint8_t counter) noexcept;
  /// CiA 301 heartbeat of `node` with `state` (5 = operational, 127 = pre-operational).
  static Status heartbeat(std::uint8_t node, std::uint8_t state, hal::CanFrame& out) noexcept;

  [[nodiscard]] const EncoderCounters& counters() const noexcept { return counters_; }

 private:
  void put(const protocol::MessageSpec& m, const char* signal, double value,
           protocol::Payload& p) noexcept;
  Status finish(const protocol::MessageSpec& m, protocol::E2eSender& sender,
                const protocol::Payload& p, hal::CanFrame& out) noexcept;

  std::array<protocol::E2eSender, dp::kMaxThrusters> thruster_tx_;
  protocol::E2eSender status_tx_;
  protocol::E2eSender position_tx_;
  protocol::E2eSender motion_tx_;
  protocol::E2eSender cycle_tx_;
  protocol::E2eSender alert_tx_;
  protocol::E2eSender version_tx_;
  protocol::E2eSender setpoint_tx_;
  protocol::E2eSender echo_tx_;
  protocol::E2eSender environment_tx_;
  protocol::E2eSender datum_tx_;
  std::array<protocol::E2eSender, 2> redundancy_tx_;
  EncoderCounters counters_{};
};

}  // namespace dp::app
