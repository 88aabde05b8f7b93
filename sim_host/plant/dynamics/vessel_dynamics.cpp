#include "sim_host/plant/dynamics/vessel_dynamics.hpp"

#include <cmath>

#include "sim_host/plant/environment/wind_field.hpp"
#include "sim_host/plant/kinematics/euler_kinematics.hpp"

namespace dp::plant {

VesselDynamics::VesselDynamics(const VesselModel& m)
    : mass_(m.mass()),
      mass_inverse_(m.mass().inverse()),
      linear_damping_(m.linear_damping),
      restoring_(m.restoring),
      surge_quadratic_(m.surge_quadratic_damping_kg_m),
      strip_coefficient_(0.0),
      wind_(m.wind),
      memory_(m.fluid_memory) {
  const int n = m.cross_flow.strips;
  const double dx = m.length_m / n;
  for (int k = 0; k < n; ++k) {
    strip_x_m_.push_back(-0.5 * m.length_m + (k + 0.5) * dx);
  }
  strip_coefficient_ =
      0.5 * m.water_density_kg_m3 * m.draught_m * m.cross_flow.drag_coefficient * dx;
}

Vector6 VesselDynamics::damping_force(const Vector6& nu_r) const {
  return linear_damping_ * nu_r + quadratic_damping_force(nu_r);
}

Vector6 VesselDynamics::quadratic_damping_force(const Vector6& nu_r) const {
  Vector6 d = Vector6::Zero();
  d[kSurge] += surge_quadratic_ * std::abs(nu_r[kSurge]) * nu_r[kSurge];
  // Cross-flow drag by strip theory (Fossen 2021, Sec. 6.4.3; MSS crossFlowDrag.m).
  double y = 0.0, n = 0.0;
  for (const double x : strip_x_m_) {
    const double vx = nu_r[kSway] + x * nu_r[kYaw];
    const double q = strip_coefficient_ * std::abs(vx) * vx;
    y += q;
    n += x * q;
  }
  d[kSway] += y;
  d[kYaw] += n;
  return d;
}

Vector6 VesselDynamics::restoring_force(const Vector6& eta) const {
  Vector6 e = Vector6::Zero();
  e[kHeave] = eta[kHeave];
  e[kRoll] = eta[kRoll];
  e[kPitch] = eta[kPitch];
  return restoring_ * e;
}

void VesselDynamics::derivative(const Eigen::VectorXd& s, const StageInputs& in,
                                Eigen::VectorXd& ds, DynamicsTerms* terms) const {
  const Vector6 eta = s.segment<6>(kEtaOffset);
  const Vector6 nu = s.segment<6>(kNuOffset);
  const Vector3 rpy = eta.tail<3>();
  const Matrix3 r = rotation_zyx(rpy);
  const Matrix3 t = attitude_transform_zyx(rpy);

  const Vector3 current_body = r.transpose() * in.current_ned_m_s;
  Vector6 nu_r = nu;
  nu_r.head<3>() -= current_body;

  Vector6 mu;
  memory_.evaluate(s.data() + kMemoryOffset, nu_r, mu, ds.data() + kMemoryOffset);

  // Wind acts on the hull above water: air velocity relative to the hull (not to the water).
  Vector3 air_body = r.transpose() * in.wind_ned_m_s - nu.head<3>();
  Vector6 damping;
  if (in.low_frequency_viscous) {
    // Two-time-scale superposition (Fossen 2021, Ch. 10, LF + WF motion; Sorensen 2011,
    // process-plant model): the viscous loads (quadratic damping, cross-flow drag, wind) act on
    // the low-frequency motion; the wave-frequency motion is linear and sees only the linear
    // damping and the fluid memory.
    // Horizontal DOFs: nu_LF from the low-frequency pose (zero mean in station keeping) plus the
    // high-passed body velocity nu - LP(nu) (zero mean), so that products of roll/pitch with
    // heave velocity (the body-axis mean of nu) do not produce a mean damping force.
    Vector6 nu_r_lf = Vector6::Zero();
    nu_r_lf[kSurge] = in.lf_velocity_body[0] - in.lf_current_body[0];
    nu_r_lf[kSway] = in.lf_velocity_body[1] - in.lf_current_body[1];
    nu_r_lf[kYaw] = in.lf_velocity_body[2];
    Vector6 nu_lin = nu_r;
    nu_lin[kSurge] = nu[kSurge] - in.lowpass_nu[0] + nu_r_lf[kSurge];
    nu_lin[kSway] = nu[kSway] - in.lowpass_nu[1] + nu_r_lf[kSway];
    nu_lin[kYaw] = nu[kYaw] - in.lowpass_nu[2] + nu_r_lf[kYaw];
    damping = linear_damping_ * nu_lin + quadratic_damping_force(nu_r_lf);
    air_body = in.lf_wind_body;
    air_body[0] -= in.lf_velocity_body[0];
    air_body[1] -= in.lf_velocity_body[1];
    air_body[2] = 0.0;
  } else {
    damping = damping_force(nu_r);
  }
  const Vector6 wind =
      in.wind_loads ? blendermann_wind_loads(wind_, air_body) : Vector6::Zero().eval();
  const Vector6 restoring = restoring_force(eta);

  const Vector6 nu_r_dot = mass_inverse_ * (in.tau_N + wind - damping - mu - restoring);
  ds.segment<3>(kEtaOffset) = r * nu.head<3>();
  ds.segment<3>(kEtaOffset + 3) = t * nu.tail<3>();
  ds.segment<6>(kNuOffset) = nu_r_dot;
  ds.segment<3>(kNuOffset) -= nu.tail<3>().cross(current_body);
  if (terms != nullptr) {
    terms->nu_r = nu_r;
    terms->memory_N = mu;
    terms->damping_N = damping;
    terms->restoring_N = restoring;
    terms->wind_N = wind;
  }
}

}  // namespace dp::plant
