#include "sim_host/capability/study_inputs.hpp"

#include <memory>
#include <utility>

#include "firmware/app/dp_node.hpp"
#include "firmware/vessel/vessel_package.hpp"
#include "sim_host/plant/io/toml_fields.hpp"
#include "sim_host/plant/thrusters/thruster_loader.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace dp::capability {

plant::LoadResult<StudyInputs> load_study_inputs(const std::string& study_path) {
  auto study = load_capability_study(study_path);
  if (!study.ok()) {
    return study.error();
  }
  StudyInputs in;
  in.study = std::move(study).value();

  auto node = std::make_unique<app::DpNodeConfig>();
  if (app::default_node_settings(*node) != Status::kOk) {
    return plant::io::refusal_in_file(in.study.file, "vessel",
                                      "the firmware's default settings are invalid");
  }
  vessel::VesselIdentity id;
  vessel::PackageError err{};
  if (vessel::load_vessel_package(in.study.vessel_dir.c_str(), *node, id, err) != Status::kOk) {
    return plant::io::refusal_in_file(in.study.file, "vessel", std::string(err.data()));
  }
  app::apply_control_period(*node);
  in.allocator = node->allocator;
  in.controller_limits = node->limits.max_abs;
  in.vessel_name = id.name.data();

  auto hydro = plant::load_vessel(in.study.hydrodynamics_file);
  if (!hydro.ok()) {
    return plant::io::refusal_in_file(in.study.file, "hydrodynamics", hydro.error().message());
  }
  in.hydrodynamics = std::move(hydro).value();

  auto thrusters = plant::load_thrusters(in.study.vessel_dir + "/thrusters.json");
  if (!thrusters.ok()) {
    return thrusters.error();
  }
  for (const auto& t : thrusters.value()) {
    in.thruster_ids.push_back(t.id);
  }
  if (in.thruster_ids.size() != in.allocator.thruster_count) {
    return plant::io::refusal_in_file(
        in.study.file, "vessel",
        "thrusters.json lists " + std::to_string(in.thruster_ids.size()) +
            " thrusters, the allocator has " + std::to_string(in.allocator.thruster_count));
  }
  // The package's failure groups (one source with the firmware's consequence analysis).
  std::vector<PackageGroup> groups(id.failure_group_count);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    groups[g].name = id.failure_group_names[g].data();
  }
  for (std::size_t k = 0; k < in.thruster_ids.size(); ++k) {
    const std::uint8_t g = in.allocator.thrusters[k].failure_group;
    if (g > 0U && g <= groups.size()) {
      groups[g - 1U].thrusters.push_back(in.thruster_ids[k]);
    }
  }
  auto cases = failure_cases(in.study, in.thruster_ids, groups);
  if (!cases.ok()) {
    return cases.error();
  }
  in.cases = std::move(cases).value();
  return in;
}

}  // namespace dp::capability
