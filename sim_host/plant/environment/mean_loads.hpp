// Mean environmental loads on the hull at rest, from the plant's own models: what a static
// (DNV-ST-0111 Level 1) capability analysis balances against the thrusters, so that it and the
// time-domain plant see the same loads.
//   wind:    blendermann_wind_loads (wind_field.hpp) at the mean speed, hull at rest;
//   drift:   E[sum a_i^2 D(w_i, beta)] = int 2 S(w) D(w, beta) dw over the plant's band
//            [min_frequency_factor w_p, max_frequency_factor w_p], long-crested, the vessel
//            file's drift table read as wave_field.cpp reads it (table_interpolation.hpp);
//   current: -(D(nu_r) nu_r + K(0) nu_r), nu_r = [-R^T v_c; 0] (VesselDynamics::damping_force,
//            and the fluid memory's zero-frequency gain K(0) = D_r - C_r A_r^-1 B_r).
// All in body axes at the CO, N and N m, 6-DOF; heading 0 means NED == body in the horizontal.
#pragma once

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/environment/current_field.hpp"
#include "sim_host/plant/environment/wave_field.hpp"
#include "sim_host/plant/environment/wind_field.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

struct MeanLoads {
  Vector6 wind_N = Vector6::Zero();
  Vector6 drift_N = Vector6::Zero();
  Vector6 current_N = Vector6::Zero();
  Vector6 total() const { return wind_N + drift_N + current_N; }
};

// Frequency steps of the drift integral (trapezoid): converged to < 0.1 % for the vessel files'
// tables (tests/unit/plant/mean_loads_test.cpp).
inline constexpr int kMeanDriftSteps = 2000;

// Mean wind load, wind at 10 m with mean speed `speed_m_s` coming FROM `from_rad` (NED), hull at
// rest with heading `heading_rad`. O(1).
Vector6 mean_wind_load(const VesselModel& vessel, double speed_m_s, double from_rad,
                       double heading_rad);

// Mean second-order drift of a long-crested sea (spreading ignored) at heading `heading_rad`.
// Zero for no spectrum, Hs <= 0, or a drift table whose heading count differs from the force
// RAO's (as the plant then applies none). O(kMeanDriftSteps * log(table)).
Vector6 mean_drift_load(const VesselModel& vessel, const SeaState& sea, double heading_rad);

// Current load on the hull at rest: the current flows TO `to_rad` at `speed_m_s`. O(strips +
// memory pairs * order^3).
Vector6 mean_current_load(const VesselModel& vessel, double speed_m_s, double to_rad,
                          double heading_rad);

// The three for the plant's environment (the mean wind speed; gusts, the current's variation and
// the drift's slow variation have zero mean by construction or are ignored). O(as above).
MeanLoads mean_environment_loads(const VesselModel& vessel, const WindConditions& wind,
                                 const SeaState& sea, const CurrentConditions& current,
                                 double heading_rad);

}  // namespace dp::plant
