// dp-plant-node: the simulated vessel as the HIL plant process on SocketCAN.
//
//   dp-plant-node SCENARIO.toml --sensor-if vcan0 --control-if vcan1 [--time-scale K]
//                 [--duration-s S] [--log-dir DIR] [--record-bus] [--command-timeout-s T]
//                 [--dropout SENSOR:INDEX:START_S:END_S[,...]] [--gnss-rate-hz HZ]
//                 [--faults TIMELINE.toml] [--vessel DIR]
//
// A fixed-rate loop at the plant step (scenario step_s, 20 Hz by default) on absolute deadlines
// of the HAL clock: MonotonicClock, or ScaledClock(K) for accelerated HIL (dpfw uses the same
// clock with the same K, so both sides agree on time). After an overrun the loop re-phases
// (firmware/app/loop_timer.hpp) and the plant catches up in one longer step. The scenario's
// thrust schedule is not used (thrust comes from the bus); its generalised force entries are
// applied as external loads. Exits on SIGINT/SIGTERM or after the duration, printing counters
// and loop timing. Exit status: 0 ok, 1 a run-time failure, 2 a bad argument (named with the
// reason, e.g. 'dp-plant-node: --time-scale: "abc" is not a number') or a refused scenario;
// --help prints the help and exits 0.
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/app/loop_timer.hpp"
#include "firmware/security/key_file.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "hal/time/realtime_clock.hpp"
#include "hal/time/scaled_clock.hpp"
#include "sim_host/can_node/bus_fault_injector.hpp"
#include "sim_host/can_node/node_log.hpp"
#include "sim_host/can_node/plant_node.hpp"
#include "sim_host/plant/scenario/scenario.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_signal(int /*sig*/) {
  g_stop = 1;
}

struct Options {
  std::string scenario;
  std::string sensor_if;
  std::string control_if;
  /// --control-far-if / --far-thrusters: the control bus as two segments (a cut between drives,
  /// HIL; issue 13): the drives named sit on the far segment's interface.
  std::string control_far_if;
  std::vector<std::string> far_thrusters;
  double time_scale{1.0};
  std::optional<double> duration_s;
  std::string log_dir;
  bool record_bus{false};
  std::optional<double> command_timeout_s;
  std::optional<double> gnss_rate_hz;
  std::vector<dp::faults::Fault> dropouts;  ///< --dropout, as dropout faults of the timeline
  std::string faults_file;
  std::string vessel_dir;
  std::string key_dir{dp::security::kDefaultKeyDir};
};

const char* kUsage =
    "usage: dp-plant-node SCENARIO.toml --sensor-if IF --control-if IF [--time-scale K]\n"
    "                     [--duration-s S] [--log-dir DIR] [--record-bus]\n"
    "                     [--command-timeout-s T] [--dropout SENSOR:INDEX:START_S:END_S[,...]]\n"
    "                     [--gnss-rate-hz HZ] [--faults TIMELINE.toml] [--vessel DIR]\n"
    "                     [--control-far-if IF --far-thrusters ID[,ID...]]\n"
    "                     [--key-dir DIR]\n"
    "  --key-dir: where dpfw.key is (default /etc/dpfw/keys): the drives verify dpfw's commands.\n"
    "  --vessel: the vessel package whose sensors.json gives the source addresses the plant\n"
    "    sends from (default firmware/config/vessels/paper_ship_76m; dpfw loads the same).\n"
    "  --faults injects a fault timeline (sim_host/faults/README.md), plant time in seconds.\n"
    "  --gnss-rate-hz overrides the rate of every GNSS receiver of the sensor file.\n"
    "  SENSOR is gnss, gyro, rate_of_turn, mru or wind; INDEX counts from 0.\n"
    "  --duration-s 0 runs until SIGINT/SIGTERM; the default is the scenario's duration_s.\n";

double parse_number(const std::string& option, const std::string& text) {
  double v = 0.0;
  if (!dp::cli::parse_number(text, v)) {
    throw std::invalid_argument(option + ": " + dp::cli::in_quotes(text) + " is not a number");
  }
  return v;
}

std::size_t parse_index(const std::string& option, const std::string& text) {
  long v = 0;
  if (!dp::cli::parse_integer(text, v) || v < 0) {
    throw std::invalid_argument(option + ": " + dp::cli::in_quotes(text) +
                                " is not an index (0, 1, ...)");
  }
  return static_cast<std::size_t>(v);
}

// The fault timeline's sensor names (sim_host/faults/README.md), one vocabulary for both options.
dp::faults::UnitKind parse_kind(const std::string& s) {
  using dp::faults::UnitKind;
  for (const UnitKind k :
       {UnitKind::kGnss, UnitKind::kGyro, UnitKind::kRateOfTurn, UnitKind::kMru, UnitKind::kWind}) {
    if (s == dp::faults::to_string(k)) {
      return k;
    }
  }
  throw std::invalid_argument("--dropout: unknown sensor '" + s + "' (gnss, gyro, rot, mru, wind)");
}

// SENSOR:INDEX:START_S:END_S items become dropout faults (the same injection as a timeline's).
std::vector<dp::faults::Fault> parse_dropouts(const std::string& text) {
  std::vector<dp::faults::Fault> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    std::vector<std::string> parts;
    std::stringstream fields(item);
    std::string f;
    while (std::getline(fields, f, ':')) {
      parts.push_back(f);
    }
    if (parts.size() != 4) {
      throw std::invalid_argument("--dropout: expected SENSOR:INDEX:START_S:END_S, got '" + item +
                                  "'");
    }
    dp::faults::Fault d{};
    d.unit.kind = parse_kind(parts[0]);
    d.unit.index = parse_index("--dropout index", parts[1]);
    d.kind = dp::faults::FaultKind::kDropout;
    d.start_s = parse_number("--dropout start", parts[2]);
    const double end_s = parse_number("--dropout end", parts[3]);
    if (!(end_s > d.start_s) || d.start_s < 0.0) {
      throw std::invalid_argument("--dropout: need 0 <= START_S < END_S in '" + item + "'");
    }
    d.duration_s = end_s - d.start_s;
    d.label = "dropout[" + std::to_string(out.size()) + "] " + d.unit.name() + " dropout";
    out.push_back(d);
  }
  return out;
}

// CLI11 (sim_host/tools/host_cli.hpp): exit status 2 after a bad argument, 0 after --help (the
// caller exits with *exit_status when it is set).
Options parse(int argc, char** argv, int& exit_status) {
  Options o;
  double duration_s = 0.0, command_timeout_s = 0.0, gnss_rate_hz = 0.0;
  std::string dropouts;
  using dp::hal::ScaledClock;
  CLI::App app{"dp-plant-node: the simulated vessel as the HIL plant process on SocketCAN",
               "dp-plant-node"};
  app.add_option("SCENARIO", o.scenario, "scenario TOML")->required();
  app.add_option("--sensor-if", o.sensor_if, "sensor bus interface")->required();
  app.add_option("--control-if", o.control_if, "control bus interface")->required();
  app.add_option("--control-far-if", o.control_far_if,
                 "the control bus's far segment (the drives of --far-thrusters)");
  app.add_option("--far-thrusters", o.far_thrusters, "plant thruster ids on the far segment")
      ->delimiter(',');
  app.add_option("--time-scale", o.time_scale, "clock factor K (default 1)")
      ->check(dp::cli::number(
          [](double v) { return v >= ScaledClock::kMinFactor && v <= ScaledClock::kMaxFactor; },
          "[0.01, 1000]"));
  CLI::Option* o_duration =
      app.add_option("--duration-s", duration_s, "run length, 0 = until SIGINT/SIGTERM")
          ->check(dp::cli::number_at_least(0.0));
  app.add_option("--log-dir", o.log_dir, "directory for the node's logs");
  app.add_flag("--record-bus", o.record_bus, "record both buses (needs --log-dir)");
  CLI::Option* o_timeout =
      app.add_option("--command-timeout-s", command_timeout_s, "thruster command timeout [s]")
          ->check(dp::cli::number());
  app.add_option("--dropout", dropouts, "SENSOR:INDEX:START_S:END_S[,...]");
  app.add_option("--faults", o.faults_file, "fault timeline TOML (sim_host/faults/README.md)");
  app.add_option("--vessel", o.vessel_dir, "vessel package (sensor source addresses)");
  app.add_option("--key-dir", o.key_dir, "directory of dpfw.key (default /etc/dpfw/keys)");
  CLI::Option* o_gnss =
      app.add_option("--gnss-rate-hz", gnss_rate_hz, "rate of every GNSS receiver, (0, 100]")
          ->check(dp::cli::number([](double v) { return v > 0.0 && v <= 100.0; }, "(0, 100]"));
  app.footer(kUsage);
  exit_status = dp::cli::parse(app, argc, argv, 2, kUsage);
  if (exit_status >= 0) {
    return o;
  }
  if (o_duration->count() > 0) {
    o.duration_s = duration_s;
  }
  if (o_timeout->count() > 0) {
    o.command_timeout_s = command_timeout_s;
  }
  if (o_gnss->count() > 0) {
    o.gnss_rate_hz = gnss_rate_hz;
  }
  if (!dropouts.empty()) {
    o.dropouts = parse_dropouts(dropouts);
  }
  if (o.scenario.empty()) {
    throw std::invalid_argument("missing SCENARIO.toml");
  }
  if (o.sensor_if.empty()) {
    throw std::invalid_argument("--sensor-if: required");
  }
  if (o.control_if.empty()) {
    throw std::invalid_argument("--control-if: required");
  }
  if (o.sensor_if == o.control_if) {
    throw std::invalid_argument("--sensor-if and --control-if must differ");
  }
  if (o.record_bus && o.log_dir.empty()) {
    throw std::invalid_argument("--record-bus: needs --log-dir");
  }
  if (o.control_far_if.empty() != o.far_thrusters.empty()) {
    throw std::invalid_argument("--control-far-if and --far-thrusters: both or neither");
  }
  if (!o.control_far_if.empty() &&
      (o.control_far_if == o.control_if || o.control_far_if == o.sensor_if)) {
    throw std::invalid_argument("--control-far-if: an interface of its own");
  }
  return o;
}

void open_bus(dp::hal::SocketCanBus& bus, const std::string& name, const char* option,
              const dp::hal::Clock& clock) {
  dp::hal::SocketCanConfig cfg{};
  // The plant stands for the drives and sensors, whose controllers are not the one in error
  // when the HIL injects error frames for dpfw's (BusFaultInjector, bus_off).
  cfg.error_frames = false;
  if (cfg.set_interface(name.c_str()) != dp::Status::kOk) {
    throw std::invalid_argument(std::string(option) + ": interface name too long: " + name);
  }
  if (bus.open(cfg, clock) != dp::Status::kOk) {
    throw std::runtime_error(std::string(option) + ": cannot open " + name + ": " +
                             std::strerror(bus.last_errno()));
  }
}

void print_counters(const dp::sim::PlantNode& node) {
  const dp::sim::PlantNodeCounters& c = node.counters();
  std::cout << "dp-plant-node: counters\n"
            << "  sensor_frames_sent " << c.sensor_frames_sent.value() << "\n"
            << "  control_frames_sent " << c.control_frames_sent.value() << "\n"
            << "  send_failures " << c.send_failures.value() << "\n"
            << "  far_rx_frames " << c.far_rx_frames.value() << "\n"
            << "  other_segment_commands " << c.other_segment_commands.value() << "\n"
            << "  na_frames " << c.na_frames.value() << "\n"
            << "  encode_failures " << c.encode_failures.value() << "\n"
            << "  sensor_rx_ignored " << c.sensor_rx_ignored.value() << "\n"
            << "  claim_requests " << c.claim_requests.value() << "\n"
            << "  claims_sent " << c.claims_sent.value() << "\n"
            << "  control_rx_frames " << c.control_rx_frames.value() << "\n"
            << "  unknown_id " << c.unknown_id.value() << "\n"
            << "  wrong_length " << c.wrong_length.value() << "\n"
            << "  unexpected_thruster " << c.unexpected_thruster.value() << "\n"
            << "  e2e_rejected " << c.e2e_rejected.value() << "\n"
            << "  e2e_not_yet_valid " << c.e2e_not_yet_valid.value() << "\n"
            << "  decode_errors " << c.decode_errors.value() << "\n"
            << "  not_for_us " << c.not_for_us.value() << "\n"
            << "  commands_accepted " << c.commands_accepted.value() << "\n"
            << "  command_timeouts " << c.command_timeouts.value() << "\n"
            << "  feedback_suppressed " << c.feedback_suppressed.value() << "\n"
            << "  plant_errors " << c.plant_errors.value() << "\n";
  for (std::size_t k = 0; k < node.thruster_count(); ++k) {
    const auto& e = node.command_e2e(k).counters();
    std::cout << "  thruster" << k << "_e2e ok " << e.ok.value() << " repeated "
              << e.repeated.value() << " wrong_sequence " << e.wrong_sequence.value() << " crc "
              << e.crc_errors.value() << " length " << e.length_errors.value() << " timeouts "
              << e.timeouts.value() << " lost " << e.lost_frames.value() << "\n";
  }
  // The drives' authentication of dpfw's commands (issue 16): every frame counted once.
  const dp::security::AuthVerifier& av = node.command_auth();
  for (std::size_t k = 0; k < node.thruster_count(); ++k) {
    const dp::security::AuthStreamCounters& a = av.counters(k);
    std::cout << "  thruster" << k << "_auth data " << a.data_frames.value() << " auth "
              << a.auth_frames.value() << " authentic " << a.authentic.value()
              << " unauthenticated " << a.unauthenticated.value() << " mac_mismatch "
              << a.mac_mismatch.value() << " replayed " << a.replayed.value() << " stale "
              << a.stale.value() << " orphan " << a.orphan.value() << " wrong_length "
              << a.wrong_length.value() << " reordered " << a.reordered.value() << "\n";
  }
  std::cout << "  auth_pending " << av.pending() << " authenticators "
            << av.pending_authenticators() << "\n";
}

void print_bus(const char* name, const dp::hal::CanBusStats& s, dp::hal::CanBusState st) {
  std::cout << "  " << name << " state " << dp::hal::to_string(st) << " tx " << s.tx_frames.value()
            << " deferred " << s.tx_deferred.value() << " expired " << s.tx_expired.value()
            << " queue_full " << s.tx_queue_full.value() << " io_errors " << s.tx_io_errors.value()
            << " rx " << s.rx_frames.value() << " kernel_drops " << s.rx_kernel_drops.value()
            << " error_frames " << s.error_frames.value() << "\n";
}

int run(const Options& o) {
  auto loaded = dp::plant::load_scenario(o.scenario);
  if (!loaded) {
    throw std::invalid_argument(loaded.error().message());
  }
  dp::plant::Scenario scenario = std::move(loaded).value();
  if (o.gnss_rate_hz) {
    for (auto& g : scenario.plant.sensors.gnss) {
      g.rate_hz = *o.gnss_rate_hz;
    }
  }
  const double duration = o.duration_s.value_or(scenario.duration_s);

  // The plant first (its set-up takes a while under emulation): the buses open only when the
  // loop is about to run, so no frame waits in a socket buffer meanwhile.
  dp::plant::Plant plant(scenario.plant);
  // The fault timeline before the buses too: a bad file or a unit the plant lacks is refused
  // (exit 2) before anything touches the bus.
  dp::faults::FaultTimeline timeline;
  if (!o.faults_file.empty()) {
    auto tl = dp::faults::load_fault_timeline(o.faults_file);
    if (!tl) {
      throw std::invalid_argument("--faults: " + tl.error().message());
    }
    timeline = std::move(tl).value();
  }
  timeline.faults.insert(timeline.faults.end(), o.dropouts.begin(), o.dropouts.end());
  if (!timeline.empty()) {
    (void)dp::faults::FaultInjector(timeline, plant);  // throws naming the fault and the reason
  }

  std::unique_ptr<dp::hal::Clock> clock;
  if (o.time_scale == 1.0) {
    clock = std::make_unique<dp::hal::MonotonicClock>();
  } else {
    auto sc = std::make_unique<dp::hal::ScaledClock>(o.time_scale);
    if (!sc->valid()) {
      throw std::invalid_argument("--time-scale: refused by ScaledClock");
    }
    clock = std::move(sc);
  }

  dp::hal::SocketCanBus sensor_bus;
  dp::hal::SocketCanBus control_bus;
  open_bus(sensor_bus, o.sensor_if, "--sensor-if", *clock);
  open_bus(control_bus, o.control_if, "--control-if", *clock);

  // Sensor addresses: the vessel package's, as dpfw reads them.
  dp::app::DpNodeConfig vessel_cfg;
  dp::vessel::PackageError vessel_err{};
  const std::string vessel_dir =
      o.vessel_dir.empty() ? std::string(dp::vessel::default_vessel_dir()) : o.vessel_dir;
  if (dp::vessel::node_config_from_package(vessel_dir.c_str(), vessel_cfg, vessel_err) !=
      dp::Status::kOk) {
    throw std::invalid_argument(std::string("--vessel: ") + vessel_err.data());
  }
  if (vessel_cfg.allocator.thruster_count != plant.thruster_count()) {
    throw std::invalid_argument(
        "--vessel: the package has " + std::to_string(vessel_cfg.allocator.thruster_count) +
        " thrusters, the plant scenario " + std::to_string(plant.thruster_count()));
  }
  dp::sim::PlantNodeConfig cfg = dp::sim::plant_node_config_for(vessel_cfg.decoder);
  cfg.command_timing = dp::sim::CommandTiming::kStepThenApply;
  if (o.command_timeout_s) {
    cfg.command_timeout_s = *o.command_timeout_s;
  }
  // The drives verify dpfw's thruster commands with dpfw's key (issue 16), on the wall clock
  // the nodes share (not the scaled one).
  static const dp::hal::RealtimeClock shared_wall{};
  {
    std::array<char, 512> path{};
    dp::security::KeyFileError why{};
    if (dp::security::load_key_in(o.key_dir.c_str(), dp::security::kDpfwKeyName, cfg.dpfw_key, why,
                                  path.data(), path.size()) != dp::Status::kOk) {
      throw std::invalid_argument(std::string("--key-dir: dpfw key ") + path.data() + " " +
                                  dp::security::to_string(why));
    }
  }
  cfg.verifier = vessel_cfg.security.verifier;
  cfg.freshness_clock = &shared_wall;
  if (const std::string e = dp::sim::validate(cfg); !e.empty()) {
    throw std::invalid_argument(e);
  }
  dp::sim::PlantNode node(plant, cfg, sensor_bus, control_bus);
  dp::hal::SocketCanBus control_far_bus;
  if (!o.control_far_if.empty()) {
    std::uint32_t mask = 0U;
    for (const std::string& id : o.far_thrusters) {
      std::size_t k = 0U;
      while (k < plant.thruster_count() && plant.thruster(k).spec().id != id) {
        ++k;
      }
      if (k == plant.thruster_count()) {
        throw std::invalid_argument("--far-thrusters: the plant has no thruster \"" + id + "\"");
      }
      mask |= 1U << k;
    }
    open_bus(control_far_bus, o.control_far_if, "--control-far-if", *clock);
    node.set_far_segment(&control_far_bus, mask);
    std::cout << "dp-plant-node: " << o.far_thrusters.size() << " drive(s) on the far segment "
              << o.control_far_if << "\n";
  }
  if (!timeline.empty()) {
    node.set_faults(timeline);
    std::cout << "dp-plant-node: " << timeline.faults.size() << " fault(s) from "
              << (o.faults_file.empty() ? std::string("--dropout") : o.faults_file)
              << (o.faults_file.empty() || o.dropouts.empty() ? "" : " and --dropout") << "\n";
  }

  // The timeline's bus faults act on the interfaces themselves (tc netem, ip link, cangen).
  dp::sim::BusFaultInjector bus_faults(timeline, o.sensor_if, o.control_if);
  std::size_t bus_events_printed = 0U;

  std::unique_ptr<dp::sim::PlantNodeLogger> logger;
  if (!o.log_dir.empty()) {
    dp::sim::LogOptions lo;
    lo.dir = o.log_dir;
    lo.record_bus = o.record_bus;
    lo.sensor_interface = o.sensor_if;
    lo.control_interface = o.control_if;
    logger = std::make_unique<dp::sim::PlantNodeLogger>(node, lo);
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const auto period = static_cast<dp::TimeNs>(std::llround(plant.config().step_s * 1e9));
  dp::app::LoopTimer timer;
  const dp::TimeNs start = clock->now_ns();
  if (timer.init(period, start) != dp::Status::kOk) {
    throw std::invalid_argument("simulation.step_s: must be > 0");
  }
  const auto end = start + static_cast<dp::TimeNs>(std::llround(duration * 1e9));
  std::cout << "dp-plant-node: " << o.scenario << " on " << o.sensor_if << " (sensors) and "
            << o.control_if << " (control), " << plant.thruster_count() << " thrusters, step "
            << plant.config().step_s << " s, time scale " << o.time_scale << ", duration "
            << (duration > 0.0 ? std::to_string(duration) + " s" : "until signal") << std::endl;
  const dp::hal::MonotonicClock wall;
  const dp::TimeNs wall_start = wall.now_ns();
  int rc = 0;
  while (g_stop == 0) {
    const dp::TimeNs deadline = timer.next_wakeup_ns();
    if (duration > 0.0 && deadline > end) {
      break;
    }
    (void)clock->sleep_until(deadline);
    if (g_stop != 0) {
      break;
    }
    timer.on_wake(clock->now_ns());
    const double t_s = static_cast<double>(deadline - start) * 1e-9;
    plant.set_external_force(dp::plant::schedule_entry_at(scenario, t_s).generalised_force_N);
    node.advance_to(deadline);
    if (logger) {
      logger->log_step(deadline);
    }
    if (!bus_faults.empty()) {
      const std::string why = bus_faults.poll(t_s);
      for (; bus_events_printed < bus_faults.events().size(); ++bus_events_printed) {
        const dp::sim::BusFaultEvent& e = bus_faults.events()[bus_events_printed];
        std::cout << "dp-plant-node: bus fault " << (e.started ? "start " : "clear ")
                  << bus_faults.fault(e.fault).label << " at " << e.t_s << " s: " << e.command
                  << std::endl;
      }
      if (!why.empty()) {
        std::cerr << "dp-plant-node: bus fault not applied, run stopped: " << why << "\n";
        rc = 3;
        break;
      }
    }
    timer.on_cycle_end(clock->now_ns());
    if (!node.plant_error().empty()) {
      std::cerr << "dp-plant-node: plant stopped: " << node.plant_error() << "\n";
      rc = 3;
      break;
    }
  }
  const double wall_s = static_cast<double>(wall.now_ns() - wall_start) * 1e-9;
  if (logger) {
    logger->flush();
  }
  std::cout << "dp-plant-node: stopped (" << (g_stop != 0 ? "signal" : "end") << ") at plant time "
            << plant.time_s() << " s after " << wall_s << " s wall\n";
  print_counters(node);
  for (const dp::faults::FaultEvent& e : node.faults().events()) {
    std::cout << "dp-plant-node: fault " << (e.started ? "start " : "clear ")
              << node.faults().timeline().faults[e.fault].label << " at " << e.time_s << " s\n";
  }
  std::cout << "dp-plant-node: buses\n";
  print_bus("sensor", sensor_bus.stats(), sensor_bus.state());
  print_bus("control", control_bus.stats(), control_bus.state());
  const double k = o.time_scale;
  std::cout << "dp-plant-node: loop cycles " << timer.cycles() << " overruns "
            << timer.overruns().value() << " slips " << timer.slips().value()
            << "\n  lateness (wall us) p50 " << timer.lateness().percentile_us(0.5) / k << " p99 "
            << timer.lateness().percentile_us(0.99) / k << " max " << timer.lateness().max_us() / k
            << "\n  cycle time (wall us) p50 " << timer.cycle_time().percentile_us(0.5) / k
            << " p99 " << timer.cycle_time().percentile_us(0.99) / k << " max "
            << timer.cycle_time().max_us() / k << "\n";
  if (logger) {
    std::cout << "dp-plant-node: logs in " << o.log_dir << " (" << logger->bus_frames_recorded()
              << " bus frames recorded)\n";
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    int exit_status = -1;
    o = parse(argc, argv, exit_status);
    if (exit_status >= 0) {
      return exit_status;
    }
  } catch (const std::exception& e) {
    std::cerr << "dp-plant-node: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    return run(o);
  } catch (const std::invalid_argument& e) {
    std::cerr << "dp-plant-node: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dp-plant-node: " << e.what() << "\n";
    return 1;
  }
}
