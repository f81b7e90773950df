// Tait equation of state for liquid water (selectable with liquid_eos = tait): water's
// measured compressibility, where Peng-Robinson (B10) makes the liquid about 3.3 times too
// stiff (K = 7.25 GPa against 2.2 GPa at 0.1 MPa, 293.15 K).
//
//   P = P_ref + B [(rho / rho_ref)^n - 1],   K = rho dP/drho = n B (rho / rho_ref)^n
//
// rho_ref = 998.21 kg/m3 at P_ref = 0.1 MPa (water at 293.15 K), n = 7.15 (the Tait
// exponent of water), B = K_ref / n with K_ref = 2.18 GPa (isothermal bulk modulus of water
// at 293.15 K, compressibility 4.59e-10 1/Pa). The constants are water's at 293.15 K;
// temperature_k does not enter this law.
//
// As a branch (same interface as PengRobinson's liquid branch): P rises strictly with rho;
// min_density() = rho_ref / 2, where P is within 0.7 % of its asymptote P_ref - B (about
// -305 MPa, the law's tensile end), max_density() = 3 rho_ref (P about 8e10 Pa).
// Units: P [Pa], rho [kg/m3].
#pragma once

namespace porodem {

class Tait {
 public:
  static constexpr double kReferenceDensity = 998.21;   // rho_ref [kg/m3]
  static constexpr double kReferencePressure = 0.1e6;   // P_ref [Pa]
  static constexpr double kReferenceBulkModulus = 2.18e9;  // K_ref [Pa]
  static constexpr double kExponent = 7.15;             // n [-]

  double pressure(double density) const;
  void pressure_and_slope(double density, double& p, double& dp_drho) const;
  double bulk_modulus(double density) const;
  // Inverse of pressure(); throws std::domain_error outside (min_pressure(), P(max_density())).
  double density(double pressure) const;
  double min_density() const { return 0.5 * kReferenceDensity; }
  double max_density() const { return 3.0 * kReferenceDensity; }
  double min_pressure() const { return pressure(min_density()); }
};

}  // namespace porodem
