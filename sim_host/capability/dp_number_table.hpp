// The DNV-ST-0111 Level 1 environment per DP number (wind, Hs, T and current, co-linear), and
// its linear interpolation between numbers for a continuous capability number.
// Source: DNV-ST-0111 (Dec 2021), Assessment of station keeping capability of dynamic
// positioning vessels, Level 1 table, as given by a public implementation of the standard
// (whether T is the peak or the zero-crossing period is not stated there: this project reads it
// as the JONSWAP peak period Tp and says so in every report).
#pragma once

#include <array>

namespace dp::capability {

struct DpEnvironment {
  double wind_m_s = 0.0;     ///< mean wind speed at 10 m
  double hs_m = 0.0;         ///< significant wave height
  double period_s = 0.0;     ///< wave period T (read as Tp)
  double current_m_s = 0.0;  ///< current speed
};

inline constexpr int kMaxDpNumber = 11;

/// The table, rows 0..11.
inline constexpr std::array<DpEnvironment, kMaxDpNumber + 1> kDnvLevel1Table{{
    {0.0, 0.0, 0.0, 0.0},
    {1.5, 0.1, 3.5, 0.25},
    {3.4, 0.4, 4.5, 0.50},
    {5.4, 0.8, 5.5, 0.75},
    {7.9, 1.3, 6.5, 0.75},
    {10.7, 2.1, 7.5, 0.75},
    {13.8, 3.1, 8.5, 0.75},
    {17.1, 4.2, 9.0, 0.75},
    {20.7, 5.7, 10.0, 0.75},
    {24.4, 7.4, 10.5, 0.75},
    {28.4, 9.5, 11.5, 0.75},
    {32.6, 12.1, 12.0, 0.75},
}};

/// The environment at a real DP number in [0, 11] (clamped): each quantity linear between the
/// neighbouring rows, except the period, which below number 1 is held at row 1's (row 0 has no
/// sea, and a period going to 0 would move the spectrum's peak to infinity). O(1).
[[nodiscard]] DpEnvironment dp_environment(double dp_number) noexcept;

}  // namespace dp::capability
