// Builds the firmware controller of a SIL scenario (host side): the control model from the
// Table 2 vessel file, the paper's NMPC (order 2..4, paper or constrained mode) or the PID
// baseline, with the scenario's horizon, lambdas and Table 3 limits.
#pragma once

#include <memory>
#include <string>

#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// Directory of firmware/config (vessels/, controllers/); compiled in, overridable with the
/// DP_SIL_CONFIG_DIR environment variable.
[[nodiscard]] std::string config_dir();

/// The 3-DOF control model (firmware/config/vessels/northern_clipper_3dof.json, Table 2).
[[nodiscard]] control::ControlModel control_model();

/// [model_error]: mass = M_RB + (mass - M_RB) / added_mass_factor (M_RB: the plant's horizontal
/// rigid-body mass), damping / damping_factor; unchanged without [model_error].
void apply_model_error(const SilScenario& sc, Eigen::Matrix3d& mass, Eigen::Matrix3d& damping);

/// The control model the scenario's controller believes: control_model(), or with
/// [model_error] the Table 2 model with the added mass and damping divided by the factors.
[[nodiscard]] control::ControlModel control_model_for(const SilScenario& sc);

/// The built-in controller for kind (nmpc_paper, nmpc_constrained, pid). Throws
/// std::runtime_error naming the parameter if configure() refuses it. For nmpc_constrained
/// without an output_weight in the scenario, the weight of nmpc_constrained.json is used.
[[nodiscard]] std::unique_ptr<control::Controller> make_builtin_controller(const SilScenario& sc,
                                                                           ControllerKind kind);

}  // namespace dp::sil
