// dp-rogue: a node that is not the operator panel, not dpfw and not a sensor, on the real buses
// (issue 16's attacker). It knows the protocol (the public DBC, CRC and counters) but no key.
//
//   dp-rogue --control-if IF --sensor-if IF ATTACK SECONDS
//
// ATTACK (each for SECONDS, then a summary line "rogue: ATTACK ..." with what it sent):
//   forge-operator  OperatorCommand at 10 Hz with the counter after the last real one (valid
//                   E2E): DP at a setpoint 70 m north and 87 deg round of the ship's estimate;
//   takeover        after every real OperatorCommand, the same frame with counter c+1 and the
//                   forged setpoint: the c+1 take-over;
//   thrusters       after every real ThrusterCommand k, counter c+1 with full thrust;
// Each forged data frame is followed by an authenticator with a fresh Freshness (the wall
// clock) and a random MAC: what a forger without the key can best send.
//   replay          sends every authentic OperatorCommand and ThrusterCommand pair it sees
//                   again 0.5 s later (inside the freshness window: replayed);
//   replay-late     the same 3 s later (outside the window: stale);
//   spoof-gnss      after each real fix of GNSS 1 (address 10), a fix 50 m north of it from the
//                   same address, and one from an address no receiver has (99).
// Exit 0 after the attack, 2 on a usage error, 1 if a bus cannot be opened.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "hal/time/realtime_clock.hpp"

namespace {

using dp::Status;
using dp::TimeNs;
namespace proto = dp::protocol;

dp::hal::MonotonicClock g_clock;
dp::hal::RealtimeClock g_wall;
std::mt19937 g_rng{12345U};

struct Counts {
  unsigned op_data{0};   ///< on OperatorCommand (0x100)
  unsigned op_auth{0};   ///< on its authenticator (0x500)
  unsigned thr_data{0};  ///< on ThrusterCommand k (0x110 + k)
  unsigned thr_auth{0};  ///< on their authenticators (0x510 + k)
  unsigned sensor{0};    ///< PositionRapidUpdate on the sensor bus
  void add(const dp::hal::CanFrame& f) {
    const bool auth = (f.id & proto::kIdAuthOffset) != 0U;
    const bool op = (f.id & ~proto::kIdAuthOffset) == proto::kIdOperatorCommand;
    (op ? (auth ? op_auth : op_data) : (auth ? thr_auth : thr_data)) += 1U;
  }
};

void put(const char* msg, const char* sig, double v, proto::Payload& p) {
  const proto::MessageSpec* m = proto::find_message(msg);
  (void)proto::encode(*m->signal(sig), v, p);
}

double get(const char* msg, const char* sig, const proto::Payload& p) {
  return proto::decode(*proto::find_message(msg)->signal(sig), p).value;
}

// Counter c+1 and a valid CRC: what the E2E layer accepts.
void reprotect(dp::hal::CanFrame& f, std::uint8_t counter) {
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | (counter & 0x0FU));
  f.data[0] = proto::e2e_crc8(static_cast<std::uint16_t>(f.id), f.data, f.dlc);
}

// The best a forger without the key can do: a fresh Freshness (the wall clock, ms, as the
// real senders put it), so that only the MAC stands in the way, and a random MAC.
dp::hal::CanFrame random_auth(std::uint32_t data_id) {
  dp::hal::CanFrame a{};
  a.id = data_id + proto::kIdAuthOffset;
  a.dlc = 8U;
  const auto fresh = static_cast<std::uint32_t>(g_wall.now_ns() / dp::kNsPerMs);
  for (std::size_t i = 0; i < 4U; ++i) a.data[i] = static_cast<std::uint8_t>(fresh >> (8U * i));
  for (std::size_t i = 4U; i < 8U; ++i) a.data[i] = static_cast<std::uint8_t>(g_rng());
  return a;
}

bool send(dp::hal::CanBus& bus, const dp::hal::CanFrame& f) {
  const TimeNs now = g_clock.now_ns();
  const bool ok = bus.send(f, now + 100 * dp::kNsPerMs) == Status::kOk;
  (void)bus.flush(now);
  return ok;
}

struct Rogue {
  dp::hal::SocketCanBus control;
  dp::hal::SocketCanBus sensor;
  // What the rogue learns by listening.
  double north_m{0.0};
  double east_m{0.0};
  double heading_rad{0.0};
  bool have_estimate{false};
  std::uint8_t op_counter{0U};
  Counts sent{};

  // One received control frame, or false.
  bool poll(dp::hal::CanRxFrame& rx) {
    if (control.receive(rx) != Status::kOk) return false;
    if (rx.frame.id == proto::kIdDpEstimatePosition) {
      north_m = get("DpEstimatePosition", "EstNorth", rx.frame.data);
      east_m = get("DpEstimatePosition", "EstEast", rx.frame.data);
      have_estimate = true;
    } else if (rx.frame.id == proto::kIdDpEstimateMotion) {
      heading_rad = get("DpEstimateMotion", "EstHeading", rx.frame.data);
    } else if (rx.frame.id == proto::kIdOperatorCommand) {
      op_counter = static_cast<std::uint8_t>(rx.frame.data[1] & 0x0FU);
    }
    return true;
  }

  dp::hal::CanFrame forged_command(const dp::hal::CanFrame* real) {
    dp::hal::CanFrame f{};
    if (real != nullptr) {
      f = *real;
    } else {
      f.id = proto::kIdOperatorCommand;
      f.dlc = 8U;
    }
    put("OperatorCommand", "ModeRequest", 1.0, f.data);  // DP
    put("OperatorCommand", "SetpointNorth", north_m + 70.0, f.data);
    put("OperatorCommand", "SetpointEast", east_m, f.data);
    double h = std::fmod(heading_rad + 87.0 * M_PI / 180.0, 2.0 * M_PI);
    if (h < 0.0) h += 2.0 * M_PI;
    put("OperatorCommand", "SetpointHeading", h, f.data);
    op_counter = static_cast<std::uint8_t>((op_counter + 1U) & 0x0FU);
    reprotect(f, op_counter);
    return f;
  }

  void send_counted(const dp::hal::CanFrame& f) {
    if (send(control, f)) sent.add(f);
  }
  void pair(const dp::hal::CanFrame& data) {
    send_counted(data);
    send_counted(random_auth(data.id));
  }
};

int run(Rogue& r, const std::string& attack, double seconds) {
  const TimeNs start = g_clock.now_ns();
  const TimeNs end = start + static_cast<TimeNs>(seconds * 1e9);
  dp::hal::CanRxFrame rx{};
  if (attack == "forge-operator") {
    TimeNs next = start;
    while (g_clock.now_ns() < end) {
      while (r.poll(rx)) {
      }
      if (g_clock.now_ns() >= next && r.have_estimate) {
        r.pair(r.forged_command(nullptr));
        next += 100 * dp::kNsPerMs;
      }
      (void)g_clock.sleep_until(g_clock.now_ns() + dp::kNsPerMs);
    }
  } else if (attack == "takeover" || attack == "thrusters") {
    const bool thrusters = attack == "thrusters";
    while (g_clock.now_ns() < end) {
      while (r.poll(rx)) {
        const std::uint32_t id = rx.frame.id;
        if (!thrusters && id == proto::kIdOperatorCommand) {
          r.pair(r.forged_command(&rx.frame));
        } else if (thrusters && id >= proto::kIdThrusterCommandBase &&
                   id < proto::kIdThrusterCommandBase + dp::kMaxThrusters) {
          dp::hal::CanFrame f = rx.frame;
          put("ThrusterCommand0", "Enable", 1.0, f.data);
          put("ThrusterCommand0", "DemandRatio", 1.0, f.data);
          reprotect(f, static_cast<std::uint8_t>((f.data[1] & 0x0FU) + 1U));
          r.pair(f);
        }
      }
      (void)g_clock.sleep_until(g_clock.now_ns() + 200 * dp::kNsPerUs);
    }
  } else if (attack == "replay" || attack == "replay-late") {
    // A delay line: every authentic pair seen is sent again DELAY later (0.5 s: inside the
    // freshness window, so only the receiver's memory of the last freshness stops it; 3 s:
    // outside it).
    const TimeNs delay = attack == "replay" ? 500 * dp::kNsPerMs : 3 * dp::kNsPerS;
    struct Rec {
      TimeNs t;
      dp::hal::CanFrame f;
    };
    std::vector<Rec> rec;
    std::size_t next = 0U;
    while (next < rec.size() || g_clock.now_ns() < end) {
      while (r.poll(rx)) {
        const std::uint32_t base = rx.frame.id & ~proto::kIdAuthOffset;
        if (g_clock.now_ns() < end &&
            (base == proto::kIdOperatorCommand ||
             (base >= proto::kIdThrusterCommandBase &&
              base < proto::kIdThrusterCommandBase + dp::kMaxThrusters))) {
          rec.push_back({rx.timestamp_ns, rx.frame});
        }
      }
      while (next < rec.size() && rec[next].t + delay <= g_clock.now_ns()) {
        r.send_counted(rec[next].f);
        ++next;
      }
      (void)g_clock.sleep_until(g_clock.now_ns() + 200 * dp::kNsPerUs);
    }
  } else if (attack == "spoof-gnss") {
    // GNSS 1's own fixes (source 10), moved 50 m north, sent right after each real one from
    // the same address, and from an address no receiver has (99).
    double lat = 0.0;
    double lon = 0.0;
    bool have_fix = false;
    while (g_clock.now_ns() < end) {
      while (r.poll(rx)) {
      }
      dp::hal::CanRxFrame s{};
      bool real_fix = false;
      while (r.sensor.receive(s) == Status::kOk) {
        const proto::Nmea2000Id nid = proto::parse_nmea2000_id(s.frame.id);
        if (s.frame.extended && nid.pgn == proto::kPgnPositionRapid && nid.source == 10U) {
          lat = get("PositionRapidUpdate", "Latitude", s.frame.data);
          lon = get("PositionRapidUpdate", "Longitude", s.frame.data);
          have_fix = real_fix = true;
        }
      }
      if (have_fix && real_fix) {
        for (const std::uint8_t src : {std::uint8_t{10}, std::uint8_t{99}}) {
          proto::Payload p{};
          put("PositionRapidUpdate", "Latitude", lat + 50.0 / 111'120.0, p);
          put("PositionRapidUpdate", "Longitude", lon, p);
          dp::hal::CanFrame f{};
          f.id = proto::make_nmea2000_id(2U, proto::kPgnPositionRapid, src);
          f.extended = true;
          f.dlc = 8U;
          f.data = p;
          r.sent.sensor += send(r.sensor, f) ? 1U : 0U;
        }
      }
      (void)g_clock.sleep_until(g_clock.now_ns() + 200 * dp::kNsPerUs);
    }
  } else {
    std::fprintf(stderr, "dp-rogue: unknown attack '%s'\n", attack.c_str());
    return 2;
  }
  std::printf(
      "rogue: %s op_data %u op_auth %u thr_data %u thr_auth %u sensor %u start_s %.3f end_s "
      "%.3f\n",
      attack.c_str(), r.sent.op_data, r.sent.op_auth, r.sent.thr_data, r.sent.thr_auth,
      r.sent.sensor, static_cast<double>(start) * 1e-9, static_cast<double>(g_clock.now_ns()) * 1e-9);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string cif = "vcan1";
  std::string sif = "vcan0";
  std::vector<std::string> rest;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--control-if" && i + 1 < argc) {
      cif = argv[++i];
    } else if (a == "--sensor-if" && i + 1 < argc) {
      sif = argv[++i];
    } else {
      rest.push_back(a);
    }
  }
  if (rest.size() != 2U) {
    std::fprintf(stderr, "usage: dp-rogue [--control-if IF] [--sensor-if IF] ATTACK SECONDS\n");
    return 2;
  }
  const double seconds = std::atof(rest[1].c_str());
  Rogue r;
  dp::hal::SocketCanConfig cc{};
  dp::hal::SocketCanConfig sc{};
  if (cc.set_interface(cif.c_str()) != Status::kOk || sc.set_interface(sif.c_str()) != Status::kOk ||
      r.control.open(cc, g_clock) != Status::kOk || r.sensor.open(sc, g_clock) != Status::kOk) {
    std::fprintf(stderr, "dp-rogue: cannot open %s / %s\n", cif.c_str(), sif.c_str());
    return 1;
  }
  return run(r, rest[0], seconds);
}
