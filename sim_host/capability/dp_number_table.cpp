#include "sim_host/capability/dp_number_table.hpp"

#include <algorithm>
#include <cmath>

namespace dp::capability {

DpEnvironment dp_environment(double dp_number) noexcept {
  const double n = std::clamp(dp_number, 0.0, static_cast<double>(kMaxDpNumber));
  const int lo = std::min(static_cast<int>(std::floor(n)), kMaxDpNumber - 1);
  const double w = n - lo;
  const DpEnvironment& a = kDnvLevel1Table[static_cast<std::size_t>(lo)];
  const DpEnvironment& b = kDnvLevel1Table[static_cast<std::size_t>(lo) + 1U];
  DpEnvironment e;
  e.wind_m_s = a.wind_m_s + w * (b.wind_m_s - a.wind_m_s);
  e.hs_m = a.hs_m + w * (b.hs_m - a.hs_m);
  e.current_m_s = a.current_m_s + w * (b.current_m_s - a.current_m_s);
  e.period_s = lo == 0 ? kDnvLevel1Table[1].period_s : a.period_s + w * (b.period_s - a.period_s);
  return e;
}

}  // namespace dp::capability
