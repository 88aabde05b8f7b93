// A fault timeline: which unit fails how, when and for how long (issue 13). One file format and
// one loader for SIL (dp-sim, scenario field `faults`) and HIL (dp-plant-node --faults); the
// schema is in sim_host/faults/README.md. Faults act where a real failure would: on the sensor
// samples before they are encoded (the firmware sees what a failed sensor sends) and on the
// plant's thrusters (sim_host/faults/fault_injector.hpp). Bus faults act on the real (v)can
// buses of a HIL run (sim_host/can_node/bus_fault_injector.hpp) and on dp-sim's memory buses
// (dpnode backend; sim_host/sil/bus_fault_channel.hpp), with the same meaning.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sim_host/plant/core/load_result.hpp"

namespace dp::faults {

/// What a fault acts on. Sensors in the plant's sensor-configuration order; the two buses of a
/// HIL run (the NMEA 2000 sensor bus, the control bus).
enum class UnitKind : unsigned char {
  kGnss,
  kGyro,
  kRateOfTurn,
  kMru,
  kWind,
  kThruster,
  kSensorBus,
  kControlBus
};

/// "gnss", "gyro", "rot", "mru", "wind", "thruster", "sensor_bus", "control_bus".
[[nodiscard]] const char* to_string(UnitKind kind);

struct Unit {
  UnitKind kind{UnitKind::kGnss};
  /// 0-based sensor index (the file says gnss1 for index 0); kAll: every sensor of the kind
  /// (gnss_all: all position references at once). Unused for thrusters.
  std::size_t index{0};
  std::string thruster_id;  ///< the plant's thruster id (thruster:<id>)
  static constexpr std::size_t kAll = std::numeric_limits<std::size_t>::max();
  /// The name as written in the file (gnss1, gnss_all, thruster:bow_tunnel_1).
  [[nodiscard]] std::string name() const;
};

enum class FaultKind : unsigned char {
  // sensors
  kFreeze,   ///< the last value before the fault is sent again and again
  kDropout,  ///< frames carry "not available" data
  kOffset,   ///< a constant offset: position jump, bias step, heading step
  kDrift,    ///< an offset growing at a constant rate from the start
  kNoise,    ///< the configured white noise multiplied by `factor`
  kSpike,    ///< one sample offset (the first at or after start_s)
  /// GNSS only: the receiver states another fix method in PGN 129029 (`method`, the protocol's
  /// name: gnss_fix = autonomous, dead_reckoning, ...) and/or another HDOP (`hdop`) while its
  /// positions go on (issue 14).
  kFixDegraded,
  /// A sensor's device claims another source address (`address`, ISO address claim PGN 60928)
  /// and sends from it; back to its own when the fault clears (issue 14).
  kAddressChange,
  /// A device of another NAME claims the sensor's address and wins it (its NAME is lower); the
  /// sensor's device claims `address` instead and sends from there. A GNSS's address then
  /// carries the other device's positions, 100 m north of the ship. The other device leaves
  /// the bus when the fault clears; the sensor stays where it went (issue 14).
  kAddressTaken,
  /// The receiver's frames (its positions and its PGN 129029) reach the bus `delay_s` late, in
  /// order: a slow device or gateway (issue 13, frame age). GNSS receivers only.
  kLatency,
  // thrusters (the plant's ThrusterFault)
  kTrip,            ///< the unit stops producing thrust; its drive reports Fault
  kStuck,           ///< thrust (where it is, or run to `ratio`) and azimuth stay; drive silent
  kDriveOff,        ///< thrust runs to full against the command at onset; drive silent
  kAzimuthStuck,    ///< the azimuth stays, thrust follows; drive silent (azimuths only)
  kFeedbackLost,    ///< the unit works, its feedback frames stop
  kFeedbackFrozen,  ///< the unit works, its feedback frames repeat the values at onset
  // buses (HIL: tc netem, ip link, a babbling node)
  kFrameLoss,      ///< `percent` of the frames on the bus are lost
  kFrameDelay,     ///< frames arrive `delay_ms` late, +-`jitter_ms` (a jitter reorders them)
  kFrameCorrupt,   ///< `percent` of the frames get one bit flipped (past the CAN CRC: vcan)
  kInterfaceDown,  ///< the interface is down (no frame in or out)
  kBabbler,        ///< another node floods identifier `id` at `rate_hz` (random data)
  /// The DP controller's own CAN controller on the bus (`instance`, A or B of a pair) reports
  /// error passive for `passive_s`, then bus-off until the fault ends, when its driver restarts
  /// it (the interface's restart-ms). `passive_s` = duration: error passive only, no bus-off.
  kBusOff,
};

[[nodiscard]] const char* to_string(FaultKind kind);
[[nodiscard]] bool is_thruster_fault(FaultKind kind);
[[nodiscard]] bool is_bus_fault(FaultKind kind);
[[nodiscard]] bool is_bus(UnitKind kind);

/// The parameters of a bus fault, in the file's units.
struct BusFaultParams {
  double percent{0.0};        ///< frame_loss, frame_corrupt: 0 < p <= 100
  double delay_ms{0.0};       ///< frame_delay: > 0
  double jitter_ms{0.0};      ///< frame_delay: 0 <= jitter <= delay
  std::uint32_t id{0U};       ///< babbler: the identifier (11-bit, or 29-bit when extended)
  bool extended{false};       ///< babbler: a 29-bit identifier
  double rate_hz{0.0};        ///< babbler: frames per second (wall clock), 1..10000
  double passive_s{0.0};      ///< bus_off: seconds of error passive before bus-off, [0, duration]
  std::uint8_t instance{0U};  ///< bus_off: whose controller, 0 = dpfw A (alone), 1 = B
};

/// Up to two signal channels per sensor kind, in the units the file uses:
/// gnss [north_m, east_m], gyro [heading_deg], rot [rate_deg_s], mru [roll_deg, pitch_deg],
/// wind [speed_m_s, angle_deg].
inline constexpr std::size_t kMaxChannels = 2U;
[[nodiscard]] std::size_t channel_count(UnitKind kind);
[[nodiscard]] const char* channel_name(UnitKind kind, std::size_t channel);

struct Fault {
  Unit unit{};
  FaultKind kind{FaultKind::kFreeze};
  double start_s{0.0};  ///< plant time (s since the plant started)
  /// Infinity: until the end of the run. Spike: 0 (one sample).
  double duration_s{std::numeric_limits<double>::infinity()};
  /// Offset and spike: the offset per channel; drift: the rate per channel and second.
  std::array<double, kMaxChannels> value{};
  double noise_factor{1.0};  ///< noise: multiplies the configured standard deviation, > 1
  /// stuck: thrust over the rated (max forward) thrust it runs to and stays at; NaN: where it is.
  double stuck_ratio{std::numeric_limits<double>::quiet_NaN()};
  /// fix_degraded: the PGN 129029 method code it states (kNoFixMethod: the receiver's own) and
  /// the HDOP (NaN: the receiver's own).
  static constexpr std::uint8_t kNoFixMethod = 0xFFU;
  std::uint8_t fix_method{kNoFixMethod};
  double fix_hdop{std::numeric_limits<double>::quiet_NaN()};
  std::uint8_t address{0U};  ///< address_change, address_taken: the address it moves to
  double delay_s{0.0};       ///< latency: how late the receiver's frames reach the bus, s
  BusFaultParams bus{};      ///< bus faults only
  std::string label;         ///< "fault[2] gnss1 freeze" (logs, summaries)

  [[nodiscard]] double end_s() const { return start_s + duration_s; }
  [[nodiscard]] bool active_at(double t_s) const { return t_s >= start_s && t_s < end_s(); }
};

struct FaultTimeline {
  std::string file;  ///< where it was read from ("" when built in code)
  std::vector<Fault> faults;
  [[nodiscard]] bool empty() const { return faults.empty(); }
};

/// A bus fault that is the interface's netem qdisc in HIL: loss, delay, corruption (one per
/// interface at a time).
[[nodiscard]] bool uses_qdisc(FaultKind kind);
/// Until when bus fault `f` holds its interface (plant time): its end, and for a delay also the
/// frames it still holds then, delay + jitter later, plus `drain_margin_s`.
[[nodiscard]] double bus_fault_held_until_s(const Fault& f, double drain_margin_s);
/// A bus_off that has passed its error passive by `t_s` (its controller is bus-off from
/// start_s + passive_s until its end; passive_s = duration_s never gets there). O(1).
[[nodiscard]] bool bus_off_reached(const Fault& f, double t_s);
/// "" or why the timeline's bus faults clash: on one bus, two faults that both need the
/// interface's qdisc (loss, delay, corrupt), or anything beside an interface_down, overlap in
/// time (held_until: bus_fault_held_until_s). The HIL's injector and dp-sim refuse the same
/// timelines, so a file means the same in both. O(faults^2).
[[nodiscard]] std::string bus_faults_clash(const FaultTimeline& timeline, double drain_margin_s);

/// Reads and validates a timeline file. Refusals name the file, the field (fault[i].key) and
/// the reason, with the line in the file. Sensor and thruster existence is checked later,
/// against the plant (FaultInjector), which knows what the vessel has.
[[nodiscard]] plant::LoadResult<FaultTimeline> load_fault_timeline(const std::string& path);
/// The same from text (tests, scenario-inline use); `name` stands for the file in messages.
[[nodiscard]] plant::LoadResult<FaultTimeline> parse_fault_timeline(const std::string& text,
                                                                    const std::string& name);

}  // namespace dp::faults
