// Logs of the plant node: CSV files of truth, sensor outputs, received commands and thruster
// states, and an optional recording of both buses in can-utils log format.
//
// Every CSV starts with a header whose column names carry their units. Two time columns:
// `time_s` is plant time (0 at the node's first advance_to), `clock_s` the HAL clock time of the
// node (the timeline of the bus log). Rows are formatted into memory and written by a
// background thread in large blocks, so the control loop does not wait for the disk.
//
// Bus log lines are what `candump -l` writes and canplayer / python-can read:
//   (0000000012.345678) vcan0 09F80180#FFFFFFFF7F000000
// (11-bit identifiers as 3 hex digits, 29-bit as 8, data in upper-case hex).
#pragma once

#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "hal/can/can_frame.hpp"
#include "sim_host/can_node/plant_node.hpp"

namespace dp::sim {

/// One can-utils log line (with the trailing newline) for a frame at time_ns.
[[nodiscard]] std::string candump_line(TimeNs time_ns, std::string_view interface_name,
                                       const hal::CanFrame& frame);

/// A file written in blocks by a background thread. Throws std::runtime_error if the file
/// cannot be created.
class BufferedFile {
 public:
  explicit BufferedFile(const std::string& path,
                        std::size_t block_bytes = std::size_t{256U} * 1024U);
  ~BufferedFile();
  BufferedFile(const BufferedFile&) = delete;
  BufferedFile& operator=(const BufferedFile&) = delete;
  BufferedFile(BufferedFile&&) = delete;  // its writer thread holds `this`
  BufferedFile& operator=(BufferedFile&&) = delete;

  void write(std::string_view text);
  /// Hands everything buffered to the writer and waits until it is on disk.
  void flush();
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] bool failed() const noexcept { return failed_; }

 private:
  void run();

  std::string path_;
  std::FILE* file_{nullptr};
  std::size_t block_bytes_;
  std::string active_;
  std::string pending_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable done_cv_;
  bool stop_{false};
  bool writing_{false};
  bool failed_{false};
  std::thread writer_;
};

struct LogOptions {
  std::string dir;                         ///< created if missing
  bool csv{true};                          ///< truth, sensors, commands, thrusters
  bool record_bus{false};                  ///< bus.log in can-utils format
  std::string sensor_interface{"sensor"};  ///< interface names in the bus log
  std::string control_interface{"control"};
};

/// Files: truth.csv, sensors.csv, commands.csv, thrusters.csv, bus.log (with record_bus).
class PlantNodeLogger {
 public:
  /// Creates the files and writes the headers; installs the node's frame observer when
  /// recording the buses. Throws std::runtime_error naming the file on failure.
  PlantNodeLogger(PlantNode& node, const LogOptions& options);
  ~PlantNodeLogger();
  PlantNodeLogger(const PlantNodeLogger&) = delete;
  PlantNodeLogger& operator=(const PlantNodeLogger&) = delete;
  PlantNodeLogger(PlantNodeLogger&&) = delete;  // the node's frame observer holds `this`
  PlantNodeLogger& operator=(PlantNodeLogger&&) = delete;

  /// Call after each node.advance_to(now_ns): one truth and one thruster row, a row per
  /// sensor frame and per received command of that step.
  void log_step(TimeNs now_ns);
  void flush();
  [[nodiscard]] std::size_t bus_frames_recorded() const noexcept { return bus_frames_; }

 private:
  PlantNode& node_;
  LogOptions options_;
  std::unique_ptr<BufferedFile> truth_;
  std::unique_ptr<BufferedFile> sensors_;
  std::unique_ptr<BufferedFile> commands_;
  std::unique_ptr<BufferedFile> thrusters_;
  std::unique_ptr<BufferedFile> bus_;
  std::string row_;
  std::size_t bus_frames_{0};
};

}  // namespace dp::sim
