// Host tool for the dpfw HIL tests: writes a canplayer(1) log (candump -L format) of a vessel at
// rest (tests/unit/app/frame_player.hpp) and, with --bad, the frames the test expects dpfw to
// filter in the kernel or reject in the decoder:
//   filtered (never reach dpfw): std 0x555 and 0x110 (a thruster command) on the control bus,
//     extended PGN 59904 (ISO request) on the sensor bus                       -> 3 per second
//   rejected: thruster feedback 0 with a wrong CRC (e2e_rejected), thruster feedback 1 with
//     DLC 4 (wrong_length), position from source 99 (unknown_source), position with latitude
//     "not available" from source 10 (not_available)                             -> 1 each per
//     second
// Usage: dpfw_hil_player OUT --from-s A --to-s B [--sensors] [--control] [--heartbeat] [--bad]
//        [--sensor-if IF] [--control-if IF]
// Options on CLI11 (sim_host/tools/host_cli.hpp): a bad argument is named with the reason, exit
// status 2; --help prints the help, exit 0.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "sim_host/tools/host_cli.hpp"
#include "tests/unit/app/frame_player.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace {

const char* const kUsage =
    "usage: dpfw_hil_player OUT --from-s A --to-s B [--sensors] [--control] [--heartbeat] [--bad]\n"
    "                       [--sensor-if IF] [--control-if IF]\n";

struct Recorder final : dp::hal::CanBus {
  std::vector<dp::hal::CanFrame> frames;
  dp::Status send(const dp::hal::CanFrame& f, dp::TimeNs) noexcept override {
    frames.push_back(f);
    return dp::Status::kOk;
  }
  dp::Status flush(dp::TimeNs) noexcept override { return dp::Status::kOk; }
  dp::Status receive(dp::hal::CanRxFrame&) noexcept override { return dp::Status::kWouldBlock; }
  [[nodiscard]] dp::hal::CanBusState state() const noexcept override {
    return dp::hal::CanBusState::kActive;
  }
  [[nodiscard]] const dp::hal::CanBusStats& stats() const noexcept override { return stats_; }
  dp::hal::CanBusStats stats_{};
};

void write(std::FILE* out, double t, const char* iface, const dp::hal::CanFrame& f) {
  const auto us = static_cast<unsigned long long>(t * 1e6 + 0.5);
  std::fprintf(out, "(%010llu.%06llu) %s ", 1700000000ULL + us / 1000000ULL, us % 1000000ULL,
               iface);
  std::fprintf(out, f.extended ? "%08X#" : "%03X#", f.id);
  for (unsigned i = 0; i < f.dlc; ++i) {
    std::fprintf(out, "%02X", f.data[i]);
  }
  std::fprintf(out, "\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path;
  double from = 0.0;
  double to = 10.0;
  bool sensors = false;
  bool control = false;
  bool heartbeat = false;
  bool bad = false;
  std::string sif = "vcan0";
  std::string cif = "vcan1";
  CLI::App app{"dpfw_hil_player: canplayer(1) log of a vessel at rest for the dpfw HIL tests",
               "dpfw_hil_player"};
  app.add_option("OUT", out_path, "log file to write")->required();
  app.add_option("--from-s", from, "first second written (default 0)")
      ->check(dp::cli::number_at_least(0.0));
  app.add_option("--to-s", to, "end of the log [s] (default 10)")
      ->check(dp::cli::number_at_least(0.0));
  app.add_flag("--sensors", sensors, "sensor-bus frames");
  app.add_flag("--control", control, "thruster feedback on the control bus");
  app.add_flag("--heartbeat", heartbeat, "heartbeats on the control bus");
  app.add_flag("--bad", bad, "frames to be filtered or rejected (needs --control)");
  app.add_option("--sensor-if", sif, "sensor bus interface name in the log (default vcan0)");
  app.add_option("--control-if", cif, "control bus interface name in the log (default vcan1)");
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) {
    return rc;
  }
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::perror(out_path.c_str());
    return 1;
  }
  static dp::app::DpNodeConfig cfg;  // paper defaults: origin, lever arms, addresses
  if (dp::vessel::default_vessel_node_config(cfg) != dp::Status::kOk) {
    return 1;
  }
  const std::size_t count = cfg.allocator.thruster_count;
  dp::test::FramePlayer player;
  player.heartbeat_on = heartbeat;
  player.feedback_on = control;
  using FP = dp::test::FramePlayer;
  const int first = static_cast<int>(from * 10.0 + 0.5);
  const int last = static_cast<int>(to * 10.0 + 0.5);
  for (int c = 0; c < last; ++c) {
    const dp::TimeNs now = static_cast<dp::TimeNs>(c) * 100 * dp::kNsPerMs;
    Recorder s;
    Recorder k;
    (void)player.play_sensors(s, now);  // always advance: counters and noise stay continuous
    (void)player.play_control(k, now, count);
    if (c < first) {
      continue;
    }
    const double t = static_cast<double>(c) * 0.1;
    if (sensors) {
      for (const auto& f : s.frames) write(out, t, sif.c_str(), f);
    }
    if (control || heartbeat) {
      for (const auto& f : k.frames) write(out, t + 0.01, cif.c_str(), f);
    }
    if (bad && c % 10 == 5) {
      dp::hal::CanFrame f{};
      // Filtered by the kernel.
      f.id = 0x555;
      f.dlc = 2;
      write(out, t + 0.02, cif.c_str(), f);
      f.id = 0x110;
      f.dlc = 8;
      write(out, t + 0.02, cif.c_str(), f);
      dp::hal::CanFrame iso{};
      iso.id = dp::protocol::make_nmea2000_id(6U, 59904U, 10U);
      iso.extended = true;
      iso.dlc = 3;
      write(out, t + 0.02, sif.c_str(), iso);
      // Rejected by the decoder.
      Recorder r;
      (void)player.play_control(r, now, 2);  // feedback 0 and 1 (the player's counters move on)
      if (r.frames.size() < 2U) {
        std::fprintf(stderr, "dpfw_hil_player: --bad needs --control\n");
        return 2;
      }
      dp::hal::CanFrame crc = r.frames[0];
      crc.data[0] ^= 0x5AU;
      write(out, t + 0.03, cif.c_str(), crc);
      dp::hal::CanFrame len = r.frames[1];
      len.dlc = 4;
      write(out, t + 0.03, cif.c_str(), len);
      dp::protocol::Payload p{};
      FP::put("PositionRapidUpdate", "Latitude", player.lat_deg, p);
      FP::put("PositionRapidUpdate", "Longitude", player.lon_deg, p);
      write(out, t + 0.04, sif.c_str(), FP::nmea(dp::protocol::kPgnPositionRapid, 99U, p));
      p[0] = 0xFF;
      p[1] = 0xFF;
      p[2] = 0xFF;
      p[3] = 0x7F;  // latitude 0x7FFFFFFF: not available
      write(out, t + 0.04, sif.c_str(),
            FP::nmea(dp::protocol::kPgnPositionRapid, player.gnss[0], p));
    }
  }
  std::fclose(out);
  return 0;
}
