// Right-hand side of the unified 6-DOF model (paper eqs. 1-8; Fossen 2021, Ch. 6):
//   eta_dot = J_Theta(eta) nu
//   M nu_r_dot + D(nu_r) nu_r + mu + G eta = tau_env + tau,  M = M_RB + A(inf)
//   x_dot = A_r x + B_r nu_r,  mu = C_r x + D_r nu_r          (fluid memory, eqs. 6, 14)
// with nu_r = nu - nu_c and nu_c = [R^T v_c; 0] for an irrotational current (eqs. 7-8). The state
// keeps the absolute velocity nu; nu_dot = nu_r_dot + nu_c_dot with nu_c_dot = -omega x nu_c for
// a current constant in NED over a step. Coriolis terms are off, as in the paper.
#pragma once

#include <Eigen/Dense>

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/vessel/fluid_memory.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

// Layout of the integrated state vector.
inline constexpr int kEtaOffset = 0;
inline constexpr int kNuOffset = 6;
inline constexpr int kMemoryOffset = 12;

// Inputs held over one RK4 stage.
struct StageInputs {
  Vector6 tau_N = Vector6::Zero();  // thrusters + external + wave loads at this stage
  Vector3 current_ned_m_s = Vector3::Zero();
  Vector3 wind_ned_m_s = Vector3::Zero();  // at 10 m, air velocity (where it blows TO)
  // Off when no wind is configured: the air drag of a hull drifting through still air (below
  // 0.1 kN at 0.5 m/s) is then neglected, so "current only" really is current only.
  bool wind_loads = true;
  // Two-time-scale viscous loads (PlantConfig::low_frequency_viscous_loads): the quadratic
  // damping and the wind see the low-frequency velocity only, the linear damping the
  // low-frequency velocity plus the high-passed wave-frequency velocity (surge, sway, yaw).
  bool low_frequency_viscous = false;
  Vector3 lf_velocity_body = Vector3::Zero();  // [u v r] of the low-frequency pose, LF body axes
  Vector3 lf_current_body = Vector3::Zero();   // R(psi_LF)^T v_c, [u v 0]
  Vector3 lf_wind_body = Vector3::Zero();      // R(psi_LF)^T v_wind at 10 m, [u v 0]
  Vector3 lowpass_nu = Vector3::Zero();        // low-passed [u v r] of the body velocity
};

// Forces that make up the right-hand side, for output and tests.
struct DynamicsTerms {
  Vector6 nu_r = Vector6::Zero();
  Vector6 memory_N = Vector6::Zero();
  Vector6 damping_N = Vector6::Zero();
  Vector6 restoring_N = Vector6::Zero();
  Vector6 wind_N = Vector6::Zero();
};

class VesselDynamics {
 public:
  explicit VesselDynamics(const VesselModel& model);

  int state_size() const { return kMemoryOffset + memory_.state_size(); }
  const FluidMemory& memory() const { return memory_; }
  const Matrix6& mass() const { return mass_; }

  // ds = f(s, inputs). Throws SingularAttitudeError at theta = +-90 deg.
  void derivative(const Eigen::VectorXd& s, const StageInputs& in, Eigen::VectorXd& ds,
                  DynamicsTerms* terms = nullptr) const;

  // D(nu_r) nu_r: linear damping plus surge X_|u|u and sway/yaw cross-flow drag.
  Vector6 damping_force(const Vector6& nu_r) const;
  // The nonlinear part alone (surge X_|u|u, sway/yaw cross-flow drag).
  Vector6 quadratic_damping_force(const Vector6& nu_r) const;
  // G eta using heave, roll and pitch only (the linearised restoring of eq. 1).
  Vector6 restoring_force(const Vector6& eta) const;

 private:
  Matrix6 mass_;
  Matrix6 mass_inverse_;
  Matrix6 linear_damping_;
  Matrix6 restoring_;
  double surge_quadratic_;
  std::vector<double> strip_x_m_;  // cross-flow strip centres
  double strip_coefficient_;       // 0.5 rho T Cd dx
  WindLoadModel wind_;
  FluidMemory memory_;
};

}  // namespace dp::plant
