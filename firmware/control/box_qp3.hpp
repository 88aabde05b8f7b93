// Exact minimiser of a strictly convex quadratic in 3 variables over a box:
//   minimise 0.5 u^T H u + g^T u   subject to  lo <= u <= hi.
// Active-set enumeration: each variable is free, at its lower or at its upper bound (3^3 = 27
// faces). The optimum lies in the relative interior of one face, where it is the unconstrained
// minimiser over that face's affine hull; enumerating all faces, keeping the feasible candidates
// and taking the lowest cost is therefore exact, bounded in time and allocation-free. Faster in
// the usual cases without losing exactness: the unconstrained minimiser first, then the face of
// the bounds it violates, and every candidate that satisfies the KKT conditions (for a strictly
// convex quadratic the unique minimiser) ends the search.
#pragma once

#include <cstdint>

#include "firmware/control/frames.hpp"
#include "hal/base/status.hpp"

namespace dp::control {

struct BoxQp3Result {
  Vector3 u{Vector3::Zero()};
  double cost{0.0};             ///< 0.5 u^T H u + g^T u at the optimum
  std::uint8_t active_mask{0};  ///< bit i set: variable i is at a bound
};

/// H must be symmetric positive definite and lo <= hi (componentwise); otherwise
/// kInvalidArgument and result unchanged. O(27) small solves at most (constant time); one or two
/// when the unconstrained minimiser is inside the box or its violated bounds are the active set.
[[nodiscard]] Status solve_box_qp3(const Matrix3& hessian, const Vector3& gradient,
                                   const Vector3& lower, const Vector3& upper,
                                   BoxQp3Result& result) noexcept;

}  // namespace dp::control
