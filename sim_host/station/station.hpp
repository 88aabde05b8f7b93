// Station: the operator station's model of the control bus. It runs an OperatorPanel (the
// firmware's decoding, E2E checks, signing and command policy: the same code as dpctl) over a
// hal::CanBus (SocketCAN live, ReplayBus for a log), keeps what the page shows over time (the
// footprint trail, the 10 min trends) and follows each operator command until dpfw's echo
// confirms or refuses it. Not thread-safe: dp-station's server holds one lock around it.
//
// Units: positions in m of the DP datum's NED frame, headings in degrees clockwise from north
// on the page (rad inside), thrust in kN and kN m; times in s of the bus clock (monotonic since
// the station started, or the log's own time in a replay).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/operator/operator_panel.hpp"
#include "sim_host/station/vessel_view.hpp"

namespace dp::station {

struct StationConfig {
  TimeNs trail_ns{TimeNs{600} * kNsPerS};  ///< footprint trail kept (the last N minutes)
  TimeNs trail_step_ns{1 * kNsPerS};       ///< one trail point per this much time
  TimeNs trend_ns{TimeNs{600} * kNsPerS};  ///< trends kept (issue 18: 10 min)
  TimeNs trend_step_ns{1 * kNsPerS};
  TimeNs command_timeout_ns{15 * kNsPerS};  ///< a command not confirmed by then: "no echo"
  std::size_t command_history{12U};
  TimeNs wind_timeout_ns{3 * kNsPerS};  ///< the wind shown is older than this: none
};

enum class CommandAction : std::uint8_t { kEngage, kStandby, kSetpoint, kOffset, kAck, kAckAll };

struct CommandRequest {
  CommandAction action{CommandAction::kEngage};
  double north_m{0.0};  ///< setpoint: absolute; offset: from the present estimate
  double east_m{0.0};
  double heading_deg{0.0};
  std::uint8_t alarm_bit{0U};  ///< ack
  std::uint8_t unit{0xFFU};    ///< ack: 0-based unit, 0xFF every unit of the alert
};

/// Why a command was not sent (the HTTP status the server answers with, and the text).
struct SubmitResult {
  bool sent{false};
  int http_status{200};
  std::string message;
  std::uint32_t id{0U};
};

enum class CommandState : std::uint8_t { kPending, kConfirmed, kRefused, kNoEcho, kSuperseded };

struct CommandRecord {
  std::uint32_t id{0U};
  CommandAction action{CommandAction::kEngage};
  std::string user;
  std::string text;  ///< what was asked, as the operator reads it
  CommandState state{CommandState::kPending};
  std::string detail;  ///< confirmation or refusal reason
  TimeNs requested_ns{0};
  TimeNs settled_ns{-1};
  app::SetpointReport want{};  ///< setpoint and offset: what dpfw must hold
  std::uint8_t alarm_bit{0U};  ///< ack: the alert dpfw's DpAlertEvent must echo
  std::uint8_t unit{0xFFU};    ///< ack: its 0-based unit, 0xFF every unit
};

struct StationCounters {
  std::uint64_t cycles{0U};
  std::uint64_t commands_submitted{0U};
  std::uint64_t commands_refused_by_station{0U};  ///< not sent (no estimate, bad value, ...)
  std::uint64_t commands_confirmed{0U};
  std::uint64_t commands_refused_by_dpfw{0U};
  std::uint64_t commands_no_echo{0U};
  std::uint64_t commands_superseded{0U};
};

class Station {
 public:
  /// `bus` outlives the station. The panel is initialised here; init() reports its status.
  /// `sensor_bus` (may be null) is the sensor bus, read for the anemometer's wind (the control
  /// bus carries no wind or current); the station never sends on it.
  Station(hal::CanBus& bus, const op::OperatorPanelConfig& panel, VesselView vessel,
          StationConfig cfg, std::string bus_name, bool replay, hal::CanBus* sensor_bus = nullptr);

  /// kOk, or the panel's refusal of its config. O(1).
  [[nodiscard]] Status init();
  /// Forgets everything seen (a replay seeking backwards). O(history).
  [[nodiscard]] Status reset();

  /// One cycle at bus time now: panel (send, receive), trail, trends, command follow-up.
  /// O(frames + thrusters + commands).
  [[nodiscard]] Status run_cycle(TimeNs now_ns);

  /// Checks and sends an operator command (signed by the panel). O(1).
  [[nodiscard]] SubmitResult submit(const CommandRequest& c, const std::string& user,
                                    TimeNs now_ns);

  /// What changes each status frame (mode, estimate, setpoint, thrusters, alerts, commands).
  [[nodiscard]] nlohmann::json live_json(TimeNs now_ns) const;
  /// The trail and trends (sent about once a second). O(history).
  [[nodiscard]] nlohmann::json history_json() const;
  /// The vessel outline and thruster layout (sent once). O(thrusters).
  [[nodiscard]] nlohmann::json vessel_json() const;

  [[nodiscard]] const op::OperatorPanel& panel() const noexcept { return *panel_; }
  [[nodiscard]] const StationCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool can_command() const noexcept { return !replay_ && panel_->can_command(); }

  struct TrailPoint {
    double t_s;
    double north_m;
    double east_m;
    double heading_rad;
  };
  struct TrendPoint {
    double t_s;
    double position_error_m;  ///< NaN without estimate and setpoint
    double heading_error_deg;
    double surge_kN;
    double sway_kN;
    double yaw_kNm;
  };
  [[nodiscard]] const std::deque<TrailPoint>& trail() const noexcept { return trail_; }

 private:
  void record_history(TimeNs now_ns);
  void read_sensor_bus();
  void follow_commands(TimeNs now_ns);
  void settle(CommandRecord& r, CommandState s, std::string detail, TimeNs now_ns);
  [[nodiscard]] double seconds(TimeNs t) const noexcept;

  hal::CanBus& bus_;
  op::OperatorPanelConfig panel_cfg_;
  std::unique_ptr<op::OperatorPanel> panel_;
  VesselView vessel_;
  StationConfig cfg_;
  std::string bus_name_;
  bool replay_{false};
  TimeNs epoch_ns_{-1};  ///< live: the first cycle's time (times on the page count from it)
  TimeNs last_now_ns_{-1};
  TimeNs next_trail_ns_{-1};
  TimeNs next_trend_ns_{-1};
  std::deque<TrailPoint> trail_;
  std::deque<TrendPoint> trends_;
  std::deque<CommandRecord> commands_;
  std::uint32_t next_id_{1U};
  hal::CanBus* sensor_bus_{nullptr};
  app::FrameDecoder sensor_decoder_{};
  std::unique_ptr<app::Inputs> sensor_inputs_;
  std::uint64_t sensor_frames_{0U};
  std::uint64_t sensor_rejected_{0U};  ///< sensor frames the decoder refused (unknown source, ...)
  StationCounters counters_{};
};

[[nodiscard]] const char* to_string(CommandAction a) noexcept;
[[nodiscard]] const char* to_string(CommandState s) noexcept;

}  // namespace dp::station
