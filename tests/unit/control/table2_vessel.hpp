// The paper's Table 2 / eq. (15) vessel and Table 3 limits, as in
// firmware/config/vessels/paper_ship_76m/control_model.json (tests construct parameters directly so
// they also run in cross builds without a JSON parser; the nmpc-eval test reads the file).
#pragma once

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "firmware/control/control_model.hpp"
#include "firmware/control/nmpc_controller.hpp"

namespace dp::control::test {

inline Matrix3 table2_mass() {
  Matrix3 m;
  m << 5.3122e6, 0.0, 0.0, 0.0, 8.2831e6, 0.0, 0.0, 0.0, 3.7454e9;
  return m;
}

inline Matrix3 table2_damping() {
  Matrix3 d;
  d << 5.0242e4, 0.0, 0.0, 0.0, 2.7229e5, -4.3933e6, 0.0, -4.3933e6, 4.1894e8;
  return d;
}

inline ControlModel table2_model() {
  ControlModel m;
  if (m.init(table2_mass(), table2_damping()) != Status::kOk) {
    std::abort();
  }
  return m;
}

inline ThrustLimits table3_limits() {
  ThrustLimits l;
  l.max_abs = Vector3{1.0e6, 3.0e5, 7.62e6};
  return l;
}

/// Sec. 5: lambda1 = 1, lambda2 = 0.0005, lambda3 = 0.
inline NmpcParams paper_params(double horizon_s, NmpcMode mode = NmpcMode::kPaper) {
  NmpcParams p;
  p.horizon_s = horizon_s;
  p.lambda1 = 1.0;
  p.lambda2 = 0.0005;
  p.lambda3 = 0.0;
  p.mode = mode;
  return p;
}

inline double deg(double d) {
  return d * dp::kRadPerDeg;
}

}  // namespace dp::control::test
