// A SIL scenario file (TOML, format = "dp-sim scenario 1"; schema: sim_host/scenarios/README.md):
// the plant part is a dp-plant scenario file (vessel, thrusters, sensors, seed, environment)
// loaded with the plant's own loader; this file adds the run length, the start state, the
// operator's setpoint, the controller and the thrust limits.
// Conventions: NED; heading clockwise from north; wind and waves FROM, current TO (plant file).
#pragma once

#include <Eigen/Core>
#include <string>

#include "plant/core/load_result.hpp"
#include "plant/scenario/scenario.hpp"

namespace dp::sil {

enum class ControllerKind {
  kNmpcPaper,
  kNmpcConstrained,
  kPid,
  kIpoptPaperCost,
  kIpoptLongHorizon,
};

/// "nmpc_paper", "nmpc_constrained", "pid", "ipopt_paper_cost", "ipopt_long_horizon".
[[nodiscard]] const char* to_string(ControllerKind kind);
/// False if the name is unknown.
[[nodiscard]] bool parse_controller_kind(const std::string& name, ControllerKind& out);

enum class SetpointMode { kRawStep, kReferenceModel };

struct SilScenario {
  std::string file;
  std::string name;
  std::string description;
  std::string plant_file;  ///< resolved path of the dp-plant scenario file
  plant::Scenario plant;   ///< its contents; the initial state replaced by [initial]
  double duration_s{0.0};
  double control_period_s{0.1};
  double engage_time_s{0.0};  ///< operator engages DP and sends the setpoint
  SetpointMode setpoint_mode{SetpointMode::kRawStep};
  Eigen::Vector3d start{Eigen::Vector3d::Zero()};   ///< [north_m, east_m, heading_rad]
  Eigen::Vector3d target{Eigen::Vector3d::Zero()};  ///< [north_m, east_m, heading_rad]
  ControllerKind controller{ControllerKind::kNmpcPaper};
  int taylor_order{3};
  double horizon_s{9.0};
  double lambda1{1.0};
  double lambda2{0.0005};
  double lambda3{0.0};
  bool has_output_weight{false};
  Eigen::Vector3d output_weight{Eigen::Vector3d::Ones()};
  bool has_long_horizon{false};
  double long_horizon_s{0.0};  ///< ipopt_long_horizon only; absent: the peer's default
  bool has_shooting_intervals{false};
  int shooting_intervals{0};                     ///< ipopt_* only; absent: the peer's default
  Eigen::Vector3d limits{1.0e6, 3.0e5, 7.62e6};  ///< [surge_N, sway_N, yaw_Nm] (Table 3)
  double settle_band_fraction{0.02};
  Eigen::Vector3d min_band{0.1, 0.1, 0.1 * 3.14159265358979 / 180.0};  ///< [m, m, rad]
  double cost_m_per_rad{180.0 / 3.14159265358979};  ///< heading weight: 1 deg weighs as 1 m
  double cost_thrust_weight_m2{100.0};              ///< weight of sum (tau_i / limit_i)^2
  std::string figure;                               ///< free label for the study (e.g. "T-sweep")
  int condition{0};  ///< environment condition of the paper (1, 2; 0: other)
};

/// Loads and validates a SIL scenario. Any problem gives a LoadError naming the file, the field
/// (dotted path) and the reason; unknown fields are refused (typos do not pass silently).
[[nodiscard]] plant::LoadResult<SilScenario> load_sil_scenario(const std::string& path);

}  // namespace dp::sil
