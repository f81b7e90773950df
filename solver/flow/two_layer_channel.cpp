#include "flow/two_layer_channel.hpp"

#include <algorithm>

namespace porodem {

TwoLayerConductance two_layer_conductance(double h, double alpha, double mu_q, double mu_p) {
  TwoLayerConductance c;
  if (!(h > 0)) return c;
  alpha = std::clamp(alpha, 0.0, 1.0);
  if (alpha == 1.0 || alpha == 0.0) {
    // Single phase: Poiseuille, stress h/2 on either wall.
    const double q = h * h * h / (12.0 * (alpha == 1.0 ? mu_q : mu_p));
    (alpha == 1.0 ? c.liquid : c.gas) = q;
    c.bottom_shear = c.top_shear = 0.5 * h;
    return c;
  }
  const double a = alpha * h, g = h - a;  // liquid and gas layer thicknesses
  // Written with the layer thicknesses so that neither limit loses digits.
  const double s = 0.5 * (a * a / mu_q + (h + a) * g / mu_p) / (a / mu_q + g / mu_p);  // S / G
  c.liquid = (0.5 * s * a * a - a * a * a / 6.0) / mu_q;
  c.gas = g * g * ((2.0 * h + a) / 6.0 - 0.5 * s) / mu_p;
  c.bottom_shear = s;
  c.top_shear = h - s;
  return c;
}

}  // namespace porodem
