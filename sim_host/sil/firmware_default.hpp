// The firmware's default controller for a SIL scenario: a scenario without [controller] (or with
// kind = "default") runs exactly what dpfw runs by default, i.e. the controller kind, tuning and
// limits of dp::vessel::default_vessel_node_config() (firmware/config/controllers/, README
// "Controllers").
#pragma once

#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// With sc.controller == kFirmwareDefault: sets sc.controller to the firmware default's law
/// (nmpc_paper, nmpc_constrained or pid) and copies its horizon(s), lambdas and output weights,
/// and sets sc.firmware_default. Without [limits] (sc.has_limits false): the default's limits.
/// Throws std::runtime_error if the firmware default cannot be built.
void resolve_firmware_default(SilScenario& sc);

}  // namespace dp::sil
