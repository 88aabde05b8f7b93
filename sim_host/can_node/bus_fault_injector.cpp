#include "sim_host/can_node/bus_fault_injector.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <utility>

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawnp

namespace dp::sim {
namespace {

using faults::Fault;
using faults::FaultKind;
using faults::uses_qdisc;

std::string joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    s += (s.empty() ? "" : " ") + a;
  }
  return s;
}

// Starts argv[0] (looked up on PATH); -1 if it cannot be started.
pid_t spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1U);
  for (const std::string& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  }
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) {
    return -1;
  }
  return pid;
}

// Runs argv to its end: "" or why it failed.
std::string run(const std::vector<std::string>& argv) {
  const pid_t pid = spawn(argv);
  if (pid < 0) {
    return "cannot start \"" + joined(argv) + "\" (" + argv[0] + " not on PATH?)";
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return "\"" + joined(argv) + "\" failed (exit " +
           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "; root needed)";
  }
  return "";
}

std::string number(double v) {
  std::array<char, 32> b{};
  std::snprintf(b.data(), b.size(), "%g", v);
  return b.data();
}

std::string hex_id(const faults::BusFaultParams& p) {
  std::array<char, 16> b{};
  std::snprintf(b.data(), b.size(), p.extended ? "%08X" : "%03X", p.id);
  return b.data();
}

std::vector<std::string> netem_args(const Fault& f, const std::string& dev) {
  std::vector<std::string> a{"tc", "qdisc", "replace", "dev", dev, "root", "netem"};
  switch (f.kind) {
    case FaultKind::kFrameLoss:
      a.insert(a.end(), {"loss", number(f.bus.percent) + "%"});
      break;
    case FaultKind::kFrameDelay:
      a.insert(a.end(), {"delay", number(f.bus.delay_ms) + "ms"});
      if (f.bus.jitter_ms > 0.0) {
        a.push_back(number(f.bus.jitter_ms) + "ms");
      }
      break;
    case FaultKind::kFrameCorrupt:
      a.insert(a.end(), {"corrupt", number(f.bus.percent) + "%"});
      break;
    default:
      break;
  }
  return a;
}

// A bus_off's error frames as its driver would report them to the DP controller's sockets
// (linux/can/error.h; cansend writes an error frame for an 8-digit identifier with
// CAN_ERR_FLAG): CAN_ERR_CRTL with CAN_ERR_CRTL_TX_PASSIVE and the transmit error counter 128
// in data[6]; CAN_ERR_BUSOFF; CAN_ERR_RESTARTED.
constexpr const char* kErrorPassiveFrame = "20000004#0020000000008000";
constexpr const char* kBusOffFrame = "20000040#0000000000000000";
constexpr const char* kRestartedFrame = "20000100#0000000000000000";

}  // namespace

BusFaultInjector::BusFaultInjector(const faults::FaultTimeline& timeline,
                                   std::string sensor_interface, std::string control_interface)
    : timeline_(timeline),
      sensor_if_(std::move(sensor_interface)),
      control_if_(std::move(control_interface)) {
  for (std::size_t i = 0; i < timeline_.faults.size(); ++i) {
    if (faults::is_bus_fault(timeline_.faults[i].kind)) {
      faults_.push_back(Active{i});
    }
  }
  for (const Active& a : faults_) {
    const Fault& f = timeline_.faults[a.index];
    if (f.kind == FaultKind::kBusOff && f.bus.instance != 0U) {
      throw std::invalid_argument(f.label +
                                  ": instance B: the error frames go on the bus's interface, "
                                  "which is dpfw A's (a pair's B has its own: not this node's)");
    }
  }
  if (const std::string clash = faults::bus_faults_clash(timeline_, kDrainMargin_s);
      !clash.empty()) {
    throw std::invalid_argument(clash);
  }
}

BusFaultInjector::~BusFaultInjector() {
  for (Active& a : faults_) {
    if (a.started && !a.cleared) {
      (void)clear(a, -1.0);  // t < 0: at once, no drain
    }
    if (a.remove_at_s >= 0.0) {
      (void)run(remove_argv(a));
    }
  }
}

const std::string& BusFaultInjector::interface_of(const Fault& f) const {
  return f.unit.kind == faults::UnitKind::kSensorBus ? sensor_if_ : control_if_;
}

std::string BusFaultInjector::start(Active& a, double t_s) {
  const Fault& f = timeline_.faults[a.index];
  const std::string& dev = interface_of(f);
  std::vector<std::string> argv;
  if (uses_qdisc(f.kind)) {
    argv = netem_args(f, dev);
  } else if (f.kind == FaultKind::kInterfaceDown) {
    argv = {"ip", "link", "set", dev, "down"};
  } else if (f.kind == FaultKind::kBusOff) {
    argv = {"cansend", dev, kErrorPassiveFrame};
  } else {  // babbler: random data, as fast as the gap allows, ENOBUFS ignored (a babbler)
    argv = {"cangen", dev, "-I", hex_id(f.bus), "-L", "8", "-g", number(1000.0 / f.bus.rate_hz),
            "-i"};
    if (f.bus.extended) {
      argv.emplace_back("-e");
    }
    a.babbler = spawn(argv);
    a.started = true;
    events_.push_back({t_s, a.index, true, joined(argv)});
    return a.babbler < 0 ? "cannot start \"" + joined(argv) + "\" (can-utils)" : "";
  }
  a.started = true;
  events_.push_back({t_s, a.index, true, joined(argv)});
  return run(argv);
}

std::string BusFaultInjector::clear(Active& a, double t_s) {
  const Fault& f = timeline_.faults[a.index];
  const std::string& dev = interface_of(f);
  a.cleared = true;
  if (f.kind == FaultKind::kBabbler) {
    if (a.babbler > 0) {
      kill(a.babbler, SIGTERM);
      int status = 0;
      (void)waitpid(a.babbler, &status, 0);
      a.babbler = -1;
    }
    events_.push_back({t_s, a.index, false, "kill cangen"});
    return "";
  }
  if (f.kind == FaultKind::kFrameDelay && t_s >= 0.0) {
    // Deleting a netem qdisc frees the frames it still holds: the end of a delay would be a
    // loss of up to (delay + jitter) of traffic, which dpfw rightly counts (a CI run raised
    // sensor_bus_frame_loss 0.8 s after a 100 +- 50 ms delay was deleted). So the delay goes
    // to zero first, the queue drains on its own schedule, and the qdisc goes when it is empty.
    const std::vector<std::string> argv{"tc",   "qdisc", "change", "dev", dev,
                                        "root", "netem", "delay",  "0ms"};
    a.remove_at_s = t_s + (faults::bus_fault_held_until_s(f, kDrainMargin_s) - f.end_s());
    events_.push_back({t_s, a.index, false,
                       joined(argv) + "; tc qdisc del dev " + dev + " root at +" +
                           number(a.remove_at_s - t_s) + " s"});
    return run(argv);
  }
  events_.push_back({t_s, a.index, false, joined(remove_argv(a))});
  return run(remove_argv(a));
}

std::string BusFaultInjector::send_bus_off(Active& a, double t_s) {
  const std::vector<std::string> argv{"cansend", interface_of(timeline_.faults[a.index]),
                                      kBusOffFrame};
  a.bus_off_sent = true;
  events_.push_back({t_s, a.index, true, joined(argv)});
  return run(argv);
}

std::vector<std::string> BusFaultInjector::remove_argv(const Active& a) const {
  const Fault& f = timeline_.faults[a.index];
  const std::string& dev = interface_of(f);
  if (f.kind == FaultKind::kBusOff) {
    return {"cansend", dev, kRestartedFrame};
  }
  return uses_qdisc(f.kind) ? std::vector<std::string>{"tc", "qdisc", "del", "dev", dev, "root"}
                            : std::vector<std::string>{"ip", "link", "set", dev, "up"};
}

std::string BusFaultInjector::poll(double t_s) {
  for (Active& a : faults_) {
    const Fault& f = timeline_.faults[a.index];
    if (!a.started && t_s >= f.start_s) {
      if (std::string e = start(a, t_s); !e.empty()) {
        return f.label + ": " + e;
      }
    }
    if (a.started && !a.cleared && !a.bus_off_sent && faults::bus_off_reached(f, t_s)) {
      if (std::string e = send_bus_off(a, t_s); !e.empty()) {
        return f.label + ": " + e;
      }
    }
    if (a.started && !a.cleared && t_s >= f.end_s()) {
      if (std::string e = clear(a, t_s); !e.empty()) {
        return f.label + ": " + e;
      }
    }
    if (a.remove_at_s >= 0.0 && t_s >= a.remove_at_s) {
      a.remove_at_s = -1.0;
      if (std::string e = run(remove_argv(a)); !e.empty()) {
        return f.label + ": " + e;
      }
    }
  }
  return "";
}

}  // namespace dp::sim
