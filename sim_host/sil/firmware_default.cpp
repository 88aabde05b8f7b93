#include "sim_host/sil/firmware_default.hpp"

#include <stdexcept>

#include "firmware/app/dp_node.hpp"
#include "sim_host/sil/controller_factory.hpp"

namespace dp::sil {

void resolve_firmware_default(SilScenario& sc) {
  const app::DpNodeConfig cfg = vessel_node_config(sc);
  if (sc.controller == ControllerKind::kFirmwareDefault) {
    sc.firmware_default = true;
    sc.controller = firmware_kind(cfg.controller_kind);
    sc.taylor_order = 3;  // DpNode runs N = 3
    // Fields the scenario gave replace the default's (dp-tune); the rest is the default.
    if (!sc.given.horizon_s) {
      sc.horizon_s = cfg.nmpc.horizon_s;
    }
    if (!sc.given.axis_horizon) {
      sc.axis_horizon_s = cfg.nmpc.axis_horizon_s;
    }
    if (!sc.given.lambda1) {
      sc.lambda1 = cfg.nmpc.lambda1;
    }
    if (!sc.given.lambda2) {
      sc.lambda2 = cfg.nmpc.lambda2;
    }
    if (!sc.given.lambda3) {
      sc.lambda3 = cfg.nmpc.lambda3;
    }
    if (!sc.has_output_weight) {
      sc.output_weight = cfg.nmpc.output_weight;
    }
    if (!sc.given.demand_filter) {
      sc.demand_filter_time_constant_s = cfg.demand_filter_time_constant_s;
    }
    sc.has_output_weight = true;
  }
  if (!sc.has_limits) {
    sc.limits = cfg.limits.max_abs;
    sc.has_limits = true;
  }
}

}  // namespace dp::sil
