// Lock-step SIL loop on the firmware's control core directly (no buses): plant + the firmware
// controller (NmpcController / PidController / an external control::Controller such as the IPOPT
// peer) + the firmware thrust allocator, in-process, on a manual time base.
// The controller's state is the plant's truth (position, velocity) and its mu_hat / tau_env_hat
// are the plant's truth (fluid memory; wind + mean wave drift + current force through the
// control model's damping): an "oracle" estimate. This is the backend until the firmware's
// DpNode (observer, modes, buses) is available to dp-sim; see dpnode_loop.hpp.
#pragma once

#include <functional>

#include "firmware/control/controller.hpp"
#include "sim_host/sil/run_record.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// Progress callback: simulated time (s); return false to abort.
using Progress = std::function<bool(double)>;

/// Runs the scenario with the given controller kind. `external` (may be null) replaces the
/// built-in controller (the IPOPT peer). Throws std::runtime_error on a configuration error.
RunRecord run_core(const SilScenario& sc, ControllerKind kind, control::Controller* external,
                   RunInfo& info, const Progress& progress);

}  // namespace dp::sil
