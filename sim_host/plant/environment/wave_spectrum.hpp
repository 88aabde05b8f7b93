// Wave spectra S(w) in m^2 s/rad from Hs and Tp (Fossen 2021, Sec. 10.2.1; DNV-RP-C205, 3.5.5).
#pragma once

namespace dp::plant {

enum class WaveSpectrumType { kNone, kJonswap, kPiersonMoskowitz };

struct WaveSpectrumParameters {
  WaveSpectrumType type = WaveSpectrumType::kNone;
  double significant_height_m = 0.0;  // Hs
  double peak_period_s = 0.0;         // Tp
  double gamma = 3.3;                 // JONSWAP peak enhancement (ignored for PM)
};

// Modified Pierson-Moskowitz (ITTC two-parameter form, alpha = 5/16 Hs^2 w0^4 / g^2 per the MSS
// JONSWAP definition) times the JONSWAP peak factor gamma^r with sigma = 0.07 / 0.09 and the
// normalisation A_gamma = 1 - 0.287 ln(gamma) (DNV-RP-C205 eq. 3.5.5.2) so that 4 sqrt(m0) = Hs
// holds for any gamma.
double wave_spectrum_density(const WaveSpectrumParameters& p, double omega_rad_s);

}  // namespace dp::plant
