// Lock-step SIL on the firmware's whole cycle (the code dpfw runs): hal::ManualClock time base,
// two hal::MemoryBusSegments (sensor bus, control bus), dp::sim::PlantNode (the plant as CAN
// nodes), dp::app::DpNode (decode, estimator, modes, setpoint, controller, allocation, encode)
// and dp::op::OperatorPanel (engages DP and sends the setpoint). One tick per control period:
//   plant node advance_to(now) (applies last tick's commands, steps the plant, publishes
//   sensors) -> panel run_cycle -> deliver -> DpNode run_cycle(now) -> deliver -> record.
#pragma once

#include "firmware/control/controller.hpp"
#include "sim_host/sil/core_loop.hpp"
#include "sim_host/sil/run_record.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// Runs the scenario through DpNode. `external` (may be null) is installed with
/// DpNode::set_external_controller (the IPOPT peer). Throws std::runtime_error on a
/// configuration the firmware refuses (the field named) or a plant error.
RunRecord run_dpnode(const SilScenario& sc, ControllerKind kind, control::Controller* external,
                     RunInfo& info, const Progress& progress);

}  // namespace dp::sil
