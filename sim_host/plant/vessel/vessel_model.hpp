// The vessel's hydrodynamic data as loaded from a vessel file (see sim_host/data/vessels/):
// the matrices of the unified model M nu_r_dot + D(nu_r) nu_r + mu + G eta = tau_env + tau
// (paper eqs. 1-8; Fossen 2021, Ch. 6), the fluid-memory realisations (paper eqs. 6, 14),
// wave-load tables and the wind-load particulars.
#pragma once

#include <string>
#include <vector>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

// One coupled DOF pair of the fluid memory: mu_i += C x + D nu_r_j, x_dot = A x + B nu_r_j.
struct FluidMemoryPair {
  int output_dof = 0;  // i, 0-based
  int input_dof = 0;   // j, 0-based
  Eigen::MatrixXd a;   // 1/s
  Eigen::VectorXd b;
  Eigen::VectorXd c;  // damping units (N s/m, N s, N m s)
  double d = 0.0;
};

// Complex table H[dof][frequency][heading] stored as real and imaginary parts, so that
// interpolation avoids phase unwrapping (as MSS waveForceRAO.m does).
struct WaveForceTable {
  std::vector<double> frequencies_rad_s;
  std::vector<double> headings_rad;  // propagation relative to the bow, 0 following sea
  std::vector<double> re;            // N/m or N m/m
  std::vector<double> im;
  std::size_t index(int dof, std::size_t f, std::size_t h) const {
    return (static_cast<std::size_t>(dof) * frequencies_rad_s.size() + f) * headings_rad.size() + h;
  }
};

struct WaveDriftTable {
  std::vector<double> frequencies_rad_s;
  std::vector<double> headings_rad;
  std::vector<double> coefficients;  // N/m^2 or N m/m^2, [dof][frequency][heading]
  std::size_t index(int dof, std::size_t f, std::size_t h) const {
    return (static_cast<std::size_t>(dof) * frequencies_rad_s.size() + f) * headings_rad.size() + h;
  }
};

// Blendermann (1994) wind-load model (Fossen 2021, Sec. 10.1.2; MSS blendermann94.m).
struct WindLoadModel {
  double frontal_area_m2 = 0.0;
  double lateral_area_m2 = 0.0;
  double lateral_centroid_height_m = 0.0;  // s_H: above the waterline
  double lateral_centroid_x_m = 0.0;       // s_L: ahead of the CO
  double length_overall_m = 0.0;
  double air_density_kg_m3 = 1.224;
  double cd_transverse = 0.0;
  double cd_longitudinal_bow = 0.0;
  double cd_longitudinal_stern = 0.0;
  double delta = 0.0;
  double kappa = 0.0;
};

// Cross-flow drag over the hull length for sway and yaw (Fossen 2021, Sec. 6.4.3).
struct CrossFlowDrag {
  double drag_coefficient = 0.0;
  int strips = 20;
};

struct VesselModel {
  std::string name;
  std::string file;
  double length_m = 0.0;
  double beam_m = 0.0;
  double draught_m = 0.0;
  double water_density_kg_m3 = 1025.0;
  double gravity_m_s2 = 9.81;
  double mass_kg = 0.0;
  Matrix6 rigid_body_mass = Matrix6::Zero();      // M_RB about the CO
  Matrix6 added_mass_infinite = Matrix6::Zero();  // A(inf)
  Matrix6 linear_damping = Matrix6::Zero();
  Matrix6 restoring = Matrix6::Zero();        // G (linearised)
  double surge_quadratic_damping_kg_m = 0.0;  // X_|u|u
  CrossFlowDrag cross_flow;
  std::vector<FluidMemoryPair> fluid_memory;
  WaveForceTable wave_force;
  WaveDriftTable wave_drift;
  WindLoadModel wind;

  Matrix6 mass() const { return rigid_body_mass + added_mass_infinite; }
};

}  // namespace dp::plant
