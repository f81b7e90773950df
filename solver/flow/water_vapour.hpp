// Saturation line of water (the vapour pressure at which pore water cavitates, model-notes
// section 3): the Wagner-Pruss correlation of IAPWS (Wagner and Pruss 1993, J. Phys. Chem.
// Ref. Data 22, 783; the IAPWS 1992 revised supplementary release on saturation
// properties), with tau = 1 - T / Tc:
//
//   ln(p_sat / Pc) = (Tc / T) (a1 tau + a2 tau^1.5 + a3 tau^3 + a4 tau^3.5 + a5 tau^4 + a6 tau^7.5)
//
// Tc = 647.096 K, Pc = 22.064 MPa (the same constants as kWater). Valid from the triple
// point (273.16 K) to Tc; below 273.16 K it is extrapolated (supercooled liquid, not ice).
// Units: T [K], p [Pa].
#pragma once

#include <cmath>

namespace porodem {

// p_sat(T) [Pa]. Throws std::invalid_argument for T <= 0 or T >= Tc.
double saturation_pressure(double temperature);

// The cavitation pressure p_cav [Pa]: `given` [Pa], or p_sat(T) when `given` is NaN (the
// job field cavitation_pressure_mpa left null).
inline double cavitation_pressure(double temperature, double given) {
  return std::isnan(given) ? saturation_pressure(temperature) : given;
}

}  // namespace porodem
