// Thruster layout and allocator settings: plain config structs, validated by
// ThrustAllocator::init(). Values come from a vessel package's thrusters.json and
// allocation.json of a vessel package (firmware/vessel/).
//
// Frames and conventions (Fossen 2021, Sec. 2.1):
//   body frame at the CO: x forward, y starboard; yaw moment N = x Fy - y Fx (positive clockwise
//   seen from above, i.e. bow to starboard).
//   thrust direction angle alpha: from +x towards +y (clockwise seen from above), radians.
//   generalised force tau = [X_N, Y_N, N_Nm] in the body frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "firmware/common/capacity.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/math/planar_frames.hpp"

namespace dp::allocation {

inline constexpr std::size_t kMaxSectors = 2;
/// Two optimisation variables per azimuth thruster (extended-thrust formulation).
inline constexpr std::size_t kMaxVariables = 2 * kMaxThrusters;

enum class ThrusterType : std::uint8_t {
  kTunnel,         ///< fixed direction, bidirectional thrust
  kMainPropeller,  ///< fixed direction (shaft line), ahead/astern thrust (CPP or reversing FPP)
  kAzimuth,        ///< rotatable, unidirectional thrust (min_thrust_N must be 0)
};

/// Thrust directions from start_rad clockwise (increasing angle) to end_rad are forbidden.
struct ForbiddenSector {
  double start_rad{0.0};
  double end_rad{0.0};
};

struct ThrusterConfig {
  ThrusterType type{ThrusterType::kTunnel};
  double x_m{0.0};  ///< position of the thrust point, body frame
  double y_m{0.0};
  /// Fixed thrusters: thrust direction. Azimuths: initial direction.
  double direction_rad{0.0};
  double min_thrust_N{0.0};  ///< negative for reversible thrusters
  double max_thrust_N{0.0};
  double rate_N_per_s{0.0};    ///< thrust rate limit, > 0
  double slew_rad_per_s{0.0};  ///< azimuth slew rate limit, > 0 for azimuths
  /// First-order lag of the drive's thrust response (before the rate limit), >= 0; 0: none.
  /// Not used by the allocation: the thruster monitor's expected response (app/).
  double time_constant_s{0.0};
  double rated_power_W{0.0};  ///< power weight w = P / Tmax^2 (quadratic power proxy)
  std::array<ForbiddenSector, kMaxSectors> sectors{};
  std::size_t sector_count{0};
  /// The units that fail together with this one (issue 13): 0, it fails alone; k in
  /// 1..kMaxThrusters, it fails with every unit of group k (one switchboard, one bus segment).
  /// The consequence analysis' case of this unit loses its whole group.
  std::uint8_t failure_group{0};
};

struct AllocatorConfig {
  std::array<ThrusterConfig, kMaxThrusters> thrusters{};
  std::size_t thruster_count{0};
  /// Control period (rate and slew limits apply per period). In a DpNodeConfig derived from
  /// period_ns: DpNode::init overwrites it (apply_control_period).
  double period_s{0.1};
  /// Row scaling of the demand (paper Table 3 limits): residuals are compared dimensionless.
  Vector3 normalisation{1.0e6, 3.0e5, 7.62e6};
  /// Residual penalty 1/eps per DOF relative to the power term (priority: smaller eps = higher
  /// priority). Default: yaw first (see README.md, "Priority policy").
  Vector3 residual_eps{1.0e-9, 1.0e-9, 1.0e-11};
  int max_iterations{30};
  double attainable_relative_residual{1.0e-6};
  double consequence_relative_residual{1.0e-3};
  double consequence_period_s{1.0};
  /// An azimuth that a period's solve uses below this fraction of its rating keeps its angle
  /// (solved again with its turn fixed), unless holding it costs attainability: a barely used
  /// azimuth would otherwise turn after every small change of the demand. 0: never held.
  /// [0, 1).
  double azimuth_hold_ratio{0.0};
  /// ... nor when holding it costs more than this fraction of the period's power proxy (the
  /// azimuth was doing useful work, small as it was). >= 0.
  double azimuth_hold_power_margin{0.0};
};

}  // namespace dp::allocation
