// Interpolation into the vessel file's frequency and heading tables, shared by the time-domain
// wave loads (wave_field.cpp) and the static mean loads (mean_loads.cpp), so both read the
// tables the same way.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

// Linear interpolation weight into an ascending grid, clamped at its ends. O(log n).
inline void bracket(const std::vector<double>& grid, double x, std::size_t& i0, double& w1) {
  if (x <= grid.front()) {
    i0 = 0;
    w1 = 0.0;
    return;
  }
  if (x >= grid.back()) {
    i0 = grid.size() - 2;
    w1 = 1.0;
    return;
  }
  const auto it = std::upper_bound(grid.begin(), grid.end(), x);
  i0 = static_cast<std::size_t>(it - grid.begin()) - 1;
  w1 = (x - grid[i0]) / (grid[i0 + 1] - grid[i0]);
}

// Periodic heading interpolation on [0, 2 pi) with the table's last heading wrapping to the
// first. O(log n).
inline void heading_bracket(const std::vector<double>& h, double beta, std::size_t& i0,
                            std::size_t& i1, double& w1) {
  const double b = wrap_to_two_pi(beta);
  const std::size_t n = h.size();
  if (b >= h.back()) {
    i0 = n - 1;
    i1 = 0;
    const double span = 2.0 * kPi + h.front() - h.back();
    w1 = (b - h.back()) / span;
    return;
  }
  if (b < h.front()) {
    i0 = n - 1;
    i1 = 0;
    const double span = 2.0 * kPi + h.front() - h.back();
    w1 = (b + 2.0 * kPi - h.back()) / span;
    return;
  }
  const auto it = std::upper_bound(h.begin(), h.end(), b);
  i0 = static_cast<std::size_t>(it - h.begin()) - 1;
  i1 = i0 + 1;
  w1 = (b - h[i0]) / (h[i1] - h[i0]);
}

}  // namespace dp::plant
