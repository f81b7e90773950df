// Peng-Robinson equation of state with the Peneloux volume shift (paper B10-B17, B21,
// B22), used for both fluid phases in the virtual pores.
//
//   P = R T / (V - b) - a / (V^2 + 2 b V - b^2)                                   (B10)
//   a = a_c beta(T) [1 + n (1 - sqrt(T / Tc))]^2                          (B11, B13)
//   n = 0.37464 + 1.54226 omega - 0.26992 omega^2                               (B12)
//   a_c = 0.457247 R^2 Tc^2 / Pc,   b = 0.07780 R Tc / Pc                   (B14, B15)
//   beta = [1 + c1 (1 - Tr^0.5) + c2 (1 - Tr^0.5)^2 + c3 (1 - Tr^0.5)^3]^2      (B16)
//   V_true = V + s (B17);  V = W / rho - s (B22 for the liquid, B21 with s = 0 for gas)
//
// Units: P [Pa], T [K], V molar volume [m3/kmol], R = 8314 J/(kmol K) (Table 1's
// 8.314 J/(mol K)), W molar mass [kg/kmol], s [m3/kmol], rho [kg/m3], a [Pa m6/kmol2],
// b [m3/kmol]. Bulk modulus K = rho dP/drho [Pa].
//
// Branches: below Tc (water at room temperature) B10 has a liquid branch (b < V <
// V_spinodal,liquid, P falling from +inf to a large negative minimum) and a vapour branch.
// The liquid phase always lives on the liquid branch, the gas (air, far above its Tc) on
// the single supercritical branch. On its branch P(rho) is strictly increasing, which the
// inverse (density from pressure) and the equal-pressure solve (B23) rely on.
#pragma once

namespace porodem {

struct FluidComponent {
  double critical_temperature;  // Tc [K]
  double critical_pressure;     // Pc [Pa]
  double acentric_factor;       // omega [-]
  double molar_mass;            // W [kg/kmol]
  double volume_shift;          // s [m3/kmol] (B17)
  double c1 = 0, c2 = 0, c3 = 0;  // B16 [-]
};

inline constexpr double kGasConstant = 8314.0;  // R [J/(kmol K)]

// model-notes section 3
inline constexpr FluidComponent kWater{647.096, 22.064e6, 0.3443, 18.01528, -0.0034};
inline constexpr FluidComponent kAir{132.45, 3.774e6, 0.0335, 28.9647, 0.0};

enum class EosBranch { liquid, vapour };

class PengRobinson {
 public:
  // Throws std::invalid_argument for non-physical constants or temperature.
  PengRobinson(const FluidComponent& component, double temperature, EosBranch branch);

  double temperature() const { return temperature_; }
  double a() const { return a_; }
  double b() const { return b_; }
  double molar_mass() const { return molar_mass_; }

  // B10 at the density rho (via B21/B22). Valid for 0 < rho < max_density().
  double pressure(double density) const;
  // P and dP/drho together (one evaluation of the rational terms).
  void pressure_and_slope(double density, double& p, double& dp_drho) const;
  // K = rho dP/drho [Pa]: the fluid stiffness of the explicit stability limit.
  double bulk_modulus(double density) const;
  // Inverse of pressure() on this object's branch. Throws std::domain_error when the branch
  // does not reach p (liquid below its spinodal pressure, vapour above its own).
  double density(double pressure) const;
  // Corrected (true) molar volume W / rho [m3/kmol].
  double molar_volume(double density) const { return molar_mass_ / density; }

  // The branch as a density interval: P(rho) increases strictly on
  // (min_density(), max_density()); P -> +inf at max_density() (V -> b).
  double min_density() const { return rho_min_; }
  double max_density() const { return rho_max_; }
  // Pressure at min_density(): the spinodal (liquid branch) or 0 (V -> inf).
  double min_pressure() const { return p_min_; }

 private:
  double pressure_of_volume(double v) const;  // v: the PR volume of B10
  double dpressure_dvolume(double v) const;

  double temperature_, a_, b_, molar_mass_, shift_;
  double rho_min_ = 0, rho_max_ = 0, p_min_ = 0;
};

}  // namespace porodem
