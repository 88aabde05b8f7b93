// dp-station: the DP operator station. Listens on the control bus (SocketCAN) or replays a
// recorded bus log, and serves the live DP display to a browser (sim_host/station/README.md).
//
//   dp-station --vessel DIR --if IFACE [--sensor-if IFACE] [--key-dir DIR] [--users FILE]
//              [--listen ADDR] [--port N] [--trail-min M]
//   dp-station --vessel DIR --replay LOG [--replay-if NAME] [--replay-sensor-if NAME] [--speed K]
//              [--listen ADDR] ...
//   dp-station passwd --users FILE NAME        (the password on stdin; adds or replaces NAME)
//
// Live: the station is the operator panel (its heartbeat, node 0x20) when it holds the operator
// key (--key-dir, issue 16); without one it is a viewer and sends nothing. Operators log in
// with the users file (nobody can without one). --sensor-if: the sensor bus, read (never written)
// for the anemometer's wind, which the control bus does not carry. Replay: the log's control bus
// (the interface carrying DpStatus, or --replay-if) at 1x to 50x; a replay never commands. Exit
// status: 0 after SIGINT/SIGTERM, 1 a run-time failure (bus, address in use), 2 a bad argument or
// file (named with the reason); --help prints the help and exits 0.
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "firmware/security/key_file.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "hal/time/realtime_clock.hpp"
#include "sim_host/station/bus_log.hpp"
#include "sim_host/station/replay_bus.hpp"
#include "sim_host/station/station.hpp"
#include "sim_host/station/station_server.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int /*sig*/) {
  g_stop = 1;
}

const char* const kUsage =
    "usage: dp-station --vessel DIR (--if IFACE [--sensor-if IFACE] | --replay LOG) [--key-dir "
    "DIR]\n"
    "                  [--users FILE] [--listen ADDR] [--port N] [--replay-if NAME]\n"
    "                  [--replay-sensor-if NAME] [--speed K] [--trail-min M]\n"
    "       dp-station passwd --users FILE NAME   (password on stdin)\n";

struct Options {
  std::string vessel_dir;
  std::string iface;
  std::string replay;
  std::string replay_if;
  std::string sensor_if;
  std::string replay_sensor_if;
  double speed{1.0};
  std::string key_dir;
  std::string users;
  std::string listen{"127.0.0.1"};
  long port{8080};
  double trail_min{10.0};
  std::string passwd_user;
  std::string passwd_file;
};

std::string read_password() {
  const bool tty = ::isatty(STDIN_FILENO) != 0;
  termios old{};
  if (tty) {
    std::cerr << "password: " << std::flush;
    (void)::tcgetattr(STDIN_FILENO, &old);
    termios quiet = old;
    quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
    (void)::tcsetattr(STDIN_FILENO, TCSANOW, &quiet);
  }
  std::string pw;
  std::getline(std::cin, pw);
  if (tty) {
    (void)::tcsetattr(STDIN_FILENO, TCSANOW, &old);
    std::cerr << "\n";
  }
  if (!pw.empty() && pw.back() == '\r') {
    pw.pop_back();
  }
  return pw;
}

int run(const Options& o) {
  using namespace dp;
  station::VesselView vessel;
  try {
    vessel = station::load_vessel_view(o.vessel_dir);
  } catch (const std::exception& e) {
    std::cerr << "dp-station: --vessel: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<station::UserFile> users;
  if (!o.users.empty()) {
    try {
      users = std::make_unique<station::UserFile>(station::UserFile::load(o.users));
    } catch (const std::exception& e) {
      std::cerr << "dp-station: --users: " << e.what() << "\n";
      return 2;
    }
  }
  station::StationConfig scfg;
  scfg.trail_ns = static_cast<TimeNs>(o.trail_min * 60.0 * 1e9);

  static hal::MonotonicClock mono{};
  static const hal::RealtimeClock wall{};
  op::OperatorPanelConfig pcfg;
  pcfg.send_heartbeat = false;
  pcfg.freshness_clock = &wall;
  const bool replay = !o.replay.empty();
  std::unique_ptr<hal::CanBus> bus;
  station::ReplayBus* replay_bus = nullptr;  // bus, when it is a replay
  std::unique_ptr<hal::CanBus> sensor;
  station::ReplayBus* replay_sensor = nullptr;
  std::string sensor_name;
  station::ReplayControl rc;
  std::string bus_name;
  if (replay) {
    try {
      station::BusLogCounts counts;
      const auto log = station::read_bus_log(o.replay, counts);
      auto frames = station::control_bus_frames(log, o.replay_if, bus_name);
      auto rb = std::make_unique<station::ReplayBus>(std::move(frames));
      rc.enabled = true;
      rc.file = o.replay;
      rc.speed = o.speed;
      rc.start_ns = rb->first_ns();
      rc.end_ns = rb->last_ns();
      rc.now_ns = rc.start_ns;
      std::cerr << "dp-station: replay of " << o.replay << ": " << rb->size() << " frames of "
                << bus_name << " (" << counts.lines << " lines, " << counts.remote_or_fd
                << " remote/FD skipped, " << counts.out_of_order << " out of order), "
                << static_cast<double>(rc.end_ns - rc.start_ns) / 1e9 << " s\n";
      replay_bus = rb.get();
      bus = std::move(rb);
      auto sframes = station::sensor_bus_frames(log, o.replay_sensor_if, bus_name, sensor_name);
      if (!sframes.empty()) {
        auto sb = std::make_unique<station::ReplayBus>(std::move(sframes));
        replay_sensor = sb.get();
        std::cerr << "dp-station: sensor bus " << sensor_name << ": " << sb->size()
                  << " frames (wind)\n";
        sensor = std::move(sb);
      } else if (!o.replay_sensor_if.empty()) {
        std::cerr << "dp-station: --replay-sensor-if: no frame on '" << o.replay_sensor_if
                  << "' in the log\n";
        return 2;
      }
    } catch (const std::exception& e) {
      std::cerr << "dp-station: --replay: " << e.what() << "\n";
      return 2;
    }
  } else {
    if (!o.key_dir.empty()) {
      std::array<char, 512> path{};
      security::KeyFileError why{};
      if (security::load_key_in(o.key_dir.c_str(), security::kOperatorKeyName, pcfg.operator_key,
                                why, path.data(), path.size()) != Status::kOk) {
        std::cerr << "dp-station: --key-dir: operator key " << path.data() << " "
                  << security::to_string(why) << "\n";
        return 2;
      }
      // Holding the key, the station is the operator panel: dpfw supervises its heartbeat.
      pcfg.send_heartbeat = true;
    }
    hal::SocketCanConfig cc{};
    if (cc.set_interface(o.iface.c_str()) != Status::kOk) {
      std::cerr << "dp-station: --if: bad interface name '" << o.iface << "'\n";
      return 2;
    }
    auto sb = std::make_unique<hal::SocketCanBus>();
    if (sb->open(cc, mono) != Status::kOk) {
      std::cerr << "dp-station: cannot open " << o.iface << ": " << std::strerror(sb->last_errno())
                << "\n";
      return 1;
    }
    bus_name = o.iface;
    bus = std::move(sb);
    if (!o.sensor_if.empty()) {
      hal::SocketCanConfig sc{};
      if (sc.set_interface(o.sensor_if.c_str()) != Status::kOk) {
        std::cerr << "dp-station: --sensor-if: bad interface name '" << o.sensor_if << "'\n";
        return 2;
      }
      auto s2 = std::make_unique<hal::SocketCanBus>();
      if (s2->open(sc, mono) != Status::kOk) {
        std::cerr << "dp-station: cannot open " << o.sensor_if << ": "
                  << std::strerror(s2->last_errno()) << "\n";
        return 1;
      }
      sensor_name = o.sensor_if;
      sensor = std::move(s2);
    }
  }
  station::Station st(*bus, pcfg, vessel, scfg, bus_name, replay, sensor.get());
  if (st.init() != Status::kOk) {
    std::cerr << "dp-station: the operator panel refused its configuration\n";
    return 2;
  }
  std::mutex lock;
  TimeNs bus_now = replay ? rc.start_ns : mono.now_ns();
  station::ServerConfig http;
  http.address = o.listen;
  http.port = static_cast<int>(o.port);
  station::StationServer server(
      st, lock, [&bus_now] { return bus_now; }, users.get(), replay ? &rc : nullptr, http);
  std::string why;
  if (!server.bind(why)) {
    std::cerr << "dp-station: " << why << "\n";
    return 1;
  }
  std::cout << "dp-station: " << vessel.name << " on " << (replay ? "replay of " : "") << bus_name
            << ", " << (st.can_command() ? "operator panel" : "viewer") << ", "
            << (users ? std::to_string(users->size()) + " operator(s)" : "no users file") << ", "
            << (sensor ? "wind from " + sensor_name : std::string("no sensor bus")) << "; http://"
            << o.listen << ":" << server.port() << "/" << std::endl;
  std::thread http_thread([&server] { server.serve(); });

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  (void)sigemptyset(&sa.sa_mask);
  (void)sigaction(SIGINT, &sa, nullptr);
  (void)sigaction(SIGTERM, &sa, nullptr);

  // The panel's cycle: 100 ms, as dpctl's. A replay steps the log in 100 ms of its own time, as
  // many steps per cycle as the speed asks, so the panel sees the frames as they came.
  constexpr TimeNs kPeriod = 100 * kNsPerMs;
  // The replay bus, kept typed from its creation (no downcast).
  station::ReplayBus* rb = replay_bus;
  TimeNs next = mono.now_ns();
  double owed_ns = 0.0;
  int rc_exit = 0;
  while (g_stop == 0) {
    next += kPeriod;
    (void)mono.sleep_until(next);
    const std::lock_guard<std::mutex> g(lock);
    if (!replay) {
      bus_now = mono.now_ns();
      if (st.run_cycle(bus_now) != Status::kOk) {
        rc_exit = 1;
      }
    } else {
      if (rc.seek_ns >= 0) {
        // Seeking: from the start (backwards) or on from here, through every frame, so the
        // trail and the alerts are what they were at that time.
        if (rc.seek_ns < rc.now_ns) {
          rb->rewind();
          if (replay_sensor != nullptr) {
            replay_sensor->rewind();
          }
          (void)st.reset();
          rc.now_ns = rc.start_ns;
        }
        while (rc.now_ns < rc.seek_ns) {
          rc.now_ns = std::min(rc.now_ns + kPeriod, rc.seek_ns);
          rb->advance_to(rc.now_ns);
          if (replay_sensor != nullptr) {
            replay_sensor->advance_to(rc.now_ns);
          }
          (void)st.run_cycle(rc.now_ns);
        }
        rc.seek_ns = -1;
        owed_ns = 0.0;
      } else if (!rc.paused && rc.now_ns < rc.end_ns) {
        owed_ns += rc.speed * static_cast<double>(kPeriod);
        while (owed_ns >= static_cast<double>(kPeriod) && rc.now_ns < rc.end_ns) {
          owed_ns -= static_cast<double>(kPeriod);
          rc.now_ns += kPeriod;
          rb->advance_to(rc.now_ns);
          if (replay_sensor != nullptr) {
            replay_sensor->advance_to(rc.now_ns);
          }
          (void)st.run_cycle(rc.now_ns);
        }
      }
      bus_now = rc.now_ns;
    }
    server.cycle_done();
  }
  server.stop();
  http_thread.join();
  const station::StationCounters& c = st.counters();
  std::cout << "dp-station: stopped after " << c.cycles << " cycles; commands "
            << c.commands_submitted << " submitted, " << c.commands_confirmed << " confirmed, "
            << c.commands_refused_by_dpfw << " refused by dpfw, " << c.commands_refused_by_station
            << " refused by the station, " << c.commands_no_echo << " not confirmed; http "
            << server.counters().requests.load() << " requests, "
            << server.counters().rate_limited.load() << " rate-limited" << std::endl;
  return rc_exit;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"dp-station: the DP operator station on the control bus", "dp-station"};
  app.add_option("--vessel", o.vessel_dir, "vessel package (outline, thrusters)");
  app.add_option("--if", o.iface, "control bus interface (live)");
  app.add_option("--replay", o.replay, "bus log to replay (candump -l format)");
  app.add_option("--replay-if", o.replay_if,
                 "the log's control bus interface (default: "
                 "the one carrying DpStatus)");
  app.add_option("--sensor-if", o.sensor_if, "sensor bus interface (live; read for the wind)");
  app.add_option("--replay-sensor-if", o.replay_sensor_if,
                 "the log's sensor bus interface (default: the one with NMEA 2000 frames)");
  app.add_option("--speed", o.speed, "replay speed, 1 to 50 (default 1)")
      ->check(dp::cli::number([](double v) { return v >= 1.0 && v <= 50.0; }, "[1, 50]"));
  app.add_option("--key-dir", o.key_dir, "directory of operator.key (live; without: a viewer)");
  app.add_option("--users", o.users, "users file (dp-station passwd)");
  app.add_option("--listen", o.listen, "address to serve on (default 127.0.0.1)");
  app.add_option("--port", o.port, "TCP port (default 8080; 0: any free port)")
      ->check(dp::cli::integer_in(0, 65535));
  app.add_option("--trail-min", o.trail_min, "footprint trail kept [min] (default 10)")
      ->check(dp::cli::number([](double v) { return v > 0.0 && v <= 240.0; }, "(0, 240]"));
  CLI::App* passwd = app.add_subcommand("passwd", "add an operator or change a password");
  passwd->add_option("--users", o.passwd_file, "users file")->required();
  passwd->add_option("NAME", o.passwd_user, "operator name")->required();
  app.footer(kUsage);
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) {
    return rc;
  }
  if (passwd->parsed()) {
    const std::string pw = read_password();
    try {
      dp::station::UserFile::set_password(o.passwd_file, o.passwd_user, pw);
    } catch (const std::exception& e) {
      std::cerr << "dp-station: passwd: " << e.what() << "\n";
      return 2;
    }
    std::cout << "dp-station: " << o.passwd_user << " set in " << o.passwd_file << "\n";
    return 0;
  }
  if (o.vessel_dir.empty()) {
    std::cerr << "dp-station: --vessel: required (the vessel package dpfw loads)\n" << kUsage;
    return 2;
  }
  if (o.iface.empty() == o.replay.empty()) {
    std::cerr << "dp-station: give one of --if (live) or --replay (a log)\n" << kUsage;
    return 2;
  }
  if (!o.replay.empty() && !o.key_dir.empty()) {
    std::cerr << "dp-station: --key-dir: a replay cannot command\n" << kUsage;
    return 2;
  }
  return run(o);
}
