#include "sim_host/sil/controller_factory.hpp"

#include <cstdlib>
#include <stdexcept>

#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"
#include "sim_host/tools/control_config.hpp"

namespace dp::sil {

std::string config_dir() {
  if (const char* d = std::getenv("DP_SIL_CONFIG_DIR"); d != nullptr && *d != '\0') return d;
  return DP_SIL_FIRMWARE_CONFIG_DIR;
}

control::ControlModel control_model() {
  const auto v = tools::load_vessel(config_dir() + "/vessels/northern_clipper_3dof.json");
  control::ControlModel m;
  if (m.init(v.mass, v.damping) != Status::kOk) {
    throw std::runtime_error("control model: M not positive definite or not finite");
  }
  return m;
}

namespace {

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
  if (!sc.model_error.any()) return;
  const plant::Matrix6& mrb6 = sc.plant.plant.vessel.rigid_body_mass;
  const Eigen::Index dof[3] = {0, 1, 5};
  Eigen::Matrix3d mrb;
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j) mrb(i, j) = mrb6(dof[i], dof[j]);
  }
  mass = mrb + (mass - mrb) / sc.model_error.added_mass_factor;
  mass = 0.5 * (mass + mass.transpose()).eval();  // exactly symmetric (the observer checks)
  damping = damping / sc.model_error.damping_factor;
}

control::ControlModel control_model_for(const SilScenario& sc) {
  if (!sc.model_error.any()) return control_model();
  const auto v = tools::load_vessel(config_dir() + "/vessels/northern_clipper_3dof.json");
  Eigen::Matrix3d mass = v.mass;
  Eigen::Matrix3d damping = v.damping;
  apply_model_error(sc, mass, damping);
  control::ControlModel m;
  if (m.init(mass, damping) != Status::kOk) {
    throw std::runtime_error("control model with model_error: M not positive definite");
  }
  return m;
}

std::unique_ptr<control::Controller> make_builtin_controller(const SilScenario& sc,
                                                             ControllerKind kind) {
  const control::ControlModel model = control_model_for(sc);
  control::ThrustLimits lim;
  lim.max_abs = sc.limits;
  if (kind == ControllerKind::kPid) {
    const auto p = tools::load_pid_config(config_dir() + "/controllers/pid_baseline.json");
    auto c = std::make_unique<control::PidController>();
    if (c->configure(model, p, lim) != Status::kOk) {
      throw std::runtime_error("controller: PID refused pid_baseline.json");
    }
    return c;
  }
  control::NmpcParams p;
  p.horizon_s = sc.horizon_s;
  p.lambda1 = sc.lambda1;
  p.lambda2 = sc.lambda2;
  p.lambda3 = sc.lambda3;
  p.axis_horizon_s = sc.axis_horizon_s;
  if (kind == ControllerKind::kNmpcPaper) {
    p.mode = control::NmpcMode::kPaper;
    p.output_weight = sc.output_weight;
  } else if (kind == ControllerKind::kNmpcConstrained) {
    p.mode = control::NmpcMode::kConstrained;
    p.output_weight =
        sc.has_output_weight
            ? sc.output_weight
            : tools::load_nmpc_config(config_dir() + "/controllers/nmpc_constrained.json")
                  .params.output_weight;
  } else {
    throw std::runtime_error(std::string("controller: ") + to_string(kind) +
                             " is not a built-in controller");
  }
  switch (sc.taylor_order) {
    case 2:
      return make_nmpc<2>(model, p, lim);
    case 4:
      return make_nmpc<4>(model, p, lim);
    default:
      return make_nmpc<3>(model, p, lim);
  }
}

}  // namespace dp::sil
