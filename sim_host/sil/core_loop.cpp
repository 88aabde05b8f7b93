#include "sim_host/sil/core_loop.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "firmware/allocation/allocator.hpp"
#include "firmware/app/dp_node.hpp"
#include "firmware/app/setpoint_reference.hpp"
#include "sim_host/plant/plant.hpp"
#include "sim_host/sil/controller_factory.hpp"

namespace dp::sil {
namespace {

Eigen::Vector3d horizontal(const plant::Vector6& v) {
  return {v[0], v[1], v[5]};
}

}  // namespace

RunRecord run_core(const SilScenario& sc, ControllerKind kind, control::Controller* external,
                   RunInfo& info, const Progress& progress) {
  info.backend = "core";
  info.estimate =
      "oracle: plant truth for eta, nu, mu (fluid memory) and tau_env (wind + wave "
      "drift + current through the control model's damping); first-order wave "
      "motion is in the truth fed back";
  info.controller = kind;
  if (!sc.faults.empty()) {
    throw std::runtime_error(
        "faults: the core backend feeds the controller the plant's truth, not its sensors and "
        "drives; run fault timelines on --backend dpnode");
  }

  std::unique_ptr<control::Controller> builtin;
  control::Controller* ctl = external;
  if (ctl == nullptr) {
    builtin = make_builtin_controller(sc, kind);
    ctl = builtin.get();
  }
  const control::ControlModel model = control_model(sc);

  allocation::AllocatorConfig acfg = vessel_node_config(sc).allocator;
  acfg.period_s = sc.control_period_s;
  allocation::ThrustAllocator alloc;
  if (alloc.init(acfg) != Status::kOk) {
    throw std::runtime_error("allocation: init refused");
  }

  plant::Plant pl(sc.plant.plant);
  const std::size_t n_thr = pl.thruster_count();
  if (n_thr != acfg.thruster_count) {
    throw std::runtime_error("thruster layouts differ: plant " + std::to_string(n_thr) +
                             ", allocator " + std::to_string(acfg.thruster_count));
  }

  // The firmware's one reference model (DpNode's SetpointReference, its configured tuning), so
  // the controller sees the same eta_d and eta_d_dot on both backends.
  app::DpNodeConfig node_cfg = vessel_node_config(sc);
  node_cfg.setpoint.raw_step = sc.setpoint_mode == SetpointMode::kRawStep;
  app::SetpointReference reference;
  if (reference.init(node_cfg.setpoint, sc.control_period_s) != Status::kOk) {
    throw std::runtime_error("setpoint reference: init refused (setpoint_* settings, period)");
  }
  reference.reset(sc.start);

  RunRecord rec;
  for (std::size_t k = 0; k < n_thr; ++k) {
    rec.thruster_names.push_back(pl.thruster(k).spec().id);
  }
  const auto steps = static_cast<long>(std::floor(sc.duration_s / sc.control_period_s + 1e-9));
  const auto reserve = static_cast<std::size_t>(steps + 1);
  rec.time_s.reserve(reserve);

  const Eigen::Matrix3d& damping = model.damping();
  std::vector<plant::ThrusterDemand> demands(n_thr);
  allocation::AllocationOutput aout;
  Eigen::Vector3d demand = Eigen::Vector3d::Zero();  // demand filter state
  bool was_engaged = false;
  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * sc.control_period_s;
    const plant::VesselTruth& tr = pl.truth();
    const bool engaged = t + 1e-9 >= sc.engage_time_s;

    control::ControllerInput in;
    in.eta = horizontal(tr.eta);
    in.nu = horizontal(tr.nu);
    if (engaged) {
      // Engage as DpNode does: the model starts at rest at the present position, then tracks
      // the target from the same cycle.
      if (!was_engaged) {
        reference.reset(in.eta);
      }
      reference.set_target(sc.target);
      in.eta_d = reference.step();
      in.eta_d_dot = reference.velocity();
    } else {
      in.eta_d = sc.start;
    }
    was_engaged = engaged;
    in.mu_hat = horizontal(tr.memory_N);
    const Eigen::Vector3d nu_r = horizontal(tr.nu_r);
    in.tau_env_hat =
        horizontal(tr.tau_wind_N) + horizontal(tr.tau_wave_drift_N) + damping * (in.nu - nu_r);

    control::ControllerOutput out;
    double compute_ns = 0.0;
    if (engaged) {
      const auto c0 = std::chrono::steady_clock::now();
      const Status st = ctl->step(in, sc.control_period_s, out);
      const auto c1 = std::chrono::steady_clock::now();
      compute_ns = static_cast<double>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(c1 - c0).count());
      if (st != Status::kOk) {
        ++info.failed_controller_steps;
      }
    }
    // The firmware's demand filter (DpNode) when the scenario's controller has one (the
    // firmware default): the same first-order low-pass per axis, built-in controllers only.
    if (external == nullptr) {
      for (Eigen::Index i = 0; i < 3; ++i) {
        const double tc = sc.demand_filter_time_constant_s[i];
        const double a =
            engaged ? (tc > 0.0 ? sc.control_period_s / (tc + sc.control_period_s) : 1.0) : 1.0;
        demand[i] += a * (out.tau[i] - demand[i]);
      }
      out.tau = demand;
    }
    if (alloc.step(out.tau, aout) != Status::kOk) {
      ++info.failed_controller_steps;
    }
    if (!aout.attainable) {
      ++info.allocator_unattainable_steps;
    }

    rec.time_s.push_back(t);
    rec.eta_true.push_back(in.eta);
    rec.eta_est.push_back(in.eta);
    rec.setpoint.push_back(in.eta_d);
    rec.tau_cmd.push_back(out.tau);
    rec.tau_alloc.push_back(aout.achieved);
    rec.tau_plant.push_back(horizontal(tr.tau_thrusters_N));
    rec.tau_wind.push_back(horizontal(tr.tau_wind_N));
    rec.tau_wave1.push_back(horizontal(tr.tau_wave_first_order_N));
    rec.tau_drift.push_back(horizontal(tr.tau_wave_drift_N));
    std::vector<double> thrust(n_thr), dir(n_thr);
    for (std::size_t i = 0; i < n_thr; ++i) {
      thrust[i] = aout.commands[i].thrust_N;
      dir[i] = aout.commands[i].direction_rad;
      demands[i] = {thrust[i], dir[i]};
    }
    rec.thruster_thrust_N.push_back(std::move(thrust));
    rec.thruster_direction_rad.push_back(std::move(dir));
    rec.saturated.push_back(out.saturated ? 1 : 0);
    rec.mode.push_back(engaged ? 1 : 0);
    rec.alarms.push_back(0U);
    rec.compute_ns.push_back(compute_ns);

    if (k == steps) {
      break;
    }
    if (!pl.set_thruster_demands(demands)) {
      throw std::runtime_error("plant: demand size");
    }
    const plant::StepResult r = pl.step(sc.control_period_s);
    if (!r.ok) {
      throw std::runtime_error("plant: " + r.error);
    }
    if (progress && !progress(t + sc.control_period_s)) {
      throw std::runtime_error("aborted");
    }
  }
  info.engaged_at_s = sc.engage_time_s;
  info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rec;
}

}  // namespace dp::sil
