// Builds the firmware controller of a SIL scenario (host side): the control model from the
// scenario's vessel package, the paper's NMPC (order 2..4, paper or constrained mode) or the PID
// baseline, with the scenario's horizon, lambdas and Table 3 limits.
#pragma once

#include <memory>
#include <string>

#include "firmware/app/dp_node.hpp"
#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// Directory of firmware/config (vessels/, controllers/); compiled in, overridable with the
/// DP_SIL_CONFIG_DIR environment variable.
[[nodiscard]] std::string config_dir();

/// The firmware's node configuration for the scenario's vessel package (sc.vessel_dir:
/// app::default_node_settings with the package on top). Throws std::runtime_error with the
/// package's error (file, field, reason).
[[nodiscard]] app::DpNodeConfig vessel_node_config(const SilScenario& sc);

/// The 3-DOF control model of the scenario's vessel package (its control_model.json).
[[nodiscard]] control::ControlModel control_model(const SilScenario& sc);

/// [model_error]: mass = M_RB + (mass - M_RB) / added_mass_factor (M_RB: the plant's horizontal
/// rigid-body mass), damping / damping_factor; unchanged without [model_error].
void apply_model_error(const SilScenario& sc, Eigen::Matrix3d& mass, Eigen::Matrix3d& damping);

/// The control model the scenario's controller believes: control_model(sc), or with
/// [model_error] that model with the added mass and damping divided by the factors.
[[nodiscard]] control::ControlModel control_model_for(const SilScenario& sc);

/// The built-in controller for kind (nmpc_paper, nmpc_constrained, pid). Throws
/// std::runtime_error naming the parameter if configure() refuses it. For nmpc_constrained
/// without an output_weight in the scenario, the weight of nmpc_constrained.json is used.
[[nodiscard]] std::unique_ptr<control::Controller> make_builtin_controller(const SilScenario& sc,
                                                                           ControllerKind kind);

}  // namespace dp::sil
