// The liquid's equation of state, as selected by liquid_eos: Peng-Robinson on its liquid
// branch (the paper, B10-B17, B22; default) or the Tait equation (water's measured
// compressibility). Both are strictly increasing branches P(rho) on
// (min_density(), max_density()), which the equal-pressure solve (B23) relies on.
#pragma once

#include "flow/peng_robinson.hpp"
#include "flow/tait.hpp"

namespace porodem {

enum class LiquidEosKind { peng_robinson, tait };

class LiquidEos {
 public:
  LiquidEos(LiquidEosKind kind, double temperature)
      : kind_(kind), pr_(kWater, temperature, EosBranch::liquid) {}

  LiquidEosKind kind() const { return kind_; }
  double pressure(double rho) const { return tait() ? tait_.pressure(rho) : pr_.pressure(rho); }
  void pressure_and_slope(double rho, double& p, double& dp) const {
    if (tait()) tait_.pressure_and_slope(rho, p, dp);
    else pr_.pressure_and_slope(rho, p, dp);
  }
  double bulk_modulus(double rho) const { return tait() ? tait_.bulk_modulus(rho) : pr_.bulk_modulus(rho); }
  double density(double p) const { return tait() ? tait_.density(p) : pr_.density(p); }
  double min_density() const { return tait() ? tait_.min_density() : pr_.min_density(); }
  double max_density() const { return tait() ? tait_.max_density() : pr_.max_density(); }
  double min_pressure() const { return tait() ? tait_.min_pressure() : pr_.min_pressure(); }

 private:
  bool tait() const { return kind_ == LiquidEosKind::tait; }
  LiquidEosKind kind_;
  PengRobinson pr_;
  Tait tait_;
};

}  // namespace porodem
