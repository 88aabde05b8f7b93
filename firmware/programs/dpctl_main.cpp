// dpctl: operator CLI on the control bus (OperatorPanel over SocketCAN).
//
//   dpctl [--if IF] [--timeout-s S] [--time-scale K] engage
//   dpctl ... standby
//   dpctl ... setpoint NORTH_M EAST_M HEADING_DEG
//   dpctl ... move [--north M] [--east M] [--heading DEG]
//   dpctl ... goto LAT_DEG LON_DEG HEADING_DEG
//   dpctl ... status [--follow]
//   dpctl ... panel
//   dpctl ... reset-thrusters
//   dpctl ... alerts
//   dpctl ... ack NAME[:UNIT] | ack --all
//   dpctl --version
//
// engage: waits for the DP estimate, requests DP with the setpoint at the present estimate and
// waits until DpStatus shows DP (or DP degraded); standby: requests STANDBY and waits for it;
// setpoint: sends the setpoint (mode unchanged) and waits for dpfw's echo of one of its own
// commands (DpCommandEcho, named by the command's authenticated freshness) and for DpSetpoint to
// hold it: "confirmed", or "REFUSED (reason)" as dpfw echoed it (issue 16); move: the
// same with the setpoint at the present estimate plus the offsets (north and east in m, NED;
// heading in degrees, clockwise positive; at least one given), printed before it is sent; goto:
// the same with an absolute setpoint, latitude and longitude in degrees (WGS-84, north and east
// positive) converted to metres from the datum dpfw publishes (DpDatum; issue 14) with the
// estimator's own flat-earth frame, printed before it is sent; status:
// prints the decoded DpStatus with alarm names, the estimate, the setpoint dpfw holds and the
// error to it, the outcome of the last command, each thruster's command and feedback, the cycle
// statistics, dpfw's version and the standing alerts as `alerts` lists them (--follow:
// once per second until SIGINT/SIGTERM; status and alerts send no operator heartbeat: watching
// is not being the panel); panel: stays on the bus as the operator panel (its heartbeat, which
// dpfw supervises) and prints the status once per second until SIGINT/SIGTERM; reset-thrusters:
// sends the operator's reset of latched thruster mismatches (alarm thruster_mismatch; no setpoint
// is sent) and is confirmed when the alarm is clear in five status frames in a row (a unit still
// faulty is caught again by dpfw a few seconds later: watch `status`); alerts: lists the standing
// alerts (priority, name, unit, state, time raised) from dpfw's DpAlertEvent repetitions, once
// round the list; ack: sends the operator's acknowledgement of one alert (NAME as `status` prints
// it, UNIT 1-based as dpfw's log prints it; no UNIT: every unit of that alert) or of all (--all),
// and is confirmed by dpfw's DpAlertEvent echo (or, for --all, by DpStatus showing nothing
// unacknowledged); the frame is sent again once a second, at most three times. Exit 0 on success, 1
// if the controller did not confirm within the timeout, 2 on a usage error (the message names the
// bad option or operand and the reason, e.g. 'dpctl: --timeout-s: "5x" is not a number'); --help
// prints the usage, exit 0.
#include <getopt.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>

#include "firmware/app/alarms.hpp"
#include "firmware/estimation/geodesy.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/operator/operator_panel.hpp"
#include "firmware/programs/alert_unit_text.hpp"
#include "firmware/programs/cli_options.hpp"
#include "firmware/security/key_file.hpp"
#include "firmware/version/version.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "hal/time/realtime_clock.hpp"
#include "hal/time/scaled_clock.hpp"

namespace {

using dp::Status;
using dp::TimeNs;
using dp::app::DpMode;
using dp::app::ModeRequest;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int /*sig*/) {
  g_stop = 1;
}

const char* mode_name(DpMode m) {
  switch (m) {
    case DpMode::kStandby:
      return "STANDBY";
    case DpMode::kDynamicPositioning:
      return "DP";
    case DpMode::kDpDegraded:
      return "DP_DEGRADED";
  }
  return "UNKNOWN";
}

const char* consequence_name(dp::app::ConsequenceState c) {
  switch (c) {
    case dp::app::ConsequenceState::kNotEvaluated:
      return "not_evaluated";
    case dp::app::ConsequenceState::kOk:
      return "ok";
    case dp::app::ConsequenceState::kAlarm:
      return "alarm";
  }
  return "unknown";
}

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: dpctl [--if IF] [--timeout-s S] [--time-scale K] [--key-dir DIR] "
               "engage | standby | setpoint N_M E_M HEADING_DEG |\n"
               "       move [--north M] [--east M] [--heading DEG] |\n"
               "       goto LAT_DEG LON_DEG HEADING_DEG | status [--follow] | panel |\n"
               "       reset-thrusters | alerts | ack NAME[:UNIT] | ack --all\n"
               "  commands (all but status, alerts, panel) are signed with the operator key\n"
               "  DIR/operator.key (default /etc/dpfw/keys; issue 16)\n");
}

using dp::programs::parse_double;

enum OptionId : int {
  kOptIf = dp::programs::kLongOnly,
  kOptTimeoutS,
  kOptTimeScale,
  kOptFollow,
  kOptNorth,
  kOptEast,
  kOptHeading,
  kOptAll,
  kOptKeyDir,
};

// Options before the command. A leading '+' stops at the first non-option (the command), so
// that a setpoint such as "setpoint -5 10 90" keeps its negative numbers.
constexpr std::array<option, 7> kLongOptions{{
    {"if", required_argument, nullptr, kOptIf},
    {"key-dir", required_argument, nullptr, kOptKeyDir},
    {"timeout-s", required_argument, nullptr, kOptTimeoutS},
    {"time-scale", required_argument, nullptr, kOptTimeScale},
    {"help", no_argument, nullptr, 'h'},
    {"version", no_argument, nullptr, 'V'},
    {nullptr, 0, nullptr, 0},
}};

// Options after "status".
constexpr std::array<option, 2> kStatusOptions{{
    {"follow", no_argument, nullptr, kOptFollow},
    {nullptr, 0, nullptr, 0},
}};

// Options after "move": offsets from the present estimate.
constexpr std::array<option, 4> kMoveOptions{{
    {"north", required_argument, nullptr, kOptNorth},
    {"east", required_argument, nullptr, kOptEast},
    {"heading", required_argument, nullptr, kOptHeading},
    {nullptr, 0, nullptr, 0},
}};

// Options after "ack".
constexpr std::array<option, 2> kAckOptions{{
    {"all", no_argument, nullptr, kOptAll},
    {nullptr, 0, nullptr, 0},
}};

// The frame's range for north and east (DBC OperatorCommand, 0.1 m over 16 bits).
constexpr double kSetpointRangeM = 3276.0;

struct Options {
  const char* iface{"vcan1"};
  const char* key_dir{dp::security::kDefaultKeyDir};
  double timeout_s{5.0};
  double scale{1.0};
  const char* cmd{nullptr};
  double north{0.0};
  double east{0.0};
  double heading_deg{0.0};
  bool follow{false};
  bool relative{false};  ///< move: north/east/heading_deg are offsets from the estimate
  bool geodetic{false};  ///< goto: lat_deg/lon_deg, converted with dpfw's datum
  double lat_deg{0.0};
  double lon_deg{0.0};
  bool ack_all{false};
  bool panel{false};  ///< panel: status --follow with the operator heartbeat
  std::uint8_t ack_bit{0U};
  std::uint8_t ack_unit{dp::app::kNoAlertUnit};  ///< 0-based on the wire
};

// A command's three numeric operands (setpoint, goto) into `values`; false with the reason (the
// count, or the operand that is not a number) on stderr.
bool three_numbers(const char* cmd, const std::array<const char*, 3>& names,
                   const std::array<double*, 3>& values, int operands, char* const* text) {
  if (operands != 3) {
    std::fprintf(stderr, "dpctl: %s: expected %s %s %s, got %d operand%s\n", cmd, names[0],
                 names[1], names[2], operands, operands == 1 ? "" : "s");
    return false;
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (!parse_double(text[k], *values[k])) {
      std::fprintf(stderr, "dpctl: %s %s: \"%s\" is not a number\n", cmd, names[k], text[k]);
      return false;
    }
  }
  return true;
}

// "NAME" or "NAME:UNIT" (UNIT 1-based, as dpfw's log and `alerts` print it) into the alarm bit
// and the wire unit; false with the reason on stderr.
bool parse_alert_name(const char* text, Options& o) {
  const char* colon = std::strchr(text, ':');
  const std::size_t len =
      colon == nullptr ? std::strlen(text) : static_cast<std::size_t>(colon - text);
  std::size_t bit = dp::app::kAlarmCount;
  for (std::size_t b = 0U; b < dp::app::kAlarmCount; ++b) {
    const char* name = dp::app::alarm_bit_name(b);
    if (std::strlen(name) == len && std::strncmp(name, text, len) == 0) {
      bit = b;
    }
  }
  if (bit == dp::app::kAlarmCount) {
    std::fprintf(stderr, "dpctl: ack: unknown alert '%.*s' (names as `dpctl status` prints them)\n",
                 static_cast<int>(len), text);
    return false;
  }
  const auto alarm = static_cast<dp::app::Alarm>(bit);
  o.ack_bit = static_cast<std::uint8_t>(bit);
  if (colon == nullptr) {
    return true;
  }
  const char* kind = dp::app::alarm_unit_kind(alarm);
  if (kind == nullptr) {
    std::fprintf(stderr, "dpctl: ack: alert '%s' names no unit\n", dp::app::alarm_bit_name(bit));
    return false;
  }
  double unit = 0.0;
  const std::size_t capacity = dp::app::alert_unit_capacity(alarm);
  if (!parse_double(colon + 1, unit) || unit != std::floor(unit) || unit < 1.0 ||
      unit > static_cast<double>(capacity)) {
    std::fprintf(stderr, "dpctl: ack: unit \"%s\" of %s is not a %s number 1..%zu\n", colon + 1,
                 dp::app::alarm_bit_name(bit), kind, capacity);
    return false;
  }
  o.ack_unit = static_cast<std::uint8_t>(unit - 1.0);
  return true;
}

enum class Parse { kRun, kHelp, kVersion, kUsageError };

// Every bad argument is reported with its option (or operand) and the reason (cli_options.hpp).
Parse parse_options(int argc, char** argv, Options& o) {
  using dp::programs::parse_number_option;
  opterr = 0;
  int c = 0;
  while ((c = getopt_long(argc, argv, "+:h", kLongOptions.data(), nullptr)) != -1) {
    switch (c) {
      case kOptIf:
        o.iface = optarg;
        break;
      case kOptTimeoutS:
        if (!dp::programs::parse_number_in_range("dpctl", "timeout-s", optarg, 0.0,
                                                 std::numeric_limits<double>::infinity(),
                                                 dp::programs::LowerBound::kAbove, o.timeout_s)) {
          return Parse::kUsageError;
        }
        break;
      case kOptKeyDir:
        o.key_dir = optarg;
        break;
      case kOptTimeScale:
        if (!parse_number_option("dpctl", "time-scale", optarg, o.scale)) {
          return Parse::kUsageError;
        }
        break;
      case 'h':
        return Parse::kHelp;
      case 'V':
        return Parse::kVersion;
      default:  // '?' or ':'
        dp::programs::report_getopt_error("dpctl", kLongOptions.data(), c, argv[optind - 1]);
        return Parse::kUsageError;
    }
  }
  if (optind >= argc) {
    std::fprintf(stderr,
                 "dpctl: missing command (engage, standby, setpoint, move, goto, status, "
                 "panel, reset-thrusters, alerts or ack)\n");
    return Parse::kUsageError;
  }
  o.cmd = argv[optind];
  const int operands = argc - optind - 1;
  if (std::strcmp(o.cmd, "setpoint") == 0) {
    if (!three_numbers("setpoint", {"N_M", "E_M", "HEADING_DEG"},
                       {&o.north, &o.east, &o.heading_deg}, operands, argv + optind + 1)) {
      return Parse::kUsageError;
    }
    if (std::fabs(o.north) > kSetpointRangeM || std::fabs(o.east) > kSetpointRangeM) {
      std::fprintf(stderr,
                   "dpctl: setpoint north/east must be within +-3276 m (the frame's range)\n");
      return Parse::kUsageError;
    }
  } else if (std::strcmp(o.cmd, "goto") == 0) {
    if (!three_numbers("goto", {"LAT_DEG", "LON_DEG", "HEADING_DEG"},
                       {&o.lat_deg, &o.lon_deg, &o.heading_deg}, operands, argv + optind + 1)) {
      return Parse::kUsageError;
    }
    if (!(std::fabs(o.lat_deg) <= 89.0) || !(std::fabs(o.lon_deg) <= 180.0)) {
      std::fprintf(stderr,
                   "dpctl: goto: latitude within +-89 deg and longitude within +-180 deg\n");
      return Parse::kUsageError;
    }
    o.geodetic = true;
  } else if (std::strcmp(o.cmd, "move") == 0) {
    char** rest = argv + optind;
    const int rest_argc = argc - optind;
    optind = 0;
    int given = 0;
    while ((c = getopt_long(rest_argc, rest, "+:", kMoveOptions.data(), nullptr)) != -1) {
      double* target = c == kOptNorth     ? &o.north
                       : c == kOptEast    ? &o.east
                       : c == kOptHeading ? &o.heading_deg
                                          : nullptr;
      if (target == nullptr) {
        dp::programs::report_getopt_error("dpctl move", kMoveOptions.data(), c, rest[optind - 1]);
        return Parse::kUsageError;
      }
      const char* name = c == kOptNorth ? "north" : c == kOptEast ? "east" : "heading";
      if (!parse_number_option("dpctl move", name, optarg, *target)) {
        return Parse::kUsageError;
      }
      ++given;
    }
    if (optind < rest_argc) {
      std::fprintf(stderr, "dpctl move: unexpected argument '%s'\n", rest[optind]);
      return Parse::kUsageError;
    }
    if (given == 0) {
      std::fprintf(stderr, "dpctl move: give at least one of --north, --east, --heading\n");
      return Parse::kUsageError;
    }
    if (std::fabs(o.north) > 2.0 * kSetpointRangeM || std::fabs(o.east) > 2.0 * kSetpointRangeM) {
      std::fprintf(stderr, "dpctl move: an offset beyond the frame's range (+-%.0f m)\n",
                   kSetpointRangeM);
      return Parse::kUsageError;
    }
    o.relative = true;
  } else if (std::strcmp(o.cmd, "status") == 0) {
    // The arguments after the command, with the command in the place of argv[0]; optind = 0
    // re-initialises getopt_long(3).
    char** rest = argv + optind;
    const int rest_argc = argc - optind;
    optind = 0;
    while ((c = getopt_long(rest_argc, rest, "+:", kStatusOptions.data(), nullptr)) != -1) {
      if (c == kOptFollow) {
        o.follow = true;
      } else {
        dp::programs::report_getopt_error("dpctl status", kStatusOptions.data(), c,
                                          rest[optind - 1]);
        return Parse::kUsageError;
      }
    }
    if (optind < rest_argc) {
      std::fprintf(stderr, "dpctl status: unexpected argument '%s'\n", rest[optind]);
      return Parse::kUsageError;
    }
  } else if (std::strcmp(o.cmd, "ack") == 0) {
    char** rest = argv + optind;
    const int rest_argc = argc - optind;
    optind = 0;
    while ((c = getopt_long(rest_argc, rest, "+:", kAckOptions.data(), nullptr)) != -1) {
      if (c == kOptAll) {
        o.ack_all = true;
      } else {
        dp::programs::report_getopt_error("dpctl ack", kAckOptions.data(), c, rest[optind - 1]);
        return Parse::kUsageError;
      }
    }
    const int names = rest_argc - optind;
    if (o.ack_all ? names != 0 : names != 1) {
      std::fprintf(stderr, o.ack_all ? "dpctl ack: --all takes no alert name\n"
                                     : "dpctl ack: expected one alert NAME[:UNIT] or --all\n");
      return Parse::kUsageError;
    }
    if (!o.ack_all && !parse_alert_name(rest[optind], o)) {
      return Parse::kUsageError;
    }
  } else if (std::strcmp(o.cmd, "engage") == 0 || std::strcmp(o.cmd, "standby") == 0 ||
             std::strcmp(o.cmd, "reset-thrusters") == 0 || std::strcmp(o.cmd, "alerts") == 0 ||
             std::strcmp(o.cmd, "panel") == 0) {
    if (operands != 0) {
      std::fprintf(stderr, "dpctl: %s: unexpected argument '%s'\n", o.cmd, argv[optind + 1]);
      return Parse::kUsageError;
    }
  } else {
    std::fprintf(stderr,
                 "dpctl: unknown command '%s' (engage, standby, setpoint, move, goto, status, "
                 "panel, reset-thrusters, alerts or ack)\n",
                 o.cmd);
    return Parse::kUsageError;
  }
  return Parse::kRun;
}

void print_status(const dp::op::DpStatusView& v, TimeNs now) {
  if (!v.status_valid) {
    std::printf("status: no valid DpStatus (dpfw %s)\n", v.dpfw_alive ? "alive" : "silent");
    return;
  }
  const dp::app::DpStatus& s = v.status;
  std::printf("time %.1f s\nmode %s\nalarms 0x%08llx", static_cast<double>(now) * 1e-9,
              mode_name(s.mode), static_cast<unsigned long long>(s.active_alarms));
  for (std::size_t b = 0; b < dp::app::kAlarmBits; ++b) {
    if ((s.active_alarms & (dp::app::AlarmMask{1U} << b)) != 0U) {
      std::printf(" %s", dp::app::alarm_bit_name(b));
    }
  }
  std::printf("\nsaturated surge=%d sway=%d yaw=%d\nconsequence %s\n", s.saturated_surge ? 1 : 0,
              s.saturated_sway ? 1 : 0, s.saturated_yaw ? 1 : 0, consequence_name(s.consequence));
  if (v.estimate_valid) {
    std::printf("estimate north %.2f m east %.2f m heading %.2f deg surge %.3f m/s sway %.3f m/s\n",
                v.estimate.north_m, v.estimate.east_m, v.estimate.heading_rad / dp::kRadPerDeg,
                v.estimate.surge_m_s, v.estimate.sway_m_s);
  }
  if (v.datum_valid) {  // every north/east here is measured from it
    std::printf("datum %.5f deg N %.5f deg E (%s)\n", v.datum.latitude_deg, v.datum.longitude_deg,
                v.datum.follows ? "follows the ship in STANDBY" : "fixed");
  }
  if (v.setpoint_valid) {  // the setpoint dpfw holds (its echo, issue 16) and the error to it
    std::printf("setpoint north %.1f m east %.1f m heading %.2f deg\n", v.setpoint.north_m,
                v.setpoint.east_m, dp::wrap_to_two_pi(v.setpoint.heading_rad) * dp::kDegPerRad);
    if (v.estimate_valid) {
      std::printf("error north %.2f m east %.2f m distance %.2f m heading %.2f deg\n",
                  v.estimate.north_m - v.setpoint.north_m, v.estimate.east_m - v.setpoint.east_m,
                  std::hypot(v.estimate.north_m - v.setpoint.north_m,
                             v.estimate.east_m - v.setpoint.east_m),
                  dp::wrap_to_pi(v.estimate.heading_rad - v.setpoint.heading_rad) * dp::kDegPerRad);
    }
  }
  if (v.echo_known) {
    std::printf("last command (freshness %u): %s\n", v.echo.freshness,
                dp::app::to_string(v.echo.outcome));
  }
  // Each thruster: dpfw's command and the drive's feedback (ratio of rated thrust, azimuth).
  for (std::size_t k = 0U; k < dp::kMaxThrusters; ++k) {
    if (!v.thruster_command_seen[k] && !v.thruster_feedback_seen[k]) {
      continue;
    }
    const dp::app::ThrusterCommand& c = v.thruster_command[k];
    const dp::app::ThrusterFeedback& b = v.thruster_feedback[k];
    std::printf("thruster %zu command %s %+.3f %.1f deg feedback %s%s %+.3f %.1f deg\n", k + 1U,
                v.thruster_command_seen[k] ? (c.enable ? "on" : "off") : "-", c.demand_ratio,
                c.azimuth_rad * dp::kDegPerRad,
                v.thruster_feedback_seen[k] ? (b.ready ? "ready" : "not-ready") : "-",
                b.fault ? " FAULT" : "", b.thrust_ratio, b.azimuth_rad * dp::kDegPerRad);
  }
  if (v.cycle_valid) {
    std::printf("cycle p99 %.0f us lateness p99 %.0f us overruns %u\n", v.cycle.cycle_time_p99_us,
                v.cycle.lateness_p99_us, v.cycle.overruns);
  }
  std::printf("unacknowledged alarm=%d warning=%d\n", s.alarm_unacknowledged ? 1 : 0,
              s.warning_unacknowledged ? 1 : 0);
  std::printf("dpfw heartbeat %s (state %u)\n", v.dpfw_alive ? "alive" : "lost", v.dpfw_node_state);
  if (v.version_valid) {
    std::array<char, 48> text{};
    dp::format_version(v.version, text);
    std::printf("dpfw version %s\n", text.data());
  } else {
    std::printf("dpfw version not received\n");
  }
  std::fflush(stdout);
}

// One line per standing alert: priority, name, unit (1-based), state, time of the change.
std::size_t print_alerts(const std::array<dp::op::AlertView, dp::app::kAlertInstances>& alerts) {
  std::size_t n = 0U;
  for (const dp::op::AlertView& a : alerts) {
    if (!a.known || a.last.state == dp::app::AlertState::kNormal) {
      continue;
    }
    std::array<char, 48> unit{};
    (void)dp::programs::format_alert_unit(a.last.alarm, a.last.unit, unit.data(), unit.size());
    std::printf("%-8s %-24s %-20s %-24s %.1f s\n", dp::app::priority_name(a.last.priority),
                dp::app::alarm_name(a.last.alarm), unit.data(),
                dp::app::alert_state_name(a.last.state),
                static_cast<double>(a.last.time_ns) * 1e-9);
    ++n;
  }
  std::printf("%zu alert%s standing\n", n, n == 1U ? "" : "s");
  std::fflush(stdout);
  return n;
}

// Knows when the panel has seen every standing alert: dpfw repeats one standing alert per cycle
// in a round robin, so a second repetition of one alert means the round went once round the
// list; no repetition in 2 s of valid status means nothing is standing.
// Time: O(kAlertInstances) per update.
class AlertRound {
 public:
  AlertRound() { seen_ns_.fill(-1); }
  bool update(const std::array<dp::op::AlertView, dp::app::kAlertInstances>& alerts,
              bool status_valid, TimeNs now) {
    for (std::size_t k = 0; k < alerts.size(); ++k) {
      if (alerts[k].received_ns != seen_ns_[k]) {
        seen_ns_[k] = alerts[k].received_ns;
        if (alerts[k].repeated && ++repeats_[k] >= 2) {
          round_ = true;
        }
        any_ = any_ || (alerts[k].repeated && repeats_[k] > 0);
      }
    }
    if (status_valid && status_since_ < 0) {
      status_since_ = now;
    }
    const bool quiet = status_since_ >= 0 && !any_ && now - status_since_ >= 2 * dp::kNsPerS;
    return round_ || quiet;
  }

 private:
  std::array<TimeNs, dp::app::kAlertInstances> seen_ns_{};
  std::array<int, dp::app::kAlertInstances> repeats_{};
  TimeNs status_since_ = -1;
  bool any_ = false;
  bool round_ = false;
};

dp::hal::MonotonicClock g_mono;
dp::hal::SocketCanBus g_bus;
dp::op::OperatorPanel g_panel;

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  const Parse parsed = parse_options(argc, argv, opt);
  if (parsed == Parse::kHelp) {
    usage(stdout);
    return 0;
  }
  if (parsed == Parse::kVersion) {
    std::printf("dpctl %s\n", dp::build_version());
    return 0;
  }
  if (parsed == Parse::kUsageError) {
    usage(stderr);
    return 2;
  }
  if (std::strcmp(opt.cmd, "panel") == 0) {
    opt.cmd = "status";  // status --follow, as the panel (with its heartbeat)
    opt.follow = true;
    opt.panel = true;
  }
  const char* iface = opt.iface;
  const double timeout_s = opt.timeout_s;
  const double scale = opt.scale;
  const char* cmd = opt.cmd;
  const double north = opt.north;
  const double east = opt.east;
  const double heading_deg = opt.heading_deg;
  const bool follow = opt.follow;
  const bool relative = opt.relative;
  const bool geodetic = opt.geodetic;
  // A move (a goto) is a setpoint computed from the estimate (the datum); the rest of the loop
  // treats it as one.
  const bool is_setpoint = std::strcmp(cmd, "setpoint") == 0 || relative || geodetic;

  static dp::hal::ScaledClock scaled{scale};
  dp::hal::Clock* clock = &g_mono;
  if (scale != 1.0) {
    if (!scaled.valid()) {
      std::fprintf(stderr, "dpctl: invalid --time-scale\n");
      return 2;
    }
    clock = &scaled;
  }
  dp::hal::SocketCanConfig cfg{};
  if (cfg.set_interface(iface) != Status::kOk ||
      cfg.add_filter({dp::protocol::kIdDpStatus, 0x7FCU, false}) != Status::kOk ||
      cfg.add_filter({dp::protocol::kIdHeartbeatBase + dp::protocol::kNodeDpfw, 0x7FFU, false}) !=
          Status::kOk ||
      cfg.add_filter({dp::protocol::kIdDpAlertEvent, 0x7FFU, false}) != Status::kOk ||
      cfg.add_filter({dp::protocol::kIdDpVersion, 0x7FFU, false}) != Status::kOk ||
      // 0x186-0x187: DpSetpoint and DpCommandEcho (issue 16).
      cfg.add_filter({dp::protocol::kIdDpSetpoint, 0x7FEU, false}) != Status::kOk ||
      // 0x188-0x189: DpEnvironment and DpDatum (issue 14: goto converts with the datum).
      cfg.add_filter({dp::protocol::kIdDpEnvironment, 0x7FEU, false}) != Status::kOk ||
      // thruster commands 0x110-0x117 and feedback 0x120-0x127, for status.
      cfg.add_filter({dp::protocol::kIdThrusterCommandBase, 0x7F8U, false}) != Status::kOk ||
      cfg.add_filter({dp::protocol::kIdThrusterFeedbackBase, 0x7F8U, false}) != Status::kOk) {
    std::fprintf(stderr, "dpctl: bad interface name '%s'\n", iface);
    return 2;
  }
  if (g_bus.open(cfg, *clock) != Status::kOk) {
    std::fprintf(stderr, "dpctl: cannot open %s: %s\n", iface, std::strerror(g_bus.last_errno()));
    return 1;
  }
  // status and alerts only watch: no operator heartbeat, so a monitor never stands in for a
  // dead panel (dpfw's operator_heartbeat_lost stays true to the panel's state).
  dp::op::OperatorPanelConfig panel_cfg{};
  panel_cfg.send_heartbeat =
      opt.panel || (std::strcmp(cmd, "status") != 0 && std::strcmp(cmd, "alerts") != 0);
  // Every command is signed with the operator key (issue 16); watching needs none.
  static const dp::hal::RealtimeClock wall{};
  panel_cfg.freshness_clock = &wall;
  const bool watch_only =
      opt.panel || std::strcmp(cmd, "status") == 0 || std::strcmp(cmd, "alerts") == 0;
  if (!watch_only) {
    std::array<char, 512> path{};
    dp::security::KeyFileError why{};
    if (dp::security::load_key_in(opt.key_dir, dp::security::kOperatorKeyName,
                                  panel_cfg.operator_key, why, path.data(),
                                  path.size()) != Status::kOk) {
      std::fprintf(stderr, "dpctl: operator key %s %s; %s needs it (issue 16)\n", path.data(),
                   dp::security::to_string(why), cmd);
      return 2;
    }
  }
  if (g_panel.init(g_bus, panel_cfg) != Status::kOk) {
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  (void)sigemptyset(&sa.sa_mask);
  (void)sigaction(SIGINT, &sa, nullptr);
  (void)sigaction(SIGTERM, &sa, nullptr);

  const TimeNs period = 100 * dp::kNsPerMs;
  const TimeNs start = clock->now_ns();
  const TimeNs deadline = start + static_cast<TimeNs>(timeout_s * 1e9);
  TimeNs next = start;
  bool requested = false;
  int confirmations = 0;
  dp::app::SetpointReport want{};  // setpoint and move: what dpfw must echo
  TimeNs request_ns = -1;          // when the request was made
  TimeNs next_print = start;
  AlertRound alert_round;  // status and alerts: every standing alert seen once
  TimeNs status_since = -1;
  // ack: when the frame was last sent and how often.
  TimeNs ack_sent_ns = -1;
  int ack_sends = 0;
  constexpr int kAckSends = 3;
  while (g_stop == 0) {
    (void)clock->sleep_until(next);
    next += period;
    const TimeNs now = clock->now_ns();
    (void)g_panel.run_cycle(now);
    const dp::op::DpStatusView& v = g_panel.status();
    if (std::strcmp(cmd, "status") == 0) {
      const bool alerts_seen = alert_round.update(g_panel.alerts(), v.status_valid, now);
      if (follow) {
        if (now >= next_print) {
          print_status(v, now);
          (void)print_alerts(g_panel.alerts());
          std::printf("--\n");
          next_print = now + dp::kNsPerS;
        }
        continue;
      }
      if (v.status_valid && status_since < 0) {
        status_since = now;
      }
      // DpVersion comes once per second: wait for it up to 1.5 s after the first status; and
      // for one round of the standing alerts (issue 16: status lists them with unit, time and
      // acknowledge state).
      if (v.status_valid && v.estimate_valid && alerts_seen &&
          (v.version_valid || now - status_since >= 3 * dp::kNsPerS / 2)) {
        print_status(v, now);
        (void)print_alerts(g_panel.alerts());
        return 0;
      }
    } else if (std::strcmp(cmd, "alerts") == 0) {
      if (alert_round.update(g_panel.alerts(), v.status_valid, now)) {
        (void)print_alerts(g_panel.alerts());
        return 0;
      }
    } else if (std::strcmp(cmd, "ack") == 0) {
      if (!v.status_valid) {
        // wait for dpfw
      } else if (opt.ack_all) {
        const bool clear = !v.status.alarm_unacknowledged && !v.status.warning_unacknowledged;
        if (ack_sends == 0 && clear) {
          std::printf("dpctl: ack: nothing unacknowledged\n");
          return 0;
        }
        confirmations =
            ack_sends > 0 && clear && v.status_received_ns > ack_sent_ns ? confirmations + 1 : 0;
        if (confirmations >= 3) {
          print_status(v, now);
          std::printf("dpctl: ack confirmed\n");
          return 0;
        }
      } else if (ack_sends > 0) {
        bool echoed = false;
        bool pending = false;
        const auto& alerts = g_panel.alerts();
        for (std::size_t u = 0;
             u < dp::app::alert_unit_capacity(static_cast<dp::app::Alarm>(opt.ack_bit)); ++u) {
          if (opt.ack_unit != dp::app::kNoAlertUnit && u != opt.ack_unit) {
            continue;
          }
          const dp::op::AlertView& a = alerts[dp::app::alert_index(opt.ack_bit, u)];
          if (a.received_ns <= ack_sent_ns) {
            continue;
          }
          const bool done = a.last.state == dp::app::AlertState::kActiveAcknowledged ||
                            a.last.state == dp::app::AlertState::kNormal;
          echoed = echoed || done;
          pending = pending || !done;
        }
        if (echoed && !pending) {
          (void)print_alerts(alerts);
          std::printf("dpctl: ack confirmed\n");
          return 0;
        }
      }
      if (v.status_valid && ack_sends < kAckSends &&
          (ack_sends == 0 || now - ack_sent_ns >= dp::kNsPerS)) {
        g_panel.request_acknowledge(opt.ack_bit, opt.ack_unit, opt.ack_all);
        ack_sent_ns = now;
        ++ack_sends;
      }
      if (ack_sends >= kAckSends && now - ack_sent_ns >= dp::kNsPerS && now < deadline) {
        std::fprintf(stderr,
                     "dpctl: ack not confirmed after %d frames: is the alert standing and "
                     "unacknowledged? (dpctl alerts)\n",
                     kAckSends);
        return 1;
      }
    } else if (!requested) {
      if (std::strcmp(cmd, "engage") == 0 && v.estimate_valid) {
        g_panel.request(ModeRequest::kDynamicPositioning, v.estimate.north_m, v.estimate.east_m,
                        v.estimate.heading_rad);
        requested = true;
      } else if (std::strcmp(cmd, "standby") == 0) {
        g_panel.request(ModeRequest::kStandby, 0.0, 0.0, 0.0);
        requested = true;
      } else if (std::strcmp(cmd, "setpoint") == 0 && v.status_valid) {
        g_panel.request(ModeRequest::kNoChange, north, east, heading_deg * dp::kRadPerDeg);
        want = {north, east, heading_deg * dp::kRadPerDeg};
        request_ns = now;
        requested = true;
      } else if (relative && v.status_valid && v.estimate_valid) {
        const double n = v.estimate.north_m + north;
        const double e = v.estimate.east_m + east;
        const double psi = dp::wrap_to_pi(v.estimate.heading_rad + heading_deg * dp::kRadPerDeg);
        std::printf(
            "dpctl: move: from the estimate %.2f m N, %.2f m E, %.2f deg by %+.2f m, %+.2f m, "
            "%+.2f deg: setpoint %.2f m N, %.2f m E, %.2f deg\n",
            v.estimate.north_m, v.estimate.east_m, v.estimate.heading_rad * dp::kDegPerRad, north,
            east, heading_deg, n, e, dp::wrap_to_two_pi(psi) * dp::kDegPerRad);
        if (std::fabs(n) > kSetpointRangeM || std::fabs(e) > kSetpointRangeM) {
          std::fprintf(stderr,
                       "dpctl: move: the setpoint would be %.0f m N, %.0f m E of the datum, "
                       "outside the frame's +-%.0f m: not sent\n",
                       n, e, kSetpointRangeM);
          return 1;
        }
        g_panel.request(ModeRequest::kNoChange, n, e, psi);
        want = {n, e, psi};
        request_ns = now;
        requested = true;
      } else if (geodetic && v.status_valid && v.datum_valid) {
        dp::estimation::LocalFrame datum{};
        if (datum.init(v.datum.latitude_deg * dp::kRadPerDeg,
                       v.datum.longitude_deg * dp::kRadPerDeg) != Status::kOk) {
          std::fprintf(stderr, "dpctl: goto: dpfw's datum %.5f, %.5f is not usable\n",
                       v.datum.latitude_deg, v.datum.longitude_deg);
          return 1;
        }
        const dp::Vector2 ne =
            datum.to_ned(opt.lat_deg * dp::kRadPerDeg, opt.lon_deg * dp::kRadPerDeg);
        const double psi = dp::wrap_to_pi(heading_deg * dp::kRadPerDeg);
        std::printf(
            "dpctl: goto: %.7f deg N, %.7f deg E is %.2f m N, %.2f m E of dpfw's datum (%.5f deg "
            "N, %.5f deg E): setpoint %.2f m N, %.2f m E, %.2f deg\n",
            opt.lat_deg, opt.lon_deg, ne.x(), ne.y(), v.datum.latitude_deg, v.datum.longitude_deg,
            ne.x(), ne.y(), dp::wrap_to_two_pi(psi) * dp::kDegPerRad);
        if (std::fabs(ne.x()) > kSetpointRangeM || std::fabs(ne.y()) > kSetpointRangeM) {
          std::fprintf(stderr,
                       "dpctl: goto: the setpoint would be %.0f m N, %.0f m E of the datum, "
                       "outside the frame's +-%.0f m: not sent\n",
                       ne.x(), ne.y(), kSetpointRangeM);
          return 1;
        }
        g_panel.request(ModeRequest::kNoChange, ne.x(), ne.y(), psi);
        want = {ne.x(), ne.y(), psi};
        request_ns = now;
        requested = true;
      } else if (std::strcmp(cmd, "reset-thrusters") == 0 && v.status_valid) {
        g_panel.request_reset_thrusters();
        requested = true;
      }
    } else if (v.status_valid) {
      const DpMode m = v.status.mode;
      bool done = false;
      if (std::strcmp(cmd, "engage") == 0) {
        done = m != DpMode::kStandby;
      } else if (std::strcmp(cmd, "standby") == 0) {
        done = m == DpMode::kStandby;
      } else if (std::strcmp(cmd, "reset-thrusters") == 0) {
        done =
            (v.status.active_alarms & dp::app::alarm_bit(dp::app::Alarm::kThrusterMismatch)) == 0U;
      } else {
        // setpoint (issue 16): dpfw's echo of one of our commands says what it did with it (its
        // Freshness is that of a command we sent); then the setpoint it holds must be ours.
        const bool ours = v.echo_known && v.echo_received_ns > request_ns &&
                          g_panel.sent_command(v.echo.freshness);
        if (ours && v.echo.outcome != dp::app::CommandOutcome::kAccepted) {
          print_status(v, now);
          std::printf("dpctl: setpoint REFUSED (%s)\n", dp::app::to_string(v.echo.outcome));
          return 1;
        }
        const bool held =
            v.setpoint_valid && std::fabs(v.setpoint.north_m - want.north_m) <= 0.06 &&
            std::fabs(v.setpoint.east_m - want.east_m) <= 0.06 &&
            std::fabs(dp::wrap_to_pi(v.setpoint.heading_rad - want.heading_rad)) <= 2e-4;
        done = ours && held;
      }
      confirmations = done ? confirmations + 1 : 0;
      if (confirmations >= (is_setpoint ? 1 : 5)) {
        print_status(v, now);
        if (is_setpoint) {
          std::printf("dpctl: %s confirmed: dpfw holds %.1f m N, %.1f m E, %.2f deg\n", cmd,
                      v.setpoint.north_m, v.setpoint.east_m,
                      dp::wrap_to_two_pi(v.setpoint.heading_rad) * dp::kDegPerRad);
          return 0;
        }
        std::printf("dpctl: %s confirmed\n", cmd);
        return 0;
      }
    }
    if (!follow && now >= deadline) {
      print_status(v, now);
      if (std::strcmp(cmd, "alerts") == 0 || std::strcmp(cmd, "status") == 0) {
        (void)print_alerts(g_panel.alerts());
      }
      std::fprintf(stderr, "dpctl: %s not confirmed within %.1f s\n", cmd, timeout_s);
      return 1;
    }
  }
  return 0;
}
