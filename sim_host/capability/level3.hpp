// Level 3 ("DynCap"-style) capability: for one failure case, direction and seed, the highest DP
// number whose environment the firmware's whole cycle (DpNode: observer, controller, allocation,
// as dp-sim's dpnode backend runs it) holds against the 6-DOF plant within the study's
// criteria, by bisection on the integer DP number. Failure cases trip their thrusters mid-run
// (the fault timeline's `trip`), so the transient is part of the verdict.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/capability/study_inputs.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::capability {

/// One (case, direction, seed): the unit of a campaign (campaign.hpp).
struct Level3Job {
  std::size_t id = 0;
  std::size_t case_index = 0;  ///< into StudyInputs::cases
  double direction_deg = 0.0;
  std::uint64_t seed = 1;
};

/// One run at one DP number.
struct Level3Trial {
  int dp_number = 0;
  bool pass = false;
  bool stayed_in_dp = true;       ///< DpNode's mode never left DP / DP degraded
  double footprint_m = 0.0;       ///< max LF position error, settle .. failure (or end)
  double heading_deg = 0.0;       ///< max LF heading error, settle .. end
  double transient_m = 0.0;       ///< max LF position error, failure .. end (failure cases)
  double peak_utilisation = 0.0;  ///< max |actual thrust| / limit, settle .. end
  double wall_s = 0.0;
};

struct Level3Result {
  Level3Job job;
  int level1_number = 0;      ///< the static number of this case and direction (the search's top)
  int dp_number = 0;          ///< highest number passed (0: none of those tried)
  bool above_level1 = false;  ///< passed level1_number + 1 (a dynamic capability above the static)
  Level3Trial at;             ///< the trial at dp_number (zeros if 0)
  std::vector<Level3Trial> trials;  ///< in the order run
  double simulated_s = 0.0;
  double wall_s = 0.0;
};

class Level3Analysis {
 public:
  /// Loads the study's Level 3 template (refused: LoadError). The template's vessel must be the
  /// study's.
  static plant::LoadResult<Level3Analysis> create(const StudyInputs& in);

  /// One run: the template with the DP number's environment from the job's direction, the job's
  /// seed and the case's thrusters tripped at failure_time_s. Throws std::runtime_error on a
  /// plant or configuration error.
  Level3Trial trial(const Level3Job& job, int dp_number) const;
  /// Bisection over 1 .. min(level1_number + 1, 11): about log2(level1_number + 2) runs.
  Level3Result run(const Level3Job& job, int level1_number) const;

 private:
  Level3Analysis() = default;
  const StudyInputs* in_ = nullptr;
  sil::SilScenario base_;
};

}  // namespace dp::capability
