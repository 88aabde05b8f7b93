// The IPOPT peer (sim_host/peer, lib dp_ipopt_peer) as a dp-sim controller choice:
// "ipopt_paper_cost" (the paper's cost, one constant input over T) and "ipopt_long_horizon".
#pragma once

#include <memory>

#include "firmware/control/controller.hpp"
#include "sim_host/sil/run_record.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// Builds the peer for kind from the scenario (T, lambdas, output weight, limits; the long
/// horizon and shooting intervals if the scenario gives them). Throws on invalid parameters.
[[nodiscard]] std::unique_ptr<control::Controller> make_peer_controller(const SilScenario& sc,
                                                                        ControllerKind kind,
                                                                        RunInfo& info);

/// Adds the peer's solve statistics (iterations, failures, solve time median/p99) to notes.
void describe_peer(const control::Controller& controller, RunInfo& info);

}  // namespace dp::sil
