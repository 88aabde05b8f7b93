// Test support: a frame player for DpNode tests. Plays the sensor PGNs of a vessel at rest
// (three GNSS, three gyros with rate of turn, an MRU and an anemometer, with small deterministic
// noise so the frozen-value checks never trip), thruster feedback (E2E) and the operator
// heartbeat, on MemoryBus nodes. Addresses follow firmware/config/dpfw_defaults.json.
// The drives follow the ThrusterCommand frames handed to on_control_frame() through the
// thruster file's lag and rate limit (set_layout), so DpNode's thruster monitor sees drives that
// work; without on_control_frame() calls the feedback stays at zero thrust.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/app/dp_node.hpp"
#include "firmware/app/frame_encoder.hpp"
#include "firmware/estimation/geodesy.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "hal/can/can_bus.hpp"

namespace dp::test {

class FramePlayer {
 public:
  double lat_deg{60.0};
  double lon_deg{5.0};
  double heading_rad{0.5};
  double north_m{0.0};  ///< CO position relative to (lat_deg, lon_deg)
  double east_m{0.0};
  static constexpr double kDeg = dp::kRadPerDeg;
  std::array<std::uint8_t, 3> gnss{10, 11, 12};
  std::array<std::uint8_t, 3> gyro{20, 21, 22};
  std::uint8_t mru{30};
  std::uint8_t wind{40};
  bool gnss_on{true};
  bool gyro_on{true};
  bool feedback_on{true};
  bool heartbeat_on{true};
  bool fault_thruster_3{false};
  int stuck_drive{-1};  ///< this drive ignores its commands (stays where it is), silently
  /// SIDs that count up per stream (heading, rate of turn, attitude, wind), as the plant's
  /// sensors send them; false: SID 0 always (a device that does not count).
  bool counting_sids{false};
  /// A bus that loses frames: every n-th frame with a SID (or every n-th thruster feedback, after
  /// its E2E counter) is not sent; 0: none lost.
  std::uint32_t sensor_drop_every{0};
  std::uint32_t feedback_drop_every{0};

  /// Antenna lever arms (body, m) as in paper_ship_76m/estimation.json: each GNSS reports its
  /// own antenna position so that all three agree on the CO.
  std::array<std::array<double, 2>, 3> lever{{{-10.0, -4.0}, {-10.0, 4.0}, {20.0, 0.0}}};

  /// Origin, antenna lever arms and source addresses from the node's config (the data files).
  void configure(const app::DpNodeConfig& cfg) noexcept {
    lat_deg = cfg.estimator.origin_lat_rad / kDeg;
    lon_deg = cfg.estimator.origin_lon_rad / kDeg;
    for (std::size_t k = 0; k < 3; ++k) {
      lever[k] = {cfg.estimator.lever_arm_m[k].x(), cfg.estimator.lever_arm_m[k].y()};
      gnss[k] = cfg.decoder.sources[app::kGnssDevice][k];
      gyro[k] = cfg.decoder.sources[app::kGyroDevice][k];
    }
    mru = cfg.decoder.sources[app::kMruDevice][0];
    wind = cfg.decoder.sources[app::kWindDevice][0];
    set_site(lat_deg, lon_deg);
  }

  /// Where north_m/east_m are measured from (the vessel's site on Earth), degrees. O(1).
  void set_site(double lat, double lon) noexcept {
    lat_deg = lat;
    lon_deg = lon;
    estimation::LocalFrame f;
    (void)f.init(lat_deg * kDeg, lon_deg * kDeg);
    const double d = 1e-6;
    m_per_rad_north_ = f.to_ned((lat_deg * kDeg) + d, lon_deg * kDeg).x() / d;
    m_per_rad_east_ = f.to_ned(lat_deg * kDeg, (lon_deg * kDeg) + d).y() / d;
  }

  FramePlayer() noexcept {
    app::DpNodeConfig cfg;
    if (vessel::default_vessel_node_config(cfg) == Status::kOk) {
      configure(cfg);
    }
    for (std::size_t k = 0; k < fb_tx_.size(); ++k) {
      fb_tx_[k] =
          protocol::E2eSender{static_cast<std::uint16_t>(protocol::kIdThrusterFeedbackBase + k)};
    }
  }

  /// The drives' time constants, rate and slew limits (thruster k = layout k). O(thrusters).
  void set_layout(const allocation::AllocatorConfig& a) {
    for (std::size_t k = 0; k < a.thruster_count && k < drives_.size(); ++k) {
      const allocation::ThrusterConfig& t = a.thrusters[k];
      drives_[k].time_constant_s = t.time_constant_s;
      drives_[k].rate_ratio_per_s = t.rate_N_per_s / t.max_thrust_N;
      drives_[k].slew_rad_per_s = t.slew_rad_per_s;
      drives_[k].min_ratio = t.min_thrust_N / t.max_thrust_N;
    }
  }

  /// A frame DpNode sent on the control bus: a ThrusterCommand sets that drive's demand
  /// (Enable 0: zero). Other frames are ignored. O(signals).
  void on_control_frame(const hal::CanRxFrame& rx) {
    const std::uint32_t id = rx.frame.id;
    if (rx.frame.extended || id < protocol::kIdThrusterCommandBase ||
        id >= protocol::kIdThrusterCommandBase + drives_.size()) {
      return;
    }
    const protocol::MessageSpec* m = protocol::match_frame(id, false);
    if (m == nullptr) return;
    const std::size_t k = id - protocol::kIdThrusterCommandBase;
    if (stuck_drive >= 0 && k == static_cast<std::size_t>(stuck_drive)) return;
    Drive& d = drives_[k];
    const bool enable = protocol::decode(*m->signal("Enable"), rx.frame.data).value > 0.5;
    d.demand_ratio =
        enable ? protocol::decode(*m->signal("DemandRatio"), rx.frame.data).value : 0.0;
    if (enable) d.demand_azimuth_rad = protocol::decode(*m->signal("Azimuth"), rx.frame.data).value;
  }

  static void put(const char* msg, const char* sig, double v, protocol::Payload& p) {
    const protocol::MessageSpec* m = protocol::find_message(msg);
    (void)protocol::encode(*m->signal(sig), v, p);
  }

  static hal::CanFrame nmea(std::uint32_t pgn, std::uint8_t src, const protocol::Payload& p) {
    hal::CanFrame f{};
    f.id = protocol::make_nmea2000_id(2U, pgn, src);
    f.extended = true;
    f.dlc = 8U;
    f.data = p;
    return f;
  }

  // Deterministic noise in [-1, 1].
  double noise() noexcept {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) / 4503599627370496.0 - 1.0;
  }

  /// Sensor frames of one 100 ms period (attitude every 10th call). Returns frames sent.
  int play_sensors(hal::CanBus& bus, TimeNs now_ns) {
    int n = 0;
    const TimeNs deadline = now_ns + 100 * kNsPerMs;
    for (std::size_t k = 0; k < 3 && gnss_on; ++k) {
      protocol::Payload p{};
      // Reserved codes elsewhere: fill with 0xFF ("not available") like a real device.
      const double c = std::cos(heading_rad);
      const double sn = std::sin(heading_rad);
      const double dn = north_m + c * lever[k][0] - sn * lever[k][1];
      const double de = east_m + sn * lever[k][0] + c * lever[k][1];
      put("PositionRapidUpdate", "Latitude",
          lat_deg + dn / m_per_rad_north_ / kDeg + 2e-7 * noise(), p);
      put("PositionRapidUpdate", "Longitude",
          lon_deg + de / m_per_rad_east_ / kDeg + 4e-7 * noise(), p);
      n += bus.send(nmea(protocol::kPgnPositionRapid, gnss[k], p), deadline) == Status::kOk;
    }
    for (std::size_t k = 0; k < 3 && gyro_on; ++k) {
      protocol::Payload p{};
      p.fill(0xFFU);
      put("VesselHeading", "Sid", sid(k), p);
      put("VesselHeading", "Heading", heading_rad + 3e-4 * noise(), p);
      put("VesselHeading", "Reference", 0.0, p);
      if (!drop_sensor()) {
        n += bus.send(nmea(protocol::kPgnVesselHeading, gyro[k], p), deadline) == Status::kOk;
      }
      protocol::Payload r{};
      r.fill(0xFFU);
      put("RateOfTurn", "Sid", sid(3 + k), r);
      put("RateOfTurn", "Rate", 1e-5 * noise(), r);
      if (!drop_sensor()) {
        n += bus.send(nmea(protocol::kPgnRateOfTurn, gyro[k], r), deadline) == Status::kOk;
      }
    }
    if (calls_ % 10 == 0) {
      protocol::Payload p{};
      p.fill(0xFFU);
      put("Attitude", "Sid", sid(6), p);
      put("Attitude", "Roll", 0.0005 * noise(), p);
      put("Attitude", "Pitch", 0.0005 * noise(), p);
      if (!drop_sensor()) {
        n += bus.send(nmea(protocol::kPgnAttitude, mru, p), deadline) == Status::kOk;
      }
    }
    {
      protocol::Payload p{};
      p.fill(0xFFU);
      put("WindData", "Sid", sid(7), p);
      put("WindData", "WindSpeed", 8.0 + 0.5 * noise(), p);
      put("WindData", "WindAngle", 0.3, p);
      put("WindData", "Reference", 2.0, p);  // apparent
      if (!drop_sensor()) {
        n += bus.send(nmea(protocol::kPgnWindData, wind, p), deadline) == Status::kOk;
      }
    }
    ++calls_;
    return n;
  }

  /// Thruster feedback (ready, no fault) for thrusters 0..count-1, and the operator heartbeat
  /// once per second. Returns frames sent.
  int play_control(hal::CanBus& bus, TimeNs now_ns, std::size_t count) {
    int n = 0;
    const TimeNs deadline = now_ns + 100 * kNsPerMs;
    const double dt_s =
        control_calls_ == 0 ? 0.0 : static_cast<double>(now_ns - last_control_ns_) * 1e-9;
    last_control_ns_ = now_ns;
    for (Drive& d : drives_) d.advance(dt_s);
    for (std::size_t k = 0; k < count && feedback_on; ++k) {
      protocol::Payload p{};
      const char* name = feedback_names_[k];
      put(name, "Ready", 1.0, p);
      put(name, "Fault", (fault_thruster_3 && k == 3) ? 1.0 : 0.0, p);
      put(name, "ThrustRatio", drives_[k].ratio, p);
      put(name, "Azimuth", dp::wrap_to_two_pi(drives_[k].azimuth_rad), p);
      put(name, "Speed", 0.0, p);
      (void)fb_tx_[k].protect(p, 8U);
      hal::CanFrame f{};
      f.id = static_cast<std::uint32_t>(protocol::kIdThrusterFeedbackBase + k);
      f.dlc = 8U;
      f.data = p;
      if (feedback_drop_every > 0U && ++feedback_seen_ % feedback_drop_every == 0U) {
        continue;  // lost on the bus, after its counter
      }
      n += bus.send(f, deadline) == Status::kOk;
    }
    if (heartbeat_on && control_calls_ % 10 == 0) {
      hal::CanFrame f{};
      (void)app::FrameEncoder::heartbeat(protocol::kNodeOperator, 5U, f);
      n += bus.send(f, deadline) == Status::kOk;
    }
    ++control_calls_;
    return n;
  }

 private:
  /// The next SID of stream k (0 with counting_sids off).
  double sid(std::size_t k) {
    if (!counting_sids) return 0.0;
    const std::uint32_t v = sids_[k];
    sids_[k] = (v + 1U) % 253U;
    return static_cast<double>(v);
  }
  bool drop_sensor() { return sensor_drop_every > 0U && ++sensor_seen_ % sensor_drop_every == 0U; }
  std::array<std::uint32_t, 8> sids_{};
  std::uint32_t sensor_seen_{0};
  std::uint32_t feedback_seen_{0};
  struct Drive {
    double time_constant_s{2.0};
    double rate_ratio_per_s{0.2};
    double slew_rad_per_s{0.2};
    double min_ratio{-1.0};
    double demand_ratio{0.0};
    double demand_azimuth_rad{0.0};
    double ratio{0.0};
    double azimuth_rad{0.0};
    void advance(double dt_s) {
      if (dt_s <= 0.0) return;
      const double target = std::clamp(demand_ratio, min_ratio, 1.0);
      double delta = target - ratio;
      if (time_constant_s > 0.0) delta *= 1.0 - std::exp(-dt_s / time_constant_s);
      ratio += std::clamp(delta, -rate_ratio_per_s * dt_s, rate_ratio_per_s * dt_s);
      const double err = dp::wrap_to_pi(demand_azimuth_rad - azimuth_rad);
      azimuth_rad = dp::wrap_to_pi(azimuth_rad +
                                   std::clamp(err, -slew_rad_per_s * dt_s, slew_rad_per_s * dt_s));
    }
  };
  std::array<Drive, 8> drives_{};
  TimeNs last_control_ns_{0};
  double m_per_rad_north_{6.4e6};
  double m_per_rad_east_{3.2e6};
  std::uint64_t state_{0x1234567ULL};
  std::uint64_t calls_{0};
  std::uint64_t control_calls_{0};
  std::array<protocol::E2eSender, 8> fb_tx_{protocol::E2eSender{0}, protocol::E2eSender{0},
                                            protocol::E2eSender{0}, protocol::E2eSender{0},
                                            protocol::E2eSender{0}, protocol::E2eSender{0},
                                            protocol::E2eSender{0}, protocol::E2eSender{0}};
  std::array<const char*, 8> feedback_names_{
      "ThrusterFeedback0", "ThrusterFeedback1", "ThrusterFeedback2", "ThrusterFeedback3",
      "ThrusterFeedback4", "ThrusterFeedback5", "ThrusterFeedback6", "ThrusterFeedback7"};
};

}  // namespace dp::test
