#include "flow/tait.hpp"

#include <cmath>
#include <stdexcept>

namespace porodem {
namespace {
constexpr double kB = Tait::kReferenceBulkModulus / Tait::kExponent;  // B [Pa]
}

double Tait::pressure(double density) const {
  return kReferencePressure + kB * (std::pow(density / kReferenceDensity, kExponent) - 1.0);
}

void Tait::pressure_and_slope(double density, double& p, double& dp_drho) const {
  const double r = std::pow(density / kReferenceDensity, kExponent);
  p = kReferencePressure + kB * (r - 1.0);
  dp_drho = kExponent * kB * r / density;
}

double Tait::bulk_modulus(double density) const {
  return kExponent * kB * std::pow(density / kReferenceDensity, kExponent);
}

double Tait::density(double p) const {
  if (!std::isfinite(p) || !(p > min_pressure()) || !(p < pressure(max_density())))
    throw std::domain_error("Tait::density: pressure outside the liquid branch");
  return kReferenceDensity * std::pow(1.0 + (p - kReferencePressure) / kB, 1.0 / kExponent);
}

}  // namespace porodem
