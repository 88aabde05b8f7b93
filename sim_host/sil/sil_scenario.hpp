// A SIL scenario file (TOML, format = "dp-sim scenario 1"; schema: sim_host/scenarios/README.md):
// the plant part is a dp-plant scenario file (vessel, thrusters, sensors, seed, environment)
// loaded with the plant's own loader; this file adds the run length, the start state, the
// operator's setpoint, the controller and the thrust limits.
// Conventions: NED; heading clockwise from north; wind and waves FROM, current TO (plant file).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/app/controller_registry.hpp"
#include "sim_host/faults/fault_timeline.hpp"
#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/scenario/scenario.hpp"

namespace dp::sil {

/// A scenario's controller: one of the firmware's built-ins (a row of app::kControllerTable,
/// under its name there) or one of the host-only entries ("default" and the IPOPT peers).
struct ControllerKind {
  enum class Host : std::uint8_t {
    kFirmware,          ///< the firmware row `firmware`
    kFirmwareDefault,   ///< "default": what dpfw runs by default (resolve_firmware_default())
    kIpoptPaperCost,    ///< "ipopt_paper_cost" (sim_host/peer)
    kIpoptLongHorizon,  ///< "ipopt_long_horizon" (sim_host/peer)
  };
  Host host{Host::kFirmware};
  app::ControllerKind firmware{};  ///< the row, when host == kFirmware

  static const ControllerKind kFirmwareDefault;
  static const ControllerKind kIpoptPaperCost;
  static const ControllerKind kIpoptLongHorizon;

  /// A firmware row (not a host-only entry). O(1).
  [[nodiscard]] constexpr bool is_firmware() const { return host == Host::kFirmware; }
  friend constexpr bool operator==(const ControllerKind&, const ControllerKind&) = default;
};

inline constexpr ControllerKind ControllerKind::kFirmwareDefault{Host::kFirmwareDefault, {}};
inline constexpr ControllerKind ControllerKind::kIpoptPaperCost{Host::kIpoptPaperCost, {}};
inline constexpr ControllerKind ControllerKind::kIpoptLongHorizon{Host::kIpoptLongHorizon, {}};

/// The firmware row `kind`. O(1).
[[nodiscard]] constexpr ControllerKind firmware_kind(app::ControllerKind kind) {
  return {ControllerKind::Host::kFirmware, kind};
}

/// The firmware row called `name`, at compile time (an unknown name does not compile). O(rows).
[[nodiscard]] consteval ControllerKind builtin(std::string_view name) {
  return firmware_kind(app::builtin_controller(name));
}

/// "default", then the firmware table's names (nmpc_paper, nmpc_constrained, pid, ...), then
/// "ipopt_paper_cost", "ipopt_long_horizon"; "?" for a firmware row outside the table. O(1).
[[nodiscard]] const char* to_string(ControllerKind kind);
/// False (out unchanged) if the name is unknown. O(kinds).
[[nodiscard]] bool parse_controller_kind(const std::string& name, ControllerKind& out);
/// Every kind's name in that order, ", "-separated (for error messages). O(kinds).
[[nodiscard]] std::string controller_kind_names();
/// controller.taylor_order applies to the firmware's NMPC rows (named nmpc_*) only. O(1).
[[nodiscard]] bool uses_taylor_order(ControllerKind kind);

enum class SetpointMode { kRawStep, kReferenceModel };

/// [estimator]: overrides of the firmware estimator's tuning (dpnode backend), for tuning
/// studies (dp-tune). Unset members keep the firmware default.
struct EstimatorOverrides {
  std::optional<double> wind_feedforward_time_constant_s;
  std::optional<Eigen::Vector3d> cutoff_rad_s;
  std::optional<Eigen::Vector3d> wave_frequency_rad_s;  ///< observer w_0 per DOF
  std::optional<double> heading_kinematics_time_constant_s;
  std::optional<double> heading_kinematics_damping;
  std::optional<Eigen::Vector3d> k4_mass_normalised;
  std::optional<double> k3_over_k4;
  std::optional<Eigen::Vector3d> bias_time_constant_s;
  std::optional<Eigen::Vector3d> position_vote_gate_m;
  std::optional<double> position_jump_gate_m;
  std::optional<double> slow_fix_gain_exponent;
  [[nodiscard]] bool any() const {
    return wind_feedforward_time_constant_s || slow_fix_gain_exponent || cutoff_rad_s ||
           wave_frequency_rad_s || heading_kinematics_time_constant_s ||
           heading_kinematics_damping || k4_mass_normalised || k3_over_k4 || bias_time_constant_s ||
           position_vote_gate_m || position_jump_gate_m;
  }
};

/// [model_error]: the hull against the controller's model. The plant is the hull (its
/// horizontal plane is the Table 2 model); the firmware's control and observer models are
/// built with added mass / added_mass_factor and damping / damping_factor, so a factor of 1.25
/// means the hull has 25 % more added mass (damping) than the controller believes.
struct ModelError {
  double added_mass_factor{1.0};  ///< hull / model, (0.5, 2)
  double damping_factor{1.0};     ///< hull / model, (0.5, 2)
  [[nodiscard]] bool any() const { return added_mass_factor != 1.0 || damping_factor != 1.0; }
};

struct SilScenario {
  std::string file;
  std::string name;
  std::string description;
  std::string plant_file;  ///< resolved path of the dp-plant scenario file
  /// The vessel package the firmware side loads (firmware/vessel/README.md): the file's
  /// top-level `vessel` (relative to it), else the repository's default package; dp-sim
  /// --vessel replaces it. Checked at load: it loads, and its thruster count is the plant's.
  std::string vessel_dir;
  /// [plant] datum_deg given: the plant's datum (plant.sensors.datum) is also the firmware's
  /// local origin (vessel_node_config), as dpfw --datum sets it; else the package's.
  bool has_datum{false};
  plant::Scenario plant;  ///< its contents; the initial state replaced by [initial]
  double duration_s{0.0};
  double control_period_s{0.1};
  double engage_time_s{0.0};  ///< operator engages DP and sends the setpoint
  SetpointMode setpoint_mode{SetpointMode::kRawStep};
  Eigen::Vector3d start{Eigen::Vector3d::Zero()};   ///< [north_m, east_m, heading_rad]
  Eigen::Vector3d target{Eigen::Vector3d::Zero()};  ///< [north_m, east_m, heading_rad]
  ControllerKind controller{builtin("nmpc_paper")};
  bool firmware_default{false};  ///< the controller is the firmware default (resolved)
  /// Controller fields the file gave; with kind "default" they replace the default's values.
  struct Given {
    bool horizon_s{false}, lambda1{false}, lambda2{false}, lambda3{false};
    bool axis_horizon{false}, demand_filter{false};
  } given;
  int taylor_order{3};
  double horizon_s{9.0};
  double lambda1{1.0};
  double lambda2{0.0005};
  double lambda3{0.0};
  bool has_output_weight{false};
  Eigen::Vector3d output_weight{Eigen::Vector3d::Ones()};
  Eigen::Vector3d axis_horizon_s{Eigen::Vector3d::Zero()};  ///< per output; 0 = horizon_s
  /// DpNode demand filter per axis, s (dpnode backend; 0 = none)
  Eigen::Vector3d demand_filter_time_constant_s{Eigen::Vector3d::Zero()};
  bool has_long_horizon{false};
  double long_horizon_s{0.0};  ///< ipopt_long_horizon only; absent: the peer's default
  bool has_shooting_intervals{false};
  int shooting_intervals{0};  ///< ipopt_* only; absent: the peer's default
  bool has_limits{false};     ///< false: the firmware default's limits (resolve_firmware_default)
  Eigen::Vector3d limits{1.0e6, 3.0e5, 7.62e6};  ///< [surge_N, sway_N, yaw_Nm] (Table 3)
  EstimatorOverrides estimator;                  ///< [estimator] (dpnode backend)
  ModelError model_error;                        ///< [model_error]
  double station_keeping_from_s{60.0};  ///< station-keeping window starts this long after engage
  double settle_band_fraction{0.02};
  Eigen::Vector3d min_band{0.1, 0.1, 0.1 * dp::kRadPerDeg};  ///< [m, m, rad]
  double cost_m_per_rad{dp::kDegPerRad};  ///< heading weight: 1 deg weighs as 1 m
  double cost_thrust_weight_m2{100.0};    ///< weight of sum (tau_i / limit_i)^2
  std::string figure;                     ///< free label for the study (e.g. "T-sweep")
  int condition{0};                       ///< environment condition of the paper (1, 2; 0: other)
  std::string faults_file;                ///< [faults] file, resolved ("" = none)
  faults::FaultTimeline faults;           ///< injected by the plant node (dpnode backend only)
  /// [redundancy]: two DpNodes, A and B, on the same buses (dpnode backend; issue 13), and what
  /// happens to them: killed (restarted after duration_s, as a fresh process), hung (not
  /// stepped for duration_s; its receive queue fills and overflows as a socket's would), or its
  /// own sensor bus interface down (the node runs; its sensor bus reports down and delivers
  /// nothing, while the other instance's still works).
  struct ControllerEvent {
    /// kControlBusDeaf: the instance's control bus receive path fails (it hears nothing there;
    /// what it sends still goes out). kPeerUnheard: it does not receive its peer's state
    /// (DpRedundancy and its authenticator; a key fault), on either bus, while the rest of the
    /// buses reaches it. Both are the partitions that once made both instances command.
    /// kControlBusSplit: the control bus is cut into two segments (a broken cable or
    /// connector, each side still terminated): the instance and the drives `far_thrusters`
    /// on one side, the other instance, the panel and the other drives on the other; no frame
    /// crosses the cut.
    enum class Kind : std::uint8_t {
      kKill,
      kHang,
      kSensorBusDown,
      kControlBusDeaf,
      kPeerUnheard,
      kControlBusSplit
    };
    std::uint8_t instance{0U};  ///< 0 = A, 1 = B
    Kind kind{Kind::kKill};
    double start_s{0.0};
    double duration_s{-1.0};  ///< < 0: to the end (a kill without restart)
    /// kControlBusSplit: the plant's ids of the drives on the instance's side (the scenario's
    /// `far_thrusters`), and the same as a mask of thruster indices (resolved at load).
    std::vector<std::string> far_thrusters{};
    std::uint32_t far_thruster_mask{0U};
  };
  bool redundant_pair{false};
  /// [redundancy] state_on_sensor_bus: the pair's states also on the sensor bus, the firmware's
  /// second path (RedundancyConfig::state_on_sensor_bus; absent: the firmware default, true).
  bool pair_state_on_sensor_bus{true};
  std::vector<ControllerEvent> controller_events;
};

/// The scenario's word for a controller event kind ("kill", "hang", "sensor_bus_down",
/// "control_bus_deaf", "peer_unheard", "control_bus_split").
[[nodiscard]] constexpr const char* controller_event_name(
    SilScenario::ControllerEvent::Kind k) noexcept {
  switch (k) {
    case SilScenario::ControllerEvent::Kind::kKill:
      return "kill";
    case SilScenario::ControllerEvent::Kind::kHang:
      return "hang";
    case SilScenario::ControllerEvent::Kind::kSensorBusDown:
      return "sensor_bus_down";
    case SilScenario::ControllerEvent::Kind::kControlBusDeaf:
      return "control_bus_deaf";
    case SilScenario::ControllerEvent::Kind::kPeerUnheard:
      return "peer_unheard";
    case SilScenario::ControllerEvent::Kind::kControlBusSplit:
      return "control_bus_split";
  }
  return "unknown";
}

/// One override of a scenario field, "table.key" = TOML value text (e.g. "[20, 20, 12]"),
/// applied to the file's TOML before it is validated (dp-tune's grid, tests).
struct FieldOverride {
  std::string field;
  std::string value;
};

/// Loads and validates a SIL scenario. Any problem gives a LoadError naming the file, the field
/// (dotted path) and the reason; unknown fields are refused (typos do not pass silently).
/// Overrides replace or add fields first (a bad override is refused under its field name).
/// A non-empty `vessel_dir` (dp-sim --vessel; relative to the working directory) replaces the
/// file's `vessel`.
[[nodiscard]] plant::LoadResult<SilScenario> load_sil_scenario(
    const std::string& path, const std::vector<FieldOverride>& overrides = {},
    const std::string& vessel_dir = {});

}  // namespace dp::sil
