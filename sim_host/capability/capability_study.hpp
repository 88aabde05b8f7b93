// The capability study file (TOML, format "dp-capability study 1"): which vessel, which
// directions, how the DP-number table's sea is modelled, the Level 1 criterion and the failure
// cases. Schema, conventions and an example: sim_host/capability/README.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/common/capacity.hpp"
#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/environment/wave_spectrum.hpp"

namespace dp::capability {

/// One failure case: the thrusters it removes (none: intact).
struct FailureCase {
  std::string name;                            ///< "intact", "lost <id>", or the group's name
  std::array<bool, kMaxThrusters> excluded{};  ///< by allocator index
  std::vector<std::string> thruster_ids;       ///< the removed ones, for reports
  bool group = false;                          ///< a redundancy group (worst-case failure)
};

struct CapabilityStudy {
  std::string file;
  std::string name;
  std::string vessel_dir;                  ///< the vessel package (absolute or relative to the CWD)
  std::string hydrodynamics_file;          ///< the plant's vessel file (sim_host/data/vessels/...)
  std::vector<double> directions_deg;      ///< environment FROM, relative to the bow, clockwise
  plant::WaveSpectrumParameters spectrum;  ///< type and gamma; Hs and Tp come from the table
  double min_frequency_factor = 0.4;
  double max_frequency_factor = 3.5;
  double max_relative_residual = -1.0;  ///< < 0: the package's consequence_relative_residual
  double resolution = 0.01;             ///< of the continuous DP number
  bool single_thrusters = true;
  /// The vessel package's failure groups (thrusters.json failure_group) are cases too.
  bool package_groups = true;
  struct Group {
    std::string name;
    std::vector<std::string> thrusters;
  };
  std::vector<Group> groups;
  /// [level3] (absent: no Level 3): time-domain runs of the firmware cycle (level3.hpp).
  struct Level3 {
    bool given = false;
    std::string scenario_file;      ///< dp-sim scenario template, resolved
    double duration_s = 900.0;      ///< run length
    double settle_s = 300.0;        ///< the criteria apply from here on
    double failure_time_s = 600.0;  ///< failure cases: the thrusters trip here
    std::vector<std::uint64_t> seeds{1};
    double footprint_radius_m = 5.0;     ///< low-frequency position error, before any failure
    double heading_band_deg = 3.0;       ///< low-frequency heading error, whole window
    double transient_excursion_m = 8.0;  ///< low-frequency position error after the failure
  } level3;
};

/// Reads and checks a study file; paths in it are relative to the file. A wrong file is a
/// LoadError naming the field and the reason (unknown fields are refused).
plant::LoadResult<CapabilityStudy> load_capability_study(const std::string& path);

/// The vessel package's failure groups (thrusters.json failure_group: the units one switchboard
/// or bus segment feeds), the ones the firmware's consequence analysis loses together.
struct PackageGroup {
  std::string name;
  std::vector<std::string> thrusters;
};

/// The failure cases of a study for a layout with these thruster ids (allocator order): intact,
/// then each single thruster (if asked), then each package group ("<name> lost"), then each
/// group of the study. A study group naming an unknown thruster is a LoadError (field
/// failures.group[i].thrusters).
plant::LoadResult<std::vector<FailureCase>> failure_cases(
    const CapabilityStudy& study, const std::vector<std::string>& ids,
    const std::vector<PackageGroup>& package_groups = {});

}  // namespace dp::capability
