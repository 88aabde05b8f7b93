// Host-side loaders: vessel data (firmware/config/vessels/*.json) and controller settings
// (firmware/config/controllers/*.json) into the firmware control types. Throws
// std::runtime_error with the file and field on any problem.
#pragma once

#include <string>

#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"

namespace dp::tools {

struct VesselData {
  std::string name;
  dp::Matrix3 mass;
  dp::Matrix3 damping;
  control::ThrustLimits limits;  ///< from "seed_generalized_force_limits" if present
  bool has_limits{false};
};

struct NmpcConfig {
  control::NmpcParams params;
  int order{3};
  control::ThrustLimits limits;
  bool has_limits{false};
};

struct MoveScenarioData {
  dp::Vector3 eta0;   ///< [m, m, rad]
  dp::Vector3 eta_d;  ///< [m, m, rad]
  double control_period_s{0.1};
  double duration_s{600.0};
};

VesselData load_vessel(const std::string& path);
NmpcConfig load_nmpc_config(const std::string& path);
control::PidParams load_pid_config(const std::string& path);
/// Scenario JSON: start_deg/target with heading in degrees (see scenarios/*.json).
MoveScenarioData load_scenario(const std::string& path);
/// "paper" | "constrained".
control::NmpcMode parse_mode(const std::string& s);

}  // namespace dp::tools
