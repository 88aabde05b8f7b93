// Everything a capability study reads besides the study file: the vessel package (the
// allocator's layout and limits, exactly as dpfw loads them), the plant's hydrodynamic file (the
// loads) and the thruster ids (thrusters.json, the one layout of firmware and plant).
#pragma once

#include <string>
#include <vector>

#include "firmware/allocation/thruster_config.hpp"
#include "sim_host/capability/capability_study.hpp"
#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::capability {

struct StudyInputs {
  CapabilityStudy study;
  std::string vessel_name;  ///< package.json name
  allocation::AllocatorConfig allocator;
  /// The controller's generalized force limits (controller.json, |X|, |Y|, |N|): what the
  /// firmware's law ever asks of the allocation.
  Vector3 controller_limits = Vector3::Zero();
  plant::VesselModel hydrodynamics;
  std::vector<std::string> thruster_ids;  ///< allocator order
  std::vector<FailureCase> cases;         ///< intact, singles, groups
};

/// Loads the study and what it names; the first error (file, field, reason) is returned.
plant::LoadResult<StudyInputs> load_study_inputs(const std::string& study_path);

}  // namespace dp::capability
