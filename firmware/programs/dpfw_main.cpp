// dpfw: the DP control firmware as a Linux program on two SocketCAN buses.
//
//   dpfw [--vessel DIR] [--config FILE] [--datum LAT,LON] [--sensor-if IF] [--control-if IF]
//        [--period-ms MS] [--time-scale K] [--duration-s S] [--log-csv FILE [--log-csv-max-mb MB]
//        [--log-csv-keep N]] [--state-file FILE] [--health-period-s S] [--no-realtime]
//   dpfw --check-vessel DIR [--config FILE]
//   dpfw --version   (project version + git commit, also logged at start)
//
// The vessel: everything specific to the ship comes from the vessel package (--vessel DIR, else
// the installed one, /etc/dpfw/vessel; firmware/vessel/README.md), loaded and checked at start on
// top of the compiled-in settings that do not depend on the ship (firmware/config/
// dpfw_defaults.json); a site file (--config) comes last. --check-vessel loads and checks a
// package (and the site file, if given) and prints the verdict without opening a bus. --datum:
// the local NED origin (latitude, longitude in degrees, as the operator gives it for the site)
// instead of the package's (estimation.json origin_lat_deg, origin_lon_deg), kept fixed;
// setpoints are metres from it (the operator frames' range, +-3276.8 m). Without --datum the
// package's datum_follow_m decides: the datum follows the ship in STANDBY (estimator.hpp). The
// datum in force goes out in DpDatum (1e-5 deg grid, which the datum is rounded to).
//
// Logging is out of the control cycle: the cycle formats each CSV row (--log-csv) and each alert
// raise/clear and mode change into lock-free rings (record_ring.hpp); a SCHED_OTHER thread writes
// them every 100 ms (the CSV flushed each time, so a crash loses at most that) and the events go
// to stderr ("dpfw: alert raised NAME at T s", the journal when run as a service). A full ring
// drops records and says how many at exit (log.csv_dropped, log.events_dropped).
// --state-file: the supervised restart (resume_state.hpp). A state younger than resume_window_s
// (config) that says DP resumes DP at its setpoint (alarm resumed_after_restart); any other
// starts in STANDBY, with the reason on stderr. While running, a low-priority thread writes the
// state every 0.5 s; a clean stop (SIGINT/SIGTERM, --duration-s) writes "not engaged", so a
// deliberate stop does not resume.
//
// Logs on stderr: start-up, alerts, mode changes and a health line every --health-period-s
// (cycle p99, overruns, frames, mode, alarms), each with its syslog priority ("<3>" error ...
// "<6>" info) when systemd connected stderr to the journal ($JOURNAL_STREAM).
// Supervision (systemd Type=notify; inactive without $NOTIFY_SOCKET): READY=1 once the loop
// starts, WATCHDOG=1 every half of $WATCHDOG_USEC while the loop's cycles are on time (withheld
// after an overrun: watchdog_pinger.hpp), STOPPING=1 at a clean stop; counted in the report.
//
// Start-up: read and validate the vessel package and the configuration (an invalid one stops the
// program with a message naming the field), apply the real-time set-up (mlockall, SCHED_FIFO; a
// clear warning where not permitted), open both buses with kernel filters for the frames each bus
// needs, init DpNode. Run: LoopTimer on absolute deadlines, one DpNode cycle per period, until
// --duration-s (0 = until SIGINT/SIGTERM). Exit: cycle-time, lateness and interval percentiles,
// overruns, slips and every counter, one "name value" per line (parsed by the HIL tests). Exit
// status: 0 after the run, 1 if a bus cannot be opened, 2 on a bad argument (the message names the
// option and the reason, e.g. 'dpfw: --duration-s: "12abc" is not a number') or an invalid
// configuration; --help prints the usage on stdout and exits 0.
#include <getopt.h>
#include <pthread.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "firmware/app/alarms.hpp"
#include "firmware/app/controller_registry.hpp"
#include "firmware/app/dp_node.hpp"
#include "firmware/app/loop_timer.hpp"
#include "firmware/estimation/geodesy.hpp"
#include "firmware/programs/alert_unit_text.hpp"
#include "firmware/programs/bus_monitor.hpp"
#include "firmware/programs/cli_options.hpp"
#include "firmware/programs/dpfw_config.hpp"
#include "firmware/programs/record_ring.hpp"
#include "firmware/programs/resume_state.hpp"
#include "firmware/programs/watchdog_pinger.hpp"
#include "firmware/protocol/gnss_position_data.hpp"
#include "firmware/security/key_file.hpp"
#include "firmware/version/version.hpp"
#include "firmware/vessel/vessel_package.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/rt/realtime_setup.hpp"
#include "hal/supervision/service_notifier.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "hal/time/realtime_clock.hpp"
#include "hal/time/scaled_clock.hpp"

namespace {

using dp::Status;
using dp::TimeNs;

volatile std::sig_atomic_t g_stop = 0;

// journald reads a "<N>" syslog priority at the start of each stderr line (SyslogLevelPrefix=,
// on by default) when systemd connected stderr to the journal, which it says in $JOURNAL_STREAM;
// on a terminal the lines carry no prefix. Set once at start.
bool g_journal = false;
constexpr int kLogError = 3;
constexpr int kLogWarning = 4;
constexpr int kLogNotice = 5;
constexpr int kLogInfo = 6;

/// One "dpfw: ..." line on stderr with its priority (printf format). Start-up, shutdown and the
/// housekeeping thread only: never from the control cycle.
template <typename... Args>
void log_line(int level, const char* format, Args... args) noexcept {
  std::array<char, 512> text{};
  if constexpr (sizeof...(Args) == 0U) {
    (void)std::snprintf(text.data(), text.size(), "%s", format);
  } else {
    (void)std::snprintf(text.data(), text.size(), format, args...);
  }
  if (g_journal) {
    (void)std::fprintf(stderr, "<%d>dpfw: %s", level, text.data());
  } else {
    (void)std::fprintf(stderr, "dpfw: %s", text.data());
  }
}

extern "C" void on_signal(int /*sig*/) {
  g_stop = 1;
}

// Where an installed dpfw finds its vessel package when --vessel is not given (a directory or a
// link to one; toolchain/ install notes).
constexpr const char* kInstalledVesselDir = "/etc/dpfw/vessel";

struct Options {
  const char* vessel{nullptr};
  const char* check_vessel{nullptr};
  bool has_datum{false};
  double datum_lat_deg{0.0};
  double datum_lon_deg{0.0};
  const char* config{nullptr};
  const char* sensor_if{nullptr};
  const char* control_if{nullptr};
  double period_ms{0.0};
  double time_scale{1.0};
  double duration_s{0.0};
  const char* log_csv{nullptr};
  double log_csv_max_mb{64.0};   ///< size cap of the CSV before it rotates; 0 = none
  double log_csv_keep{4.0};      ///< rotated files kept (FILE.1 .. FILE.<keep>)
  double health_period_s{60.0};  ///< the health line's period; 0 = none
  const char* state_file{nullptr};
  bool realtime{true};
  const char* key_dir{dp::security::kDefaultKeyDir};
};

// The bus keys (issue 16): a missing, unreadable, too open or malformed key refuses the start,
// naming the file and the reason. The freshness clock is the wall clock the nodes share.
bool load_bus_keys(const char* dir, dp::app::BusSecurityConfig& sec) {
  static const dp::hal::RealtimeClock wall{};
  struct Want {
    const char* name;
    dp::security::AuthKey* key;
  };
  const std::array<Want, 2> wants{{{dp::security::kOperatorKeyName, &sec.operator_key},
                                   {dp::security::kDpfwKeyName, &sec.dpfw_key}}};
  for (const Want& w : wants) {
    std::array<char, 512> path{};
    dp::security::KeyFileError why{};
    if (dp::security::load_key_in(dir, w.name, *w.key, why, path.data(), path.size()) !=
        Status::kOk) {
      log_line(kLogError, "bus key %.200s %s; dpfw does not start without its keys (issue 16)\n",
               path.data(), dp::security::to_string(why));
      return false;
    }
  }
  sec.freshness_clock = &wall;
  return true;
}

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: dpfw [--vessel DIR] [--config FILE] [--datum LAT,LON] [--sensor-if IF]\n"
               "            [--control-if IF] [--period-ms MS] [--time-scale K] [--duration-s S]\n"
               "            [--log-csv FILE [--log-csv-max-mb MB] [--log-csv-keep N]]\n"
               "            [--state-file FILE] [--no-realtime] [--key-dir DIR]\n"
               "       dpfw --check-vessel DIR [--config FILE] [--datum LAT,LON]\n"
               "       dpfw --version\n"
               "  --vessel DIR      the vessel package (default %s)\n"
               "  --key-dir DIR     the bus keys operator.key and dpfw.key (default "
               "/etc/dpfw/keys; make them with dpfw-keygen)\n"
               "  --datum LAT,LON   local NED origin, degrees (default: the package's)\n"
               "  --log-csv-max-mb  size of the CSV before it rotates to FILE.1 (default 64, 0 = "
               "no cap)\n"
               "  --log-csv-keep    rotated files kept (default 4)\n"
               "  --health-period-s the health line's period on stderr (default 60, 0 = none)\n",
               kInstalledVesselDir);
}

enum OptionId : int {
  kOptVessel = dp::programs::kLongOnly,
  kOptCheckVessel,
  kOptDatum,
  kOptConfig,
  kOptSensorIf,
  kOptControlIf,
  kOptPeriodMs,
  kOptTimeScale,
  kOptDurationS,
  kOptLogCsv,
  kOptLogCsvMaxMb,
  kOptLogCsvKeep,
  kOptHealthPeriodS,
  kOptStateFile,
  kOptNoRealtime,
  kOptKeyDir,
};

constexpr std::array<option, 19> kLongOptions{{
    {"vessel", required_argument, nullptr, kOptVessel},
    {"check-vessel", required_argument, nullptr, kOptCheckVessel},
    {"datum", required_argument, nullptr, kOptDatum},
    {"config", required_argument, nullptr, kOptConfig},
    {"sensor-if", required_argument, nullptr, kOptSensorIf},
    {"control-if", required_argument, nullptr, kOptControlIf},
    {"period-ms", required_argument, nullptr, kOptPeriodMs},
    {"time-scale", required_argument, nullptr, kOptTimeScale},
    {"duration-s", required_argument, nullptr, kOptDurationS},
    {"log-csv", required_argument, nullptr, kOptLogCsv},
    {"log-csv-max-mb", required_argument, nullptr, kOptLogCsvMaxMb},
    {"log-csv-keep", required_argument, nullptr, kOptLogCsvKeep},
    {"health-period-s", required_argument, nullptr, kOptHealthPeriodS},
    {"state-file", required_argument, nullptr, kOptStateFile},
    {"no-realtime", no_argument, nullptr, kOptNoRealtime},
    {"key-dir", required_argument, nullptr, kOptKeyDir},
    {"help", no_argument, nullptr, 'h'},
    {"version", no_argument, nullptr, 'V'},
    {nullptr, 0, nullptr, 0},
}};

enum class Parse { kRun, kHelp, kVersion, kUsageError };

// Every bad argument is reported with its option and the reason (cli_options.hpp).
Parse parse_options(int argc, char** argv, Options& o) {
  using dp::hal::ScaledClock;
  using dp::programs::LowerBound;
  using dp::programs::parse_number_in_range;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  opterr = 0;
  int c = 0;
  while ((c = getopt_long(argc, argv, ":h", kLongOptions.data(), nullptr)) != -1) {
    switch (c) {
      case kOptVessel:
        o.vessel = optarg;
        break;
      case kOptKeyDir:
        o.key_dir = optarg;
        break;
      case kOptCheckVessel:
        o.check_vessel = optarg;
        break;
      case kOptConfig:
        o.config = optarg;
        break;
      case kOptDatum: {
        // "LAT,LON": split at the comma, each part a number in its range.
        std::array<char, 64> text{};
        const char* comma = std::strchr(optarg, ',');
        const std::size_t n = comma != nullptr ? static_cast<std::size_t>(comma - optarg) : 0U;
        if (comma == nullptr || n == 0U || n >= text.size()) {
          log_line(kLogError, "--datum: \"%s\": expected LAT,LON in degrees\n", optarg);
          return Parse::kUsageError;
        }
        std::memcpy(text.data(), optarg, n);
        if (!parse_number_in_range("dpfw", "datum latitude", text.data(), -89.0, 89.0,
                                   LowerBound::kAtLeast, o.datum_lat_deg) ||
            !parse_number_in_range("dpfw", "datum longitude", comma + 1, -180.0, 180.0,
                                   LowerBound::kAtLeast, o.datum_lon_deg)) {
          return Parse::kUsageError;
        }
        o.has_datum = true;
        break;
      }
      case kOptSensorIf:
        o.sensor_if = optarg;
        break;
      case kOptControlIf:
        o.control_if = optarg;
        break;
      case kOptPeriodMs:
        if (!parse_number_in_range("dpfw", "period-ms", optarg, 1.0, kInf, LowerBound::kAtLeast,
                                   o.period_ms)) {
          return Parse::kUsageError;
        }
        break;
      case kOptTimeScale:
        if (!parse_number_in_range("dpfw", "time-scale", optarg, ScaledClock::kMinFactor,
                                   ScaledClock::kMaxFactor, LowerBound::kAtLeast, o.time_scale)) {
          return Parse::kUsageError;
        }
        break;
      case kOptDurationS:
        if (!parse_number_in_range("dpfw", "duration-s", optarg, 0.0, kInf, LowerBound::kAtLeast,
                                   o.duration_s)) {
          return Parse::kUsageError;
        }
        break;
      case kOptLogCsv:
        o.log_csv = optarg;
        break;
      case kOptLogCsvMaxMb:
        if (!parse_number_in_range("dpfw", "log-csv-max-mb", optarg, 0.0, 1e6, LowerBound::kAtLeast,
                                   o.log_csv_max_mb)) {
          return Parse::kUsageError;
        }
        break;
      case kOptHealthPeriodS:
        if (!parse_number_in_range("dpfw", "health-period-s", optarg, 0.0, 86400.0,
                                   LowerBound::kAtLeast, o.health_period_s)) {
          return Parse::kUsageError;
        }
        break;
      case kOptLogCsvKeep:
        if (!parse_number_in_range("dpfw", "log-csv-keep", optarg, 1.0, 100.0, LowerBound::kAtLeast,
                                   o.log_csv_keep) ||
            o.log_csv_keep != std::floor(o.log_csv_keep)) {
          log_line(kLogError, "--log-csv-keep: expected a whole number 1..100\n");
          return Parse::kUsageError;
        }
        break;
      case kOptStateFile:
        o.state_file = optarg;
        break;
      case kOptNoRealtime:
        o.realtime = false;
        break;
      case 'h':
        return Parse::kHelp;
      case 'V':
        return Parse::kVersion;
      default:  // '?' or ':'
        dp::programs::report_getopt_error("dpfw", kLongOptions.data(), c, argv[optind - 1]);
        return Parse::kUsageError;
    }
  }
  if (optind < argc) {
    log_line(kLogError, "unexpected argument '%s'\n", argv[optind]);
    return Parse::kUsageError;
  }
  if (o.check_vessel != nullptr && o.vessel != nullptr) {
    log_line(kLogError, "--check-vessel and --vessel: give one package\n");
    return Parse::kUsageError;
  }
  return Parse::kRun;
}

Status add(dp::hal::SocketCanConfig& c, std::uint32_t id, std::uint32_t mask, bool ext) {
  return c.add_filter(dp::hal::SocketCanFilter{id, mask, ext});
}

// Kernel filters: the sensor bus takes the sensor registry's PGNs (any priority and source),
// and a pair's states (the second path); the control bus takes operator command and alert
// acknowledgement (0x100-0x101), thruster feedback 0x120-0x127 and heartbeats.
static_assert(dp::app::kMaxSensorMessages + 3U <= dp::hal::SocketCanConfig::kMaxFilters,
              "kernel filters: every registry PGN, PGN 129029 and 60928, a pair's states");
Status sensor_filters(const dp::app::SensorRegistry& sensors, dp::hal::SocketCanConfig& c,
                      bool pair_states) {
  // A pair's states on the sensor bus: 0x18A-0x18B and their authenticators 0x58A-0x58B (11-bit;
  // this node's own are not looped back to its socket).
  static_assert((dp::protocol::kIdDpRedundancyBase & 1U) == 0U &&
                dp::protocol::kIdAuthOffset == 0x400U);
  if (pair_states && add(c, dp::protocol::kIdDpRedundancyBase, 0x3FEU, false) != Status::kOk) {
    return Status::kCapacityExceeded;
  }
  for (const dp::app::SensorMessage& m : sensors.messages) {
    const dp::app::SensorFilter f = dp::app::sensor_filter(m.pgn);
    if (add(c, f.id, f.mask, true) != Status::kOk) {
      return Status::kCapacityExceeded;
    }
  }
  // PGN 129029 (a fast packet, the GNSS units' fix quality) and 60928 (the devices' address
  // claims, which bind the sensors by NAME): FrameDecoder takes them directly.
  const dp::app::SensorFilter q = dp::app::sensor_filter(dp::protocol::kPgnGnssPositionData);
  const dp::app::SensorFilter a = dp::app::sensor_filter(dp::protocol::kPgnIsoAddressClaim);
  return add(c, q.id, q.mask, true) == Status::kOk && add(c, a.id, a.mask, true) == Status::kOk
             ? Status::kOk
             : Status::kCapacityExceeded;
}

// --check-vessel: each sensor unit, its expected address and the NAME it is bound to (issue
// 14), decoded as an integrator reads a device list. Start-up code (printf).
void print_sensor_bindings(const dp::app::DecoderConfig& d) {
  const dp::app::SensorRegistry& r = *d.sensors;
  for (std::size_t k = 0U; k < r.devices.size(); ++k) {
    for (std::size_t u = 0U; u < r.devices[k].units; ++u) {
      const std::uint8_t a = d.sources[k][u];
      if (a == dp::app::kNoSource) {
        continue;
      }
      std::array<char, 24> unit{};
      (void)dp::programs::format_sensor_unit(k, u, unit.data(), unit.size());
      const dp::protocol::IsoName n = d.names[k][u];
      if (n == 0U) {
        std::printf("sensor %s: address %u, bound by its address only\n", unit.data(),
                    static_cast<unsigned>(a));
        continue;
      }
      std::array<char, dp::protocol::kIsoNameTextSize> text{};
      dp::protocol::format_iso_name(n, text);
      const dp::protocol::IsoNameFields f = dp::protocol::unpack_iso_name(n);
      std::printf(
          "sensor %s: address %u until it claims, NAME %s (class %u function %u, manufacturer "
          "%u, unique number %u, instance %u)\n",
          unit.data(), static_cast<unsigned>(a), text.data(), static_cast<unsigned>(f.device_class),
          static_cast<unsigned>(f.device_function), static_cast<unsigned>(f.manufacturer_code),
          static_cast<unsigned>(f.unique_number),
          static_cast<unsigned>(f.device_instance_lower | (f.device_instance_upper << 3U)));
    }
  }
}

Status control_filters(dp::hal::SocketCanConfig& c, bool pair) {
  static_assert(dp::protocol::kIdAlertAcknowledge == (dp::protocol::kIdOperatorCommand | 1U));
  // Mask 0x3FE: 0x100-0x101 and their authenticators 0x500-0x501; 0x3F8 on 0x110: thruster
  // commands 0x110-0x117 and 0x510-0x517, which only dpfw sends (an impostor's are alarmed).
  static_assert(dp::protocol::kIdAuthOffset == 0x400U);
  if (add(c, dp::protocol::kIdOperatorCommand, 0x3FEU, false) != Status::kOk ||
      add(c, dp::protocol::kIdThrusterCommandBase, 0x3F8U, false) != Status::kOk ||
      add(c, dp::protocol::kIdThrusterFeedbackBase, 0x7F8U, false) != Status::kOk ||
      add(c, dp::protocol::kIdHeartbeatBase, 0x780U, false) != Status::kOk) {
    return Status::kCapacityExceeded;
  }
  // A redundant pair: the peer's frames 0x180-0x18F (its state 0x18A/0x18B, and what only the
  // active one sends: a standby follows their counters and takes DpDatum) and the
  // authenticators 0x588-0x58B (DpDatumAuth 0x589, the states' 0x58A-0x58B; 0x588 is unused).
  static_assert(dp::protocol::kIdDpRedundancyBase + 1U <= dp::protocol::kIdDpStatus + 0xFU);
  static_assert((dp::protocol::kIdDpDatum & ~0x3U) == (dp::protocol::kIdDpRedundancyBase & ~0x3U),
                "one mask covers DpDatumAuth and the states' authenticators");
  if (pair && (add(c, dp::protocol::kIdDpStatus, 0x7F0U, false) != Status::kOk ||
               add(c, (dp::protocol::kIdDpDatum & ~0x3U) + dp::protocol::kIdAuthOffset, 0x7FCU,
                   false) != Status::kOk)) {
    return Status::kCapacityExceeded;
  }
  return Status::kOk;
}

// Every frame of each bus on a socket of its own, in a thread of its own (bus_monitor.hpp).
dp::programs::BusMonitor g_sensor_monitor;
dp::programs::BusMonitor g_control_monitor;

void line(const char* prefix, const char* name, const dp::EventCounter& c) {
  std::printf("%s.%s %u\n", prefix, name, c.value());
}

void print_hist(const char* name, const dp::app::LatencyHistogram& h) {
  std::printf("%s.count %llu\n", name, static_cast<unsigned long long>(h.count()));
  std::printf("%s.p50_us %.0f\n", name, h.percentile_us(0.50));
  std::printf("%s.p90_us %.0f\n", name, h.percentile_us(0.90));
  std::printf("%s.p99_us %.0f\n", name, h.percentile_us(0.99));
  std::printf("%s.p999_us %.0f\n", name, h.percentile_us(0.999));
  std::printf("%s.max_us %.0f\n", name, h.max_us());
}

void print_bus(const char* name, const dp::hal::SocketCanBus& b) {
  const dp::hal::CanBusStats& s = b.stats();
  std::printf("%s.state %s\n", name, dp::hal::to_string(b.state()));
  line(name, "tx_frames", s.tx_frames);
  line(name, "tx_deferred", s.tx_deferred);
  line(name, "tx_expired", s.tx_expired);
  line(name, "tx_queue_full", s.tx_queue_full);
  line(name, "tx_rejected_invalid", s.tx_rejected_invalid);
  line(name, "tx_io_errors", s.tx_io_errors);
  line(name, "rx_frames", s.rx_frames);
  line(name, "rx_kernel_drops", s.rx_kernel_drops);
  line(name, "rx_malformed", s.rx_malformed);
  line(name, "rx_io_errors", s.rx_io_errors);
  line(name, "error_frames", s.error_frames);
  line(name, "bus_off_events", s.bus_off_events);
  line(name, "restarts", s.restarts);
}

void print_report(const dp::app::LoopTimer& t, const dp::app::DpNode& n,
                  const dp::hal::SocketCanBus& sensor, const dp::hal::SocketCanBus& control) {
  std::printf("loop.cycles %llu\n", static_cast<unsigned long long>(t.cycles()));
  std::printf("loop.overruns %u\n", t.overruns().value());
  std::printf("loop.slips %u\n", t.slips().value());
  print_hist("loop.cycle_time", t.cycle_time());
  print_hist("loop.lateness", t.lateness());
  print_hist("loop.interval", t.interval());
  const dp::app::DpNodeCounters& c = n.counters();
  line("node", "cycles", c.cycles);
  line("node", "rx_sensor_frames", c.rx_sensor_frames);
  line("node", "rx_control_frames", c.rx_control_frames);
  line("node", "control_bus_silences", c.control_bus_silences);
  line("node", "rx_drain_limit", c.rx_drain_limit);
  line("node", "tx_send_failures", c.tx_send_failures);
  line("node", "setpoints_accepted", c.setpoints_accepted);
  line("node", "setpoints_refused", c.setpoints_refused);
  line("node", "magnetic_headings", c.magnetic_headings);
  line("node", "wind_unsupported", c.wind_unsupported);
  line("node", "estimator_failures", c.estimator_failures);
  line("node", "controller_failures", c.controller_failures);
  line("node", "allocation_failures", c.allocation_failures);
  line("node", "alarm_raises", c.alarm_raises);
  line("node", "thruster_unavailable", c.thruster_unavailable);
  line("node", "thruster_resets", c.thruster_resets);
  line("node", "alert_events_sent", c.alert_events_sent);
  line("node", "alert_repeats_sent", c.alert_repeats_sent);
  line("node", "alert_events_lost", c.alert_events_lost);
  line("node", "impostor_frames", c.impostor_frames);
  line("node", "auth_sign_failures", c.auth_sign_failures);
  line("node", "claim_requests_sent", c.claim_requests_sent);
  line("node", "stalls", c.stalls);
  // The bus monitors and the babbler checks (issue 13).
  for (const auto& [bus, name, mon] :
       {std::tuple{dp::protocol::Bus::kSensor, "sensor", &g_sensor_monitor},
        std::tuple{dp::protocol::Bus::kControl, "control", &g_control_monitor}}) {
    const dp::app::BabblerCheck& bc = n.babbler(bus);
    std::printf("bus_monitor.%s.open %d\n", name, mon->is_open() ? 1 : 0);
    std::printf("bus_monitor.%s.frames %u\nbus_monitor.%s.kernel_drops %u\n", name,
                mon->stats().rx_frames.value(), name, mon->stats().rx_kernel_drops.value());
    std::printf("babbler.%s.windows %u\nbabbler.%s.flooded %u\nbabbler.%s.stale %u\n", name,
                bc.counters().windows.value(), name, bc.counters().flooded.value(), name,
                bc.counters().stale.value());
    const dp::app::FrameLossCheck& fl = n.frame_loss(bus);
    std::printf("frame_loss.%s.judged %u\nframe_loss.%s.lossy %u\n", name,
                fl.counters().judged.value(), name, fl.counters().lossy.value());
  }
  if (n.config().redundancy.enabled) {
    const dp::app::RedundancyCounters& rc = n.redundancy().counters();
    std::printf("redundancy.instance %c\nredundancy.role %s\n",
                n.config().redundancy.instance == 0U ? 'A' : 'B',
                dp::app::role_name(n.redundancy().role()));
    line("redundancy", "peer_frames", n.decoder_counters().peer_states);
    line("redundancy", "claims", rc.claims);
    line("redundancy", "takeovers", rc.takeovers);
    line("redundancy", "yields", rc.yields);
    line("redundancy", "stalls", rc.stalls);
    line("redundancy", "both_active", rc.both_active);
    line("redundancy", "peer_lost", rc.peer_lost);
    line("redundancy", "commands_without_state", rc.commands_without_state);
    line("redundancy", "unable_waits", rc.unable_waits);
    line("redundancy", "deaf_waits", rc.deaf_waits);
    line("redundancy", "split_waits", rc.split_waits);
    line("redundancy", "cut_off_yields", rc.cut_off_yields);
    line("redundancy", "unable_yields", rc.unable_yields);
    line("redundancy", "peer_commands_verified", c.peer_commands_verified);
    line("redundancy", "peer_commands_taken", c.peer_commands_taken);
    line("redundancy", "peer_frames_followed", c.peer_frames_followed);
    line("redundancy", "peer_resyncs", c.peer_resyncs);
    line("redundancy", "standby_cycles", c.standby_cycles);
    line("redundancy", "alert_events_standby", c.alert_events_standby);
    const dp::security::AuthStreamCounters& pa = n.peer_auth().counters(0U);
    line("redundancy", "peer_authentic", pa.authentic);
    line("redundancy", "peer_unauthenticated", pa.unauthenticated);
    // The second path, the sensor bus: its own verifier (its rejections count here only).
    std::printf("redundancy.state_on_sensor_bus %d\n",
                n.config().redundancy.state_on_sensor_bus ? 1 : 0);
    line("redundancy", "peer_frames_via_sensor", n.decoder_counters().peer_states_via_sensor);
    const dp::security::AuthStreamCounters& ps = n.peer_sensor_auth().counters(0U);
    line("redundancy", "peer_via_sensor_authentic", ps.authentic);
    line("redundancy", "peer_via_sensor_unauthenticated", ps.unauthenticated);
    line("redundancy", "peer_via_sensor_mac_mismatch", ps.mac_mismatch);
    line("redundancy", "peer_via_sensor_replayed", ps.replayed);
    line("redundancy", "peer_via_sensor_stale", ps.stale);
    line("redundancy", "sensor_tx_failures", c.pair_sensor_tx_failures);
  }
  line("auth", "signer_ahead_of_clock", n.thruster_signer().ahead_of_clock());
  // Every secured frame of the panel (and of a pair's peer), once (issue 16): data frames are
  // authentic, unauthenticated or still held; authenticators authentic or one of the rejections.
  const auto streams = [](const dp::security::AuthVerifier& av) noexcept {
    for (std::size_t k = 0U; k < av.stream_count(); ++k) {
      const dp::protocol::MessageSpec* m = dp::protocol::match_frame(av.data_id(k), false);
      const char* name = m != nullptr ? m->name : "unknown";
      const dp::security::AuthStreamCounters& a = av.counters(k);
      std::printf(
          "auth.%s.data_frames %u\nauth.%s.auth_frames %u\nauth.%s.authentic %u\n"
          "auth.%s.unauthenticated %u\nauth.%s.mac_mismatch %u\nauth.%s.replayed %u\n"
          "auth.%s.stale %u\nauth.%s.orphan %u\nauth.%s.wrong_length %u\nauth.%s.reordered %u\n"
          "auth.%s.unpaired_flags %u\n",
          name, a.data_frames.value(), name, a.auth_frames.value(), name, a.authentic.value(), name,
          a.unauthenticated.value(), name, a.mac_mismatch.value(), name, a.replayed.value(), name,
          a.stale.value(), name, a.orphan.value(), name, a.wrong_length.value(), name,
          a.reordered.value(), name, a.unpaired_flags.value());
    }
  };
  const dp::security::AuthVerifier& av = n.operator_auth();
  streams(av);
  if (n.config().redundancy.enabled) {
    streams(n.peer_auth());  // the peer's state and its DpDatum
  }
  std::printf("auth.pending %zu\nauth.pending_authenticators %zu\n", av.pending(),
              av.pending_authenticators());
  const dp::app::AlertCounters& al = n.alerts().counters();
  line("alerts", "raises", al.raises);
  line("alerts", "acknowledged", al.acknowledged);
  line("alerts", "ack_ignored", al.ack_ignored);
  line("alerts", "ack_unknown", al.ack_unknown);
  line("alerts", "startup_inhibited", al.startup_inhibited);
  line("alerts", "aggregated", al.aggregated);
  std::printf("alerts.standing %zu\n", n.alerts().standing());
  line("thruster_monitor", "detections", n.thruster_monitor().counters().detections);
  line("thruster_monitor", "resets", n.thruster_monitor().counters().resets);
  line("wind_check", "spikes_rejected", n.wind_check().counters().spikes_rejected);
  line("wind_check", "freezes", n.wind_check().counters().freezes);
  line("wind_check", "reseeds", n.wind_check().counters().reseeds);
  line("attitude_check", "spikes_rejected", n.attitude_check().counters().spikes_rejected);
  line("attitude_check", "reseeds", n.attitude_check().counters().reseeds);
  const dp::estimation::EstimatorCounters& ec = n.estimator().counters();
  line("estimator", "dead_reckoning_entries", ec.dead_reckoning_entries);
  line("estimator", "heading_lost_entries", ec.heading_lost_entries);
  line("estimator", "rejected_inputs", ec.rejected_inputs);
  line("estimator", "catch_up_periods", ec.catch_up_periods);
  line("estimator", "catch_up_capped", ec.catch_up_capped);
  line("estimator", "datum_moves", ec.datum_moves);
  line("estimator", "position_quality_rejects",
       n.estimator().positions().counters().quality_rejects);
  const dp::app::DecoderCounters& d = n.decoder_counters();
  line("decoder", "frames", d.frames);
  line("decoder", "unknown_id", d.unknown_id);
  line("decoder", "wrong_bus", d.wrong_bus);
  line("decoder", "wrong_length", d.wrong_length);
  line("decoder", "unknown_source", d.unknown_source);
  line("decoder", "not_available", d.not_available);
  line("decoder", "field_error", d.field_error);
  line("decoder", "out_of_range", d.out_of_range);
  line("decoder", "e2e_rejected", d.e2e_rejected);
  line("decoder", "e2e_not_yet_valid", d.e2e_not_yet_valid);
  line("decoder", "unexpected_thruster", d.unexpected_thruster);
  line("decoder", "not_for_us", d.not_for_us);
  line("decoder", "alert_acks_dropped", d.alert_acks_dropped);
  line("decoder", "operator_commands_superseded", d.operator_commands_superseded);
  line("decoder", "gnss_quality", d.gnss_quality);
  line("decoder", "gnss_quality_refused", d.gnss_quality_refused);
  line("decoder", "sid_received", d.sid_received);
  line("decoder", "sid_lost", d.sid_lost);
  line("decoder", "sid_reordered", d.sid_reordered);
  line("decoder", "sid_resyncs", d.sid_resyncs);
  line("decoder", "receive_gaps", d.receive_gaps);
  const dp::protocol::FastPacketCounters& fp = n.decoder().fast_packets().counters();
  line("fast_packet", "frames", fp.frames);
  line("fast_packet", "completed", fp.completed);
  line("fast_packet", "not_started", fp.not_started);
  line("fast_packet", "out_of_order", fp.out_of_order);
  line("fast_packet", "wrong_sequence", fp.wrong_sequence);
  line("fast_packet", "restarted", fp.restarted);
  line("fast_packet", "timed_out", fp.timed_out);
  line("fast_packet", "bad_length", fp.bad_length);
  line("fast_packet", "short_frame", fp.short_frame);
  line("fast_packet", "no_slot", fp.no_slot);
  const dp::app::AddressBookCounters& ab = n.decoder().address_book().counters();
  line("address_book", "claims", ab.claims);
  line("address_book", "moves", ab.moves);
  line("address_book", "taken_over", ab.taken_over);
  line("address_book", "cannot_claim", ab.cannot_claim);
  line("address_book", "displaced", ab.displaced);
  line("address_book", "ambiguous", ab.ambiguous);
  line("address_book", "other_devices", ab.other_devices);
  const dp::app::EncoderCounters& e = n.encoder_counters();
  std::printf("encoder.frames %u\nencoder.clamped %u\nencoder.non_finite %u\n", e.frames.value(),
              e.clamped.value(), e.non_finite.value());
  const dp::app::ModeCounters& m = n.mode_counters();
  std::printf(
      "mode.engage_accepted %u\nmode.engage_refused %u\nmode.standby_requests %u\n"
      "mode.auto_standby %u\nmode.degraded_entries %u\nmode.recoveries %u\n",
      m.engage_accepted.value(), m.engage_refused.value(), m.standby_requests.value(),
      m.auto_standby.value(), m.degraded_entries.value(), m.recoveries.value());
  for (std::size_t b = 0; b < dp::app::kAlarmCount; ++b) {
    std::printf("alarm_raises.%s %u\n", dp::app::alarm_bit_name(b),
                n.alarm_raises(static_cast<dp::app::Alarm>(b)).value());
  }
  print_bus("sensor_bus", sensor);
  print_bus("control_bus", control);
  std::printf("final.mode %u\nfinal.alarms 0x%08llx\n", static_cast<unsigned>(n.mode()),
              static_cast<unsigned long long>(n.telemetry().active_alarms));
}

std::array<char, 1U << 16U> g_csv_buffer{};
// 1024 rows = 102 s at 10 Hz between two writes; 256 event lines.
constexpr std::size_t kCsvRowBytes = 320U;
constexpr std::size_t kEventBytes = 128U;
dp::programs::RecordRing<1024, kCsvRowBytes> g_csv_ring;
dp::programs::RecordRing<256, kEventBytes> g_event_ring;
std::atomic<std::uint32_t> g_csv_dropped{0U};
std::atomic<std::uint32_t> g_events_dropped{0U};
// The cycle's cursor in the node's alert change ring, and the changes it found overwritten
// (the ring holds 128; only a burst of more than that between two cycles loses any).
std::uint32_t g_alert_log_cursor = 0U;
std::uint32_t g_alert_log_lost = 0U;
std::FILE* g_csv = nullptr;
// Size cap and rotation of the CSV (housekeeping thread only): FILE grows to the cap, then
// becomes FILE.1 (FILE.1 -> FILE.2, ... up to FILE.<keep>, the oldest removed) and a new FILE
// starts with the header. A failed rotation stops the CSV (rows counted as dropped).
const char* g_csv_path = nullptr;
std::size_t g_csv_limit_bytes = 0U;  // 0: no cap
std::size_t g_csv_keep = 4U;
std::size_t g_csv_bytes = 0U;
std::atomic<std::uint32_t> g_csv_rotations{0U};
std::atomic<std::uint32_t> g_csv_rotate_failures{0U};

// The state the cycle publishes for the state writer: relaxed atomics, a sequence number for a
// consistent copy (odd while the cycle writes). The cycle never blocks on it.
struct PublishedState {
  std::atomic<std::uint32_t> seq{0U};
  std::atomic<bool> engaged{false};
  std::atomic<double> north_m{0.0};
  std::atomic<double> east_m{0.0};
  std::atomic<double> heading_rad{0.0};
  std::atomic<double> datum_lat_deg{0.0};
  std::atomic<double> datum_lon_deg{0.0};
  std::atomic<std::uint32_t> latched{0U};
  std::atomic<bool> stop{false};
  std::atomic<std::uint32_t> write_failures{0U};
  const char* path{nullptr};
  dp::programs::BootId boot{};
};
PublishedState g_state;

void publish_state(const dp::app::DpNodeTelemetry& t, std::uint32_t latched) noexcept {
  const std::uint32_t s = g_state.seq.load(std::memory_order_relaxed);
  g_state.seq.store(s + 1U, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  g_state.engaged.store(t.mode != dp::app::DpMode::kStandby, std::memory_order_relaxed);
  g_state.north_m.store(t.setpoint_raw.x(), std::memory_order_relaxed);
  g_state.east_m.store(t.setpoint_raw.y(), std::memory_order_relaxed);
  g_state.heading_rad.store(t.setpoint_raw.z(), std::memory_order_relaxed);
  g_state.datum_lat_deg.store(t.datum_lat_deg, std::memory_order_relaxed);
  g_state.datum_lon_deg.store(t.datum_lon_deg, std::memory_order_relaxed);
  g_state.latched.store(latched, std::memory_order_relaxed);
  g_state.seq.store(s + 2U, std::memory_order_release);
}

// CLOCK_MONOTONIC through the HAL: the resume state's stamps and the housekeeping thread's
// period (not the control loop's clock, which a time scale may accelerate).
dp::hal::MonotonicClock g_mono;
// systemd's notify protocol (Type=notify): READY=1 once running, WATCHDOG=1 from the loop while
// its cycles are on time, STOPPING=1 at a clean stop. Inactive without $NOTIFY_SOCKET.
dp::hal::ServiceNotifier g_notifier;

dp::programs::WatchdogPinger g_watchdog;

void write_state(bool engaged_ok) noexcept {
  dp::programs::ResumeState st{};
  for (int tries = 0; tries < 100; ++tries) {
    const std::uint32_t a = g_state.seq.load(std::memory_order_acquire);
    st.engaged = g_state.engaged.load(std::memory_order_relaxed);
    st.setpoint = dp::Vector3{g_state.north_m.load(std::memory_order_relaxed),
                              g_state.east_m.load(std::memory_order_relaxed),
                              g_state.heading_rad.load(std::memory_order_relaxed)};
    st.latched_thrusters = g_state.latched.load(std::memory_order_relaxed);
    st.datum_lat_deg = g_state.datum_lat_deg.load(std::memory_order_relaxed);
    st.datum_lon_deg = g_state.datum_lon_deg.load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if ((a & 1U) == 0U && g_state.seq.load(std::memory_order_relaxed) == a) {
      break;
    }
  }
  st.engaged = st.engaged && engaged_ok;
  st.written_mono_ns = g_mono.now_ns();
  st.boot_id = g_state.boot;
  if (dp::programs::write_resume_state(g_state.path, st) != Status::kOk) {
    g_state.write_failures.fetch_add(1U, std::memory_order_relaxed);
  }
}

void drain_logs() noexcept;

// The housekeeping thread: SCHED_OTHER (threads created before apply_realtime keep the default
// policy); every 100 ms of CLOCK_MONOTONIC the logs, every 500 ms the resume state.
extern "C" void* bus_monitor_thread(void* monitor) {
  static_cast<dp::programs::BusMonitor*>(monitor)->run(g_state.stop);
  return nullptr;
}

extern "C" void* housekeeping(void* /*unused*/) {
  dp::hal::MonotonicClock clock;  // its own: sleep_until is not shared between threads
  TimeNs next = clock.now_ns();
  for (unsigned tick = 1U; !g_state.stop.load(std::memory_order_relaxed); ++tick) {
    next += 100 * dp::kNsPerMs;
    (void)clock.sleep_until(next);
    drain_logs();
    if (g_state.path != nullptr && tick % 5U == 0U) {
      write_state(true);
    }
  }
  return nullptr;
}

void log_header(std::FILE* f) {
  const int n = std::fprintf(f,
                             "time_s,mode,alarms,sp_n,sp_e,sp_psi,ref_n,ref_e,ref_psi,n,e,psi,u,v,"
                             "r,tau_x,tau_y,tau_n,alloc_x,alloc_y,alloc_n,controller_ns\n");
  g_csv_bytes = n > 0 ? static_cast<std::size_t>(n) : 0U;
}

// FILE -> FILE.1 -> ... -> FILE.<keep> (the oldest dropped), then a new FILE with the header.
// Housekeeping thread. O(keep) renames.
void rotate_csv() noexcept {
  (void)std::fclose(g_csv);
  g_csv = nullptr;
  std::array<char, 4096> from{};
  std::array<char, 4096> to{};
  bool ok = true;
  for (std::size_t k = g_csv_keep; k >= 1U && ok; --k) {
    if (k > 1U) {
      (void)std::snprintf(from.data(), from.size(), "%s.%zu", g_csv_path, k - 1U);
    } else {
      (void)std::snprintf(from.data(), from.size(), "%s", g_csv_path);
    }
    (void)std::snprintf(to.data(), to.size(), "%s.%zu", g_csv_path, k);
    ok = std::rename(from.data(), to.data()) == 0 || errno == ENOENT;
  }
  g_csv = ok ? std::fopen(g_csv_path, "w") : nullptr;
  if (g_csv == nullptr) {
    g_csv_rotate_failures.fetch_add(1U, std::memory_order_relaxed);
    log_line(kLogWarning, "CSV log %s: rotation failed (%s): CSV stopped\n", g_csv_path,
             std::strerror(errno));
    return;
  }
  (void)std::setvbuf(g_csv, g_csv_buffer.data(), _IOFBF, g_csv_buffer.size());
  log_header(g_csv);
  g_csv_rotations.fetch_add(1U, std::memory_order_relaxed);
}

// Formats one CSV row into the ring (the cycle's side). O(1), no heap.
void log_row(const dp::app::DpNodeTelemetry& t) noexcept {
  char* slot = g_csv_ring.begin_write();
  if (slot == nullptr) {
    g_csv_dropped.fetch_add(1U, std::memory_order_relaxed);
    return;
  }
  const int n = std::snprintf(
      slot, kCsvRowBytes,
      "%.3f,%u,%llu,%.3f,%.3f,%.5f,%.3f,%.3f,%.5f,%.3f,%.3f,%.5f,%.4f,%.4f,%.6f,"
      "%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%lld\n",
      static_cast<double>(t.time_ns) * 1e-9, static_cast<unsigned>(t.mode),
      static_cast<unsigned long long>(t.active_alarms), t.setpoint_raw.x(), t.setpoint_raw.y(),
      t.setpoint_raw.z(), t.setpoint_ref.x(), t.setpoint_ref.y(), t.setpoint_ref.z(), t.eta.x(),
      t.eta.y(), t.eta.z(), t.nu.x(), t.nu.y(), t.nu.z(), t.tau_cmd.x(), t.tau_cmd.y(),
      t.tau_cmd.z(), t.tau_allocated.x(), t.tau_allocated.y(), t.tau_allocated.z(),
      static_cast<long long>(t.controller_compute_ns));
  g_csv_ring.commit(n > 0 ? static_cast<std::size_t>(n) : 0U);
}

const char* mode_name(dp::app::DpMode m) noexcept {
  switch (m) {
    case dp::app::DpMode::kStandby:
      return "STANDBY";
    case dp::app::DpMode::kDynamicPositioning:
      return "DP";
    case dp::app::DpMode::kDpDegraded:
      return "DP degraded";
  }
  return "?";
}

// The event ring's records: the journal priority (one digit), then the line. begin_event gives
// the slot for the line (kEventBytes - 1 bytes), or nullptr when the ring is full (counted);
// commit_event takes snprintf's result. O(1).
constexpr std::size_t kEventTextBytes = kEventBytes - 1U;
char* begin_event(int level) noexcept {
  char* slot = g_event_ring.begin_write();
  if (slot == nullptr) {
    g_events_dropped.fetch_add(1U, std::memory_order_relaxed);
    return nullptr;
  }
  slot[0] = static_cast<char>('0' + level);
  return slot + 1;
}
void commit_event(int n) noexcept {
  const int text = std::clamp(n, 0, static_cast<int>(kEventTextBytes) - 1);
  g_event_ring.commit(1U + static_cast<std::size_t>(text));
}

// One event line: "WHAT NAME at T s" (notice). O(1).
void push_event(const char* what, const char* name, double t_s) noexcept {
  char* text = begin_event(kLogNotice);
  if (text != nullptr) {
    commit_event(std::snprintf(text, kEventTextBytes, "%s %s at %.1f s", what, name, t_s));
  }
}

// A change that raises an alert: into active-unacknowledged, or a caution into active (it has
// nothing to acknowledge). O(1).
bool is_raise(const dp::app::AlertChange& c) noexcept {
  using dp::app::AlertState;
  return c.state == AlertState::kActiveUnacknowledged ||
         (c.state == AlertState::kActiveAcknowledged &&
          c.priority == dp::app::AlertPriority::kCaution);
}

// What an alert change means to a reader of the log: "raised", "acknowledged", "rectified"
// (gone, not yet acknowledged) or "cleared". O(1).
const char* alert_change_verb(const dp::app::AlertChange& c) noexcept {
  using dp::app::AlertState;
  if (is_raise(c)) {
    return "alert raised";
  }
  switch (c.state) {
    case AlertState::kActiveAcknowledged:
      return "alert acknowledged";
    case AlertState::kRectifiedUnacknowledged:
      return "alert rectified";
    case AlertState::kNormal:
      return c.previous == AlertState::kRectifiedUnacknowledged ? "alert acknowledged"
                                                                : "alert cleared";
    case AlertState::kActiveUnacknowledged:
      break;  // a raise
  }
  return "alert";
}

// One alert change: "VERB NAME (KIND N) at T s [PRIORITY]", N counted from 1. Journal priority
// of a raise by its alert priority (alarm err, warning warning, caution notice); every other
// change notice. O(1).
void push_alert(const dp::app::AlertChange& c) noexcept {
  const bool raise = is_raise(c);
  const int level = raise && c.priority == dp::app::AlertPriority::kAlarm     ? kLogError
                    : raise && c.priority == dp::app::AlertPriority::kWarning ? kLogWarning
                                                                              : kLogNotice;
  char* text = begin_event(level);
  if (text == nullptr) {
    return;
  }
  const char* verb = alert_change_verb(c);
  const char* name = dp::app::alarm_name(c.alarm);
  const char* prio = dp::app::priority_name(c.priority);
  const double t_s = static_cast<double>(c.time_ns) * 1e-9;
  std::array<char, 48> unit{};
  commit_event(
      !dp::programs::format_alert_unit(c.alarm, c.unit, unit.data(), unit.size())
          ? std::snprintf(text, kEventTextBytes, "%s %s at %.1f s [%s]", verb, name, t_s, prio)
          : std::snprintf(text, kEventTextBytes, "%s %s (%s) at %.1f s [%s]", verb, name,
                          unit.data(), t_s, prio));
}

// The periodic health line (every --health-period-s, default 60 s; issue 15; info), formatted
// in the cycle into the event ring like an alert: what a log reader wants without stopping
// dpfw. O(1).
void push_health(const dp::app::DpNodeTelemetry& t, const dp::app::LoopTimer& timer,
                 const dp::app::DpNode& node) noexcept {
  char* text = begin_event(kLogInfo);
  if (text == nullptr) {
    return;
  }
  const dp::app::DpNodeCounters& c = node.counters();
  commit_event(std::snprintf(
      text, kEventTextBytes,
      "health at %.0f s: %s, alarms 0x%08llx, cycle p99 %.0f us, overruns %u, rx %u/%u, tx fail "
      "%u",
      static_cast<double>(t.time_ns) * 1e-9, mode_name(t.mode),
      static_cast<unsigned long long>(t.active_alarms), timer.cycle_time().percentile_us(0.99),
      timer.overruns().value(), c.rx_sensor_frames.value(), c.rx_control_frames.value(),
      c.tx_send_failures.value()));
}

// Alert changes since the last cycle (the node's change ring, in order, per unit) and mode
// changes into the event ring: "alert raised NAME (KIND N) at T s [PRIORITY]", and a move of the
// datum. O(changes).
void log_events(const dp::app::DpNode& node) noexcept {
  static dp::app::DpMode prev_mode = dp::app::DpMode::kStandby;
  const dp::app::DpNodeTelemetry& t = node.telemetry();
  std::array<dp::app::AlertChange, 16> changes{};
  for (std::size_t n = node.alerts().read_changes(g_alert_log_cursor, changes, g_alert_log_lost);
       n > 0U; n = node.alerts().read_changes(g_alert_log_cursor, changes, g_alert_log_lost)) {
    for (std::size_t i = 0U; i < n; ++i) {
      push_alert(changes[i]);
    }
  }
  if (t.mode != prev_mode) {
    push_event("mode", mode_name(t.mode), static_cast<double>(t.time_ns) * 1e-9);
  }
  prev_mode = t.mode;
  // A babbler: which identifier, how fast (the alert names the bus only).
  static std::array<bool, 2> babbling{};
  for (std::size_t b = 0U; b < babbling.size(); ++b) {
    const dp::app::BabblerCheck& bc = node.babbler(dp::protocol::bus_of_index(b));
    if (bc.babbling() && !babbling[b]) {
      char* text = begin_event(kLogWarning);
      if (text != nullptr) {
        commit_event(std::snprintf(text, kEventTextBytes,
                                   "%s bus: identifier 0x%0*X sends %.0f frames/s (babbler) at "
                                   "%.1f s",
                                   dp::protocol::bus_name(dp::protocol::bus_of_index(b)),
                                   bc.last_extended() ? 8 : 3, static_cast<unsigned>(bc.last_id()),
                                   bc.last_rate_hz(), static_cast<double>(t.time_ns) * 1e-9));
      }
    }
    babbling[b] = bc.babbling();
  }
  // A bus losing frames: how much of it (the alert names the bus only), and its peak when over.
  static std::array<bool, 2> losing{};
  for (std::size_t b = 0U; b < losing.size(); ++b) {
    const dp::app::FrameLossCheck& fl = node.frame_loss(dp::protocol::bus_of_index(b));
    if (fl.lossy() != losing[b]) {
      char* text = begin_event(kLogWarning);
      if (text != nullptr) {
        const double window_s = static_cast<double>(node.config().frame_loss.window_ns) * 1e-9;
        commit_event(
            fl.lossy()
                ? std::snprintf(
                      text, kEventTextBytes,
                      "%s bus: %.1f %% of the sequenced frames lost over %.0f s at %.1f s",
                      dp::protocol::bus_name(dp::protocol::bus_of_index(b)),
                      100.0 * fl.last_ratio(), window_s, static_cast<double>(t.time_ns) * 1e-9)
                : std::snprintf(text, kEventTextBytes,
                                "%s bus: frame loss over (peak %.1f %% over %.0f s) at %.1f s",
                                dp::protocol::bus_name(dp::protocol::bus_of_index(b)),
                                100.0 * fl.peak_ratio(), window_s,
                                static_cast<double>(t.time_ns) * 1e-9));
      }
    }
    losing[b] = fl.lossy();
  }
  // A redundant pair: "role standby at 1.0 s", "role active at 300.4 s" (issue 13).
  static dp::app::RedundancyRole prev_role = dp::app::RedundancyRole::kListening;
  if (node.config().redundancy.enabled && t.role != prev_role) {
    push_event("role", dp::app::role_name(t.role), static_cast<double>(t.time_ns) * 1e-9);
    prev_role = t.role;
  }
  // ... and its health: "health degraded at 300.0 s" (what the peer's takeover decision reads).
  static dp::app::RedundancyHealth prev_health = dp::app::RedundancyHealth::kUnable;
  if (node.config().redundancy.enabled && t.health != prev_health) {
    push_event("health", dp::app::health_name(t.health), static_cast<double>(t.time_ns) * 1e-9);
    prev_health = t.health;
  }
  // A NAME-bound sensor's device claimed another address (issue 14): it keeps its role.
  static std::uint32_t moves_seen = 0U;
  const dp::app::AddressMove& mv = node.decoder().address_book().last_move();
  if (mv.sequence != moves_seen) {
    moves_seen = mv.sequence;
    std::array<char, 64> units{};
    std::size_t used = 0U;
    const dp::app::AddressBook& book = node.decoder().address_book();
    for (std::size_t d = 0U; d < dp::app::kMaxSensorDevices; ++d) {
      for (std::size_t u = 0U; u < dp::app::kMaxSensorUnits; ++u) {
        if (book.name(d, u) == mv.name && used + 2U < units.size()) {
          std::array<char, 24> one{};
          (void)dp::programs::format_sensor_unit(d, u, one.data(), one.size());
          const int w = std::snprintf(&units.at(used), units.size() - used, "%s%s",
                                      used > 0U ? ", " : "", one.data());
          used = std::min(used + (w > 0 ? static_cast<std::size_t>(w) : 0U), units.size() - 1U);
        }
      }
    }
    std::array<char, dp::protocol::kIsoNameTextSize> name{};
    dp::protocol::format_iso_name(mv.name, name);
    std::array<char, 8> from{};
    (void)std::snprintf(from.data(), from.size(), "none");
    if (mv.from != dp::app::kNoSource) {
      (void)std::snprintf(from.data(), from.size(), "%u", static_cast<unsigned>(mv.from));
    }
    char* text = begin_event(kLogNotice);
    if (text != nullptr) {
      commit_event(std::snprintf(text, kEventTextBytes,
                                 "sensor %s (NAME %s) claimed address %u (was %s) at %.1f s",
                                 units.data(), name.data(), static_cast<unsigned>(mv.to),
                                 from.data(), static_cast<double>(t.time_ns) * 1e-9));
    }
  }
  // The datum every position is measured from moved (issue 14: it follows the ship in STANDBY).
  if (node.outputs().datum_moved) {
    char* text = begin_event(kLogNotice);
    if (text != nullptr) {
      commit_event(std::snprintf(text, kEventTextBytes,
                                 "datum moved to %.5f deg, %.5f deg at %.1f s", t.datum_lat_deg,
                                 t.datum_lon_deg, static_cast<double>(t.time_ns) * 1e-9));
    }
  }
}

// The housekeeping thread's writes: every record in the rings. O(records).
void drain_logs() noexcept {
  std::size_t len = 0U;
  for (const char* r = g_csv_ring.front(len); r != nullptr; r = g_csv_ring.front(len)) {
    if (g_csv != nullptr && g_csv_limit_bytes > 0U && g_csv_bytes + len > g_csv_limit_bytes) {
      rotate_csv();
    }
    if (g_csv != nullptr) {
      g_csv_bytes += std::fwrite(r, 1U, len, g_csv);
    } else if (g_csv_path != nullptr) {
      g_csv_dropped.fetch_add(1U, std::memory_order_relaxed);  // the CSV stopped
    }
    g_csv_ring.pop();
  }
  if (g_csv != nullptr) {
    (void)std::fflush(g_csv);
  }
  for (const char* r = g_event_ring.front(len); r != nullptr; r = g_event_ring.front(len)) {
    // The record's first byte is its journal priority (begin_event).
    if (len > 0U) {
      log_line(r[0] - '0', "%.*s\n", static_cast<int>(len - 1U), r + 1);
    }
    g_event_ring.pop();
  }
}

// Objects of the run phase: static storage, constructed before main, nothing on the heap.
dp::hal::SocketCanBus g_sensor_bus;
dp::hal::SocketCanBus g_control_bus;
dp::app::DpNode g_node;
dp::app::LoopTimer g_timer;
dp::programs::DpfwConfig g_cfg;

}  // namespace

int main(int argc, char** argv) {
  g_journal = std::getenv("JOURNAL_STREAM") != nullptr;
  Options opt;
  const Parse parsed = parse_options(argc, argv, opt);
  if (parsed == Parse::kHelp) {
    usage(stdout);
    return 0;
  }
  if (parsed == Parse::kVersion) {
    std::printf("dpfw %s\n", dp::build_version());
    return 0;
  }
  if (parsed == Parse::kUsageError) {
    usage(stderr);
    return 2;
  }
  dp::programs::ErrorText err{};
  if (g_notifier.init_from_environment() != Status::kOk) {
    log_line(kLogError,
             "NOTIFY_SOCKET / WATCHDOG_USEC: not a socket name or not a number of "
             "microseconds (sd_notify(3))\n");
    return 2;
  }
  if (dp::programs::default_dpfw_config(g_cfg) != Status::kOk) {
    log_line(kLogError, "compiled-in default configuration invalid\n");
    return 2;
  }
  const char* vessel_dir = opt.check_vessel != nullptr ? opt.check_vessel
                           : opt.vessel != nullptr     ? opt.vessel
                                                       : kInstalledVesselDir;
  dp::vessel::VesselIdentity vessel{};
  dp::vessel::PackageError vessel_err{};
  const Status loaded = dp::vessel::load_vessel_package(vessel_dir, g_cfg.node, vessel, vessel_err);
  if (loaded != Status::kOk) {
    log_line(kLogError, "%s\n", vessel_err.data());
    if (opt.vessel == nullptr && opt.check_vessel == nullptr && loaded == Status::kIoError) {
      log_line(kLogError,
               "no vessel package: give --vessel DIR, or install one at %s "
               "(firmware/vessel/README.md)\n",
               kInstalledVesselDir);
    }
    if (opt.check_vessel != nullptr) {
      std::printf("vessel package %s: REFUSED\n", vessel_dir);
    }
    return 2;
  }
  if (opt.config != nullptr &&
      dp::programs::load_dpfw_config_file(opt.config, g_cfg, err) != Status::kOk) {
    log_line(kLogError, "%s: %s\n", opt.config, err.data());
    if (opt.check_vessel != nullptr) {
      std::printf("vessel package %s: OK, site file %s: REFUSED\n", vessel_dir, opt.config);
    }
    return 2;
  }
  if (opt.has_datum) {  // the operator's site datum replaces the package's, and stays there
    g_cfg.node.estimator.origin_lat_rad = opt.datum_lat_deg * dp::kRadPerDeg;
    g_cfg.node.estimator.origin_lon_rad = opt.datum_lon_deg * dp::kRadPerDeg;
    g_cfg.node.estimator.datum_follow_m = 0.0;
  }
  // On the grid DpDatum carries (the estimator rounds the same way), so the log says what runs.
  g_cfg.node.estimator.origin_lat_rad =
      dp::estimation::to_datum_grid(g_cfg.node.estimator.origin_lat_rad);
  g_cfg.node.estimator.origin_lon_rad =
      dp::estimation::to_datum_grid(g_cfg.node.estimator.origin_lon_rad);
  if (opt.check_vessel == nullptr && !load_bus_keys(opt.key_dir, g_cfg.node.security)) {
    return 2;
  }
  std::array<char, 96> datum_mode{};
  if (g_cfg.node.estimator.datum_follow_m > 0.0) {
    (void)std::snprintf(datum_mode.data(), datum_mode.size(),
                        "follows the ship in STANDBY beyond %.0f m",
                        g_cfg.node.estimator.datum_follow_m);
  } else {
    (void)std::snprintf(datum_mode.data(), datum_mode.size(), "fixed");
  }
  if (opt.check_vessel != nullptr) {
    const dp::Vector3 bound = dp::vessel::layout_force_bound(g_cfg.node.allocator);
    std::printf(
        "vessel package %s: OK\n"
        "vessel %s: length %.1f m, beam %.1f m, %zu thrusters, controller %s\n"
        "limits %.0f N surge, %.0f N sway, %.0f N m yaw (the layout gives at most %.0f N, %.0f N, "
        "%.0f N m)\n"
        "datum %.5f deg N, %.5f deg E, %s\n",
        vessel_dir, vessel.name.data(), vessel.length_overall_m, vessel.beam_m,
        vessel.thruster_count, dp::app::to_string(g_cfg.node.controller_kind),
        g_cfg.node.limits.max_abs.x(), g_cfg.node.limits.max_abs.y(), g_cfg.node.limits.max_abs.z(),
        bound.x(), bound.y(), bound.z(), g_cfg.node.estimator.origin_lat_rad * dp::kDegPerRad,
        g_cfg.node.estimator.origin_lon_rad * dp::kDegPerRad, datum_mode.data());
    print_sensor_bindings(g_cfg.node.decoder);
    return 0;
  }
  log_line(kLogInfo, "version %s\n", dp::build_version());
  log_line(kLogInfo, "vessel %s (%s): %zu thrusters; datum %.5f deg, %.5f deg (%s), %s\n",
           vessel.name.data(), vessel_dir, vessel.thruster_count,
           g_cfg.node.estimator.origin_lat_rad * dp::kDegPerRad,
           g_cfg.node.estimator.origin_lon_rad * dp::kDegPerRad,
           opt.has_datum ? "--datum" : "the package's", datum_mode.data());
  if ((opt.sensor_if != nullptr &&
       dp::programs::set_interface(g_cfg.sensor_interface, opt.sensor_if) != Status::kOk) ||
      (opt.control_if != nullptr &&
       dp::programs::set_interface(g_cfg.control_interface, opt.control_if) != Status::kOk)) {
    log_line(kLogError, "interface name must have 1..15 characters\n");
    return 2;
  }
  if (opt.period_ms > 0.0 &&
      dp::programs::set_period(g_cfg, static_cast<TimeNs>(opt.period_ms * 1e6), err) !=
          Status::kOk) {
    log_line(kLogError, "--period-ms: %s\n", err.data());
    return 2;
  }
  const char* field = nullptr;
  if (dp::app::validate_node_config(g_cfg.node, &field) != Status::kOk) {
    log_line(kLogError, "configuration field '%s' invalid\n", field ? field : "?");
    return 2;
  }

  // Clock: 1 = CLOCK_MONOTONIC, else the accelerated clock of the HIL runs.
  static dp::hal::ScaledClock scaled{opt.time_scale};
  dp::hal::Clock* clock = &g_mono;
  if (opt.time_scale != 1.0) {
    if (!scaled.valid()) {
      log_line(kLogError, "invalid --time-scale\n");
      return 2;
    }
    clock = &scaled;
  }
  g_cfg.node.compute_clock = clock;

  if (opt.log_csv != nullptr) {
    g_csv = std::fopen(opt.log_csv, "w");
    if (g_csv == nullptr) {
      log_line(kLogError, "cannot open %s: %s\n", opt.log_csv, std::strerror(errno));
      return 2;
    }
    g_csv_path = opt.log_csv;
    g_csv_limit_bytes = static_cast<std::size_t>(opt.log_csv_max_mb * 1e6);
    g_csv_keep = static_cast<std::size_t>(opt.log_csv_keep);
    (void)std::setvbuf(g_csv, g_csv_buffer.data(), _IOFBF, g_csv_buffer.size());
    log_header(g_csv);
  }

  dp::hal::SocketCanConfig sc{};
  dp::hal::SocketCanConfig cc{};
  if (sc.set_interface(g_cfg.sensor_interface.data()) != Status::kOk ||
      cc.set_interface(g_cfg.control_interface.data()) != Status::kOk ||
      sensor_filters(*g_cfg.node.decoder.sensors, sc,
                     g_cfg.node.redundancy.enabled && g_cfg.node.redundancy.state_on_sensor_bus) !=
          Status::kOk ||
      control_filters(cc, g_cfg.node.redundancy.enabled) != Status::kOk) {
    log_line(kLogError, "bad interface configuration\n");
    return 2;
  }
  if (g_sensor_bus.open(sc, *clock) != Status::kOk) {
    log_line(kLogError, "cannot open sensor bus %s: %s\n", g_cfg.sensor_interface.data(),
             std::strerror(g_sensor_bus.last_errno()));
    return 1;
  }
  if (g_control_bus.open(cc, *clock) != Status::kOk) {
    log_line(kLogError, "cannot open control bus %s: %s\n", g_cfg.control_interface.data(),
             std::strerror(g_control_bus.last_errno()));
    return 1;
  }
  // The bus monitors (a babbler on an identifier dpfw's filters drop is seen too). One that
  // cannot open leaves its bus without babbler detection: a warning, not a refusal.
  if (g_sensor_monitor.open(g_cfg.sensor_interface.data(), *clock) != Status::kOk) {
    log_line(kLogWarning, "cannot open the sensor bus monitor on %s: %s (no babbler detection)\n",
             g_cfg.sensor_interface.data(), std::strerror(g_sensor_monitor.last_errno()));
  }
  if (g_control_monitor.open(g_cfg.control_interface.data(), *clock) != Status::kOk) {
    log_line(kLogWarning, "cannot open the control bus monitor on %s: %s (no babbler detection)\n",
             g_cfg.control_interface.data(), std::strerror(g_control_monitor.last_errno()));
  }
  if (g_node.init(g_cfg.node, g_sensor_bus, g_control_bus) != Status::kOk) {
    const char* part = g_node.refused_part();
    log_line(kLogError, "DpNode refused the configuration: %s\n", part != nullptr ? part : "?");
    return 2;
  }
  // The version on the bus (DpVersion, once per second), from the same text as --version.
  const dp::VersionFields version = dp::parse_version(dp::build_version());
  if (!version.valid) {
    log_line(kLogWarning, "WARNING: version '%s' does not fit DpVersion: sent as 0.0.0+unknown\n",
             dp::build_version());
  }
  g_node.set_version(version);

  // Supervised restart: resume from the persisted state, then keep it up to date.
  if (opt.state_file != nullptr) {
    g_state.path = opt.state_file;
    if (dp::programs::read_boot_id(g_state.boot) != Status::kOk) {
      log_line(kLogWarning, "WARNING: no boot id: a state file will never resume\n");
    }
    dp::programs::ResumeState st{};
    dp::programs::StateText why{};
    const Status rd = dp::programs::read_resume_state(opt.state_file, st, why);
    if (rd == Status::kOk && st.latched_thrusters != 0U) {
      // A unit found failing stays out until the operator resets it, restart or not.
      g_node.restore_thruster_latches(st.latched_thrusters);
      log_line(kLogWarning, "thrusters latched before the restart stay out (mask 0x%x)\n",
               static_cast<unsigned>(st.latched_thrusters));
    }
    if (rd == Status::kOk &&
        dp::programs::should_resume(st, g_state.boot, g_mono.now_ns(), opt.time_scale,
                                    g_cfg.node.timeouts.resume_window_ns, why)) {
      // The setpoint is measured from the datum it was held in (it may have followed the ship).
      if (g_node.set_datum(st.datum_lat_deg * dp::kRadPerDeg, st.datum_lon_deg * dp::kRadPerDeg) !=
          Status::kOk) {
        log_line(kLogWarning, "state file %s: datum %.5f, %.5f refused: not resuming\n",
                 opt.state_file, st.datum_lat_deg, st.datum_lon_deg);
      } else if (g_node.request_resume(st.setpoint,
                                       clock->now_ns() + g_cfg.node.timeouts.resume_timeout_ns) ==
                 Status::kOk) {
        log_line(kLogNotice,
                 "resuming DP after a restart (state %s): setpoint %.2f m N, %.2f m E, "
                 "%.2f deg (datum %.5f, %.5f)\n",
                 why.data(), st.setpoint.x(), st.setpoint.y(), st.setpoint.z() * dp::kDegPerRad,
                 st.datum_lat_deg, st.datum_lon_deg);
      }
    } else {
      log_line(kLogWarning, "state file %s: not resuming (%s); starting in STANDBY\n",
               opt.state_file, why.data());
    }
    publish_state(g_node.telemetry(), g_node.thruster_latches());
    write_state(false);  // until the first cycle: nothing to resume from a crash during start-up
  }
  pthread_t writer{};
  const int thread_rc = pthread_create(&writer, nullptr, housekeeping, nullptr);
  if (thread_rc != 0) {
    log_line(kLogError, "cannot start the housekeeping thread (logs, resume state): %s\n",
             std::strerror(thread_rc));
    return 1;
  }

  // SCHED_OTHER as the housekeeping thread (created before apply_realtime).
  std::array<pthread_t, 2> monitor_threads{};
  std::array<bool, 2> monitor_running{};
  std::array<dp::programs::BusMonitor*, 2> monitors{&g_sensor_monitor, &g_control_monitor};
  for (std::size_t b = 0U; b < monitors.size(); ++b) {
    monitor_running[b] =
        monitors[b]->is_open() &&
        pthread_create(&monitor_threads[b], nullptr, bus_monitor_thread, monitors[b]) == 0;
    if (monitors[b]->is_open() && !monitor_running[b]) {
      log_line(kLogWarning, "cannot start the %s bus monitor thread (no babbler detection)\n",
               dp::protocol::bus_name(dp::protocol::bus_of_index(b)));
    }
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  (void)sigemptyset(&sa.sa_mask);
  (void)sigaction(SIGINT, &sa, nullptr);
  (void)sigaction(SIGTERM, &sa, nullptr);

  if (opt.realtime) {
    dp::hal::RealtimeReport rep{};
    const Status rt = dp::hal::apply_realtime(dp::hal::RealtimeRequest{}, rep);
    if (rt != Status::kOk) {
      log_line(kLogWarning,
               "WARNING: real-time set-up degraded: memory %s (%s), SCHED_FIFO %s (%s); "
               "running with normal scheduling, cycle timing may suffer\n",
               rep.memory_locked ? "locked" : "NOT locked",
               rep.memory_errno != 0 ? std::strerror(rep.memory_errno) : "ok",
               rep.fifo_active ? "active" : "NOT active",
               rep.sched_errno != 0 ? std::strerror(rep.sched_errno) : "ok");
    }
  }

  const TimeNs period = g_cfg.node.period_ns;
  const TimeNs start = clock->now_ns();
  const TimeNs duration = static_cast<TimeNs>(opt.duration_s * 1e9);
  if (g_timer.init(period, start) != Status::kOk) {
    return 2;
  }
  log_line(kLogInfo,
           "running: sensor %s, control %s, period %lld ms, time scale %g, "
           "controller %s\n",
           g_cfg.sensor_interface.data(), g_cfg.control_interface.data(),
           static_cast<long long>(period / dp::kNsPerMs), opt.time_scale,
           dp::app::to_string(g_cfg.node.controller_kind));
  const std::uint64_t stats_every =
      static_cast<std::uint64_t>(std::max<TimeNs>(1, dp::kNsPerS / period));
  const std::uint64_t health_every =
      opt.health_period_s > 0.0 ? static_cast<std::uint64_t>(std::max<TimeNs>(
                                      1, static_cast<TimeNs>(opt.health_period_s * 1e9) / period))
                                : 0U;
  if (g_notifier.active()) {
    (void)g_notifier.ready();  // a refused datagram is counted (supervision.send_failures)
    g_watchdog.start(g_notifier.watchdog_interval_ns(), g_mono.now_ns(),
                     g_timer.overruns().value());
    log_line(kLogInfo, "systemd notified READY=1, watchdog %s (%lld ms)\n",
             g_notifier.watchdog_interval_ns() > 0 ? "on" : "off",
             static_cast<long long>(g_notifier.watchdog_interval_ns() / dp::kNsPerMs));
  }
  while (g_stop == 0) {
    (void)clock->sleep_until(g_timer.next_wakeup_ns());
    const TimeNs now = clock->now_ns();
    g_timer.on_wake(now);
    if (g_timer.cycles() % stats_every == 0U) {
      dp::app::CycleStatsReport cs{};
      cs.cycle_time_p99_us = g_timer.cycle_time().percentile_us(0.99);
      cs.lateness_p99_us = g_timer.lateness().percentile_us(0.99);
      cs.overruns = g_timer.overruns().value();
      cs.slips = g_timer.slips().value();
      g_node.set_cycle_stats(cs);
    }
    for (std::size_t b = 0U; b < monitors.size(); ++b) {
      dp::app::BusLoadReport load{};
      TimeNs made_ns = 0;
      if (monitor_running[b] && monitors[b]->latest(load, made_ns)) {
        g_node.set_bus_load(b == 0U ? dp::protocol::Bus::kSensor : dp::protocol::Bus::kControl,
                            load, made_ns);
      }
    }
    (void)g_node.run_cycle(now);
    if (g_state.path != nullptr) {  // only a kept state needs publishing
      publish_state(g_node.telemetry(), g_node.thruster_latches());
    }
    if (opt.log_csv != nullptr) {  // g_csv belongs to the housekeeping thread
      log_row(g_node.telemetry());
    }
    log_events(g_node);
    if (health_every > 0U && g_timer.cycles() % health_every == 0U) {
      push_health(g_node.telemetry(), g_timer, g_node);
    }
    g_timer.on_cycle_end(clock->now_ns());
    g_watchdog.on_cycle(g_notifier, g_mono.now_ns(), g_timer.overruns().value());
    if (duration > 0 && now - start >= duration) {
      break;
    }
  }
  (void)g_notifier.stopping();
  g_state.stop.store(true, std::memory_order_relaxed);
  (void)pthread_join(writer, nullptr);
  for (std::size_t b = 0U; b < monitors.size(); ++b) {
    if (monitor_running[b]) {
      (void)pthread_join(monitor_threads[b], nullptr);
    }
  }
  drain_logs();
  if (g_csv != nullptr) {
    (void)std::fclose(g_csv);
  }
  std::printf(
      "log.csv_dropped %u\nlog.events_dropped %u\nlog.alert_changes_lost %u\nlog.csv_rotations "
      "%u\nlog.csv_rotate_failures %u\n",
      g_csv_dropped.load(), g_events_dropped.load(), g_alert_log_lost, g_csv_rotations.load(),
      g_csv_rotate_failures.load());
  if (g_state.path != nullptr) {
    write_state(false);  // a deliberate stop does not resume
    std::printf("state.write_failures %u\n", g_state.write_failures.load());
  }
  print_report(g_timer, g_node, g_sensor_bus, g_control_bus);
  std::printf(
      "supervision.sent %u\nsupervision.send_failures %u\nsupervision.watchdog_pings %u\n"
      "supervision.watchdog_withheld %u\n",
      g_notifier.counters().sent.value(), g_notifier.counters().send_failures.value(),
      g_watchdog.pings.value(), g_watchdog.withheld.value());
  std::fflush(stdout);
  return 0;
}
