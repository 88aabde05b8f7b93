// Reading can-utils bus logs (`candump -l`, what the plant node's bus.log and canplayer use):
//   (0000000012.345678) vcan0 09F80180#FFFFFFFF7F000000
// for dp-station's replay. A log from a ship, the HIL VM or the SIL is read the same way.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hal/base/time.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::station {

struct LoggedFrame {
  TimeNs time_ns{0};  ///< the log's timestamp (its own clock: wall or plant)
  std::string interface_name;
  hal::CanFrame frame{};
};

/// What the reader did with the log's lines (nothing dropped without a count).
struct BusLogCounts {
  std::size_t lines{0U};
  std::size_t frames{0U};        ///< classic data frames taken
  std::size_t blank{0U};         ///< empty lines and lines starting with '#'
  std::size_t remote_or_fd{0U};  ///< remote (`#R`) and CAN FD (`##`) frames: not on this bus
  std::size_t out_of_order{0U};  ///< frames older than the one before (sorted back by time)
};

/// The frames of a log, in time order. Throws std::runtime_error naming FILE:LINE and the reason
/// for a line that is not a log line (bad time, identifier, length or hex). O(lines log lines).
[[nodiscard]] std::vector<LoggedFrame> read_bus_log(const std::string& path, BusLogCounts& counts);

/// One line as above; false with `why` set if it is not a classic data frame line. O(length).
[[nodiscard]] bool parse_bus_log_line(const std::string& line, LoggedFrame& out, std::string& why);

}  // namespace dp::station
