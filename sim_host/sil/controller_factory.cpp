#include "sim_host/sil/controller_factory.hpp"

#include <cstdlib>
#include <stdexcept>

#include "firmware/app/controller_registry.hpp"
#include "firmware/app/dp_node.hpp"
#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/tools/control_config.hpp"

namespace dp::sil {

std::string config_dir() {
  if (const char* d = std::getenv("DP_SIL_CONFIG_DIR"); d != nullptr && *d != '\0') {
    return d;
  }
  return DP_SIL_FIRMWARE_CONFIG_DIR;
}

app::DpNodeConfig vessel_node_config(const SilScenario& sc) {
  app::DpNodeConfig cfg;
  vessel::PackageError error{};
  if (vessel::node_config_from_package(sc.vessel_dir.c_str(), cfg, error) != Status::kOk) {
    throw std::runtime_error(error.data());
  }
  if (sc.has_datum) {  // the operator-given datum (dpfw --datum), the plant's
    cfg.estimator.origin_lat_rad = sc.plant.plant.sensors.datum.latitude_deg * kRadPerDeg;
    cfg.estimator.origin_lon_rad = sc.plant.plant.sensors.datum.longitude_deg * kRadPerDeg;
  }
  return cfg;
}

control::ControlModel control_model(const SilScenario& sc) {
  const app::DpNodeConfig cfg = vessel_node_config(sc);
  control::ControlModel m;
  if (m.init(cfg.model_mass, cfg.model_damping) != Status::kOk) {
    throw std::runtime_error("control model: M not positive definite or not finite");
  }
  return m;
}

namespace {

// A firmware table row with its storage, owned by the host loop (the heap is fine here).
class TableController final : public control::Controller {
 public:
  Status init(const app::DpNodeConfig& cfg, const control::ControlModel& model) {
    return app::init_controller(cfg.controller_kind, cfg, model, set_, law_);
  }
  Status step(const control::ControllerInput& in, double dt_s,
              control::ControllerOutput& out) noexcept override {
    return law_->step(in, dt_s, out);
  }
  void reset() noexcept override { law_->reset(); }

 private:
  app::ControllerSet set_{};
  control::Controller* law_{nullptr};
};

template <int N>
std::unique_ptr<control::Controller> make_nmpc(const control::ControlModel& model,
                                               const control::NmpcParams& p,
                                               const control::ThrustLimits& lim) {
  auto c = std::make_unique<control::NmpcController<N>>();
  if (c->configure(model, p, lim) != Status::kOk) {
    throw std::runtime_error(
        "controller: NMPC refused the parameters (T, lambdas, weights, "
        "limits)");
  }
  return c;
}

}  // namespace

void apply_model_error(const SilScenario& sc, Eigen::Matrix3d& mass, Eigen::Matrix3d& damping) {
  if (!sc.model_error.any()) {
    return;
  }
  const plant::Matrix6& mrb6 = sc.plant.plant.vessel.rigid_body_mass;
  const Eigen::Vector3i dof{0, 1, 5};
  Eigen::Matrix3d mrb;
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j) {
      mrb(i, j) = mrb6(dof[i], dof[j]);
    }
  }
  mass = mrb + (mass - mrb) / sc.model_error.added_mass_factor;
  mass = 0.5 * (mass + mass.transpose()).eval();  // exactly symmetric (the observer checks)
  damping = damping / sc.model_error.damping_factor;
}

control::ControlModel control_model_for(const SilScenario& sc) {
  if (!sc.model_error.any()) {
    return control_model(sc);
  }
  const app::DpNodeConfig cfg = vessel_node_config(sc);
  Eigen::Matrix3d mass = cfg.model_mass;
  Eigen::Matrix3d damping = cfg.model_damping;
  apply_model_error(sc, mass, damping);
  control::ControlModel m;
  if (m.init(mass, damping) != Status::kOk) {
    throw std::runtime_error("control model with model_error: M not positive definite");
  }
  return m;
}

std::unique_ptr<control::Controller> make_builtin_controller(const SilScenario& sc,
                                                             ControllerKind kind) {
  if (!kind.is_firmware()) {
    throw std::runtime_error(std::string("controller: ") + to_string(kind) +
                             " is not a built-in controller");
  }
  const control::ControlModel model = control_model_for(sc);
  control::ThrustLimits lim;
  lim.max_abs = sc.limits;
  control::NmpcParams p;
  p.horizon_s = sc.horizon_s;
  p.lambda1 = sc.lambda1;
  p.lambda2 = sc.lambda2;
  p.lambda3 = sc.lambda3;
  p.axis_horizon_s = sc.axis_horizon_s;
  // nmpc_constrained without a scenario weight: the weight of nmpc_constrained.json.
  p.output_weight =
      kind != builtin("nmpc_constrained") || sc.has_output_weight
          ? sc.output_weight
          : tools::load_nmpc_config(config_dir() + "/controllers/nmpc_constrained.json")
                .params.output_weight;
  if (uses_taylor_order(kind) && sc.taylor_order != 3) {
    // Orders 2 and 4 are the host's own (DpNode runs N = 3), for the paper's two modes.
    if (kind == builtin("nmpc_paper")) {
      p.mode = control::NmpcMode::kPaper;
    } else if (kind == builtin("nmpc_constrained")) {
      p.mode = control::NmpcMode::kConstrained;
    } else {
      throw std::runtime_error(std::string("controller.taylor_order: ") + to_string(kind) +
                               " runs N = 3 only");
    }
    return sc.taylor_order == 2 ? make_nmpc<2>(model, p, lim) : make_nmpc<4>(model, p, lim);
  }
  // Every other case through the firmware's table, as DpNode sets its controller up; a row's
  // params the scenario does not give are the firmware default's.
  app::DpNodeConfig cfg = vessel_node_config(sc);  // its pid: the package's pid.json
  cfg.controller_kind = kind.firmware;
  cfg.nmpc = p;
  cfg.limits = lim;
  auto c = std::make_unique<TableController>();
  if (c->init(cfg, model) != Status::kOk) {
    throw std::runtime_error(std::string("controller: ") + to_string(kind) +
                             " refused the parameters (nmpc_*: T, lambdas, weights, limits; pid: "
                             "the vessel package's pid.json)");
  }
  return c;
}

}  // namespace dp::sil
