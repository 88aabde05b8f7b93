// DNV-ST-0111 Level 1 capability: per direction of the co-linear environment (relative to the
// bow), the highest DP number whose mean loads (the plant's own models: mean_loads.hpp) the
// thrusters can balance in steady state, with the firmware's allocator and limits
// (ThrustAllocator::steady_state) and a failure case's thrusters removed.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "firmware/allocation/allocator.hpp"
#include "sim_host/capability/capability_study.hpp"
#include "sim_host/capability/dp_number_table.hpp"
#include "sim_host/plant/environment/mean_loads.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::capability {

struct Level1Point {
  double direction_deg = 0.0;         ///< environment FROM, relative to the bow, clockwise
  int dp_number = 0;                  ///< highest integer number balanced, every lower one too
  double dp_number_continuous = 0.0;  ///< bisection in [dp_number, dp_number + 1] (11: 11)
  bool monotone = true;       ///< false: a higher integer number balances after one that does not
  DpEnvironment environment;  ///< at dp_number
  Vector3 demand_N = Vector3::Zero();  ///< thrust to balance the mean loads at dp_number
  std::array<double, kMaxThrusters> utilisation{};  ///< |T| / limit in T's sign, at dp_number
  double max_utilisation = 0.0;
  double relative_residual = 0.0;  ///< of the steady-state allocation at dp_number
  /// The same search with the demand also inside the controller's generalized force limits
  /// (the box the firmware's law never leaves; 0 limits given: equal to dp_number).
  int dp_number_within_limits = 0;
  double dp_number_within_limits_continuous = 0.0;
};

struct Level1Result {
  FailureCase failure;
  std::vector<Level1Point> points;  ///< one per study direction, in order
};

class Level1Analysis {
 public:
  /// The allocator config must pass ThrustAllocator::init (false from ok() otherwise).
  Level1Analysis(plant::VesselModel hydrodynamics, const allocation::AllocatorConfig& allocator,
                 CapabilityStudy study, const Vector3& controller_limits = Vector3::Zero());
  bool ok() const { return ok_; }

  /// The mean loads of DP number `dp_number` (real: interpolated) from `direction_deg`, body
  /// axes, heading 0. O(kMeanDriftSteps).
  plant::MeanLoads loads(double dp_number, double direction_deg) const;
  /// The thrust that balances them: -(X, Y, N) of loads(). O(kMeanDriftSteps).
  Vector3 demand(double dp_number, double direction_deg) const;
  /// Whether the layout less `failure` holds `demand` in steady state (relative residual below
  /// the study's or the package's criterion). O(allocator steady state).
  bool balanced(const Vector3& demand, const FailureCase& failure) const;
  /// The steady-state allocation of `demand` with the lowest residual over the starts: the
  /// azimuths' initial angles, then all azimuths at 0, 30, ..., 330 deg (the allocator's
  /// refinement is local: with 4 starts the MSS vessel's one-azimuth cases showed numbers that
  /// balanced above one that did not; none with 8). Stops at the first start that balances.
  /// O(13 steady states).
  allocation::SteadyStateAllocation best_allocation(const Vector3& demand,
                                                    const FailureCase& failure) const;
  /// The search of one direction with a predicate on the demand: the highest integer number
  /// (every lower one true) and the continuous number. O(kMaxDpNumber + log2(1 / resolution)).
  template <class Held>
  void search(double direction_deg, Held held, int& number, double& continuous,
              bool& monotone) const;
  /// One direction: O(kMaxDpNumber + log2(1 / resolution)) loads and solves.
  Level1Point evaluate(const FailureCase& failure, double direction_deg) const;
  /// Every direction of the study for one case.
  Level1Result run(const FailureCase& failure) const;

  double criterion() const { return criterion_; }
  const allocation::ThrustAllocator& allocator() const { return allocator_; }

 private:
  plant::VesselModel hydro_;
  allocation::ThrustAllocator allocator_;
  CapabilityStudy study_;
  Vector3 limits_ = Vector3::Zero();
  double criterion_ = 1e-3;
  bool ok_ = false;
};

}  // namespace dp::capability
