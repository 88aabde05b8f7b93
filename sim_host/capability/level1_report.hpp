// Level 1 results on disk: one CSV per failure case (level1_<case>.csv), an index of the cases
// (level1_cases.csv, read by sim_host/scripts/capability_plot.py) and summary.md.
#pragma once

#include <string>
#include <vector>

#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/study_inputs.hpp"

namespace dp::capability {

/// "lost bow_tunnel_1" -> "lost_bow_tunnel_1" (letters, digits, '_' only).
std::string case_slug(const std::string& name);

/// Writes the files into `dir` (created). Returns false with `error` set on an I/O failure.
bool write_level1_report(const std::string& dir, const StudyInputs& in, double criterion,
                         const std::vector<Level1Result>& results, std::string& error);

}  // namespace dp::capability
