// Default estimator config for the paper's 76.2 m vessel, built from
// firmware/config/estimation_paper_vessel.json (constexpr header generated at configure time by
// firmware/allocation/DpJsonHeader.cmake; every value's source is in the data file).
#pragma once

#include "firmware/estimation/estimator.hpp"
#include "hal/base/status.hpp"

namespace dp::estimation {

/// Fills `out` from the data file. Validation is Estimator::init()'s job. O(1).
[[nodiscard]] Status paper_vessel_config(EstimatorConfig& out) noexcept;

}  // namespace dp::estimation
