#include "sim_host/station/replay_bus.hpp"

#include <stdexcept>

#include "firmware/protocol/message_spec.hpp"

namespace dp::station {

std::vector<hal::CanRxFrame> control_bus_frames(const std::vector<LoggedFrame>& log,
                                                const std::string& interface_name,
                                                std::string& chosen) {
  chosen = interface_name;
  if (chosen.empty()) {
    for (const LoggedFrame& f : log) {
      if (!f.frame.extended && f.frame.id == protocol::kIdDpStatus) {
        chosen = f.interface_name;
        break;
      }
    }
    if (chosen.empty()) {
      throw std::runtime_error("the log holds no DpStatus frame (0x180): no control bus in it");
    }
  }
  std::vector<hal::CanRxFrame> out;
  for (const LoggedFrame& f : log) {
    if (f.interface_name == chosen) {
      out.push_back(hal::CanRxFrame{f.frame, f.time_ns});
    }
  }
  if (out.empty()) {
    throw std::runtime_error("the log has no frame on interface '" + chosen + "'");
  }
  return out;
}

std::vector<hal::CanRxFrame> sensor_bus_frames(const std::vector<LoggedFrame>& log,
                                               const std::string& interface_name,
                                               const std::string& control, std::string& chosen) {
  chosen = interface_name;
  if (chosen.empty()) {
    for (const LoggedFrame& f : log) {
      if (f.frame.extended && f.interface_name != control) {
        chosen = f.interface_name;
        break;
      }
    }
  }
  std::vector<hal::CanRxFrame> out;
  for (const LoggedFrame& f : log) {
    if (!chosen.empty() && f.interface_name == chosen) {
      out.push_back(hal::CanRxFrame{f.frame, f.time_ns});
    }
  }
  return out;
}

}  // namespace dp::station
