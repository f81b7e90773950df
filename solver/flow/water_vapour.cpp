#include "flow/water_vapour.hpp"

#include <cmath>
#include <stdexcept>

namespace porodem {

double saturation_pressure(double temperature) {
  constexpr double tc = 647.096, pc = 22.064e6;
  constexpr double a1 = -7.85951783, a2 = 1.84408259, a3 = -11.7866497, a4 = 22.6807411,
                   a5 = -15.9618719, a6 = 1.80122502;
  if (!(temperature > 0) || !(temperature < tc))
    throw std::invalid_argument("saturation_pressure: temperature must be in (0, 647.096) K");
  const double tau = 1.0 - temperature / tc;
  const double s = a1 * tau + a2 * std::pow(tau, 1.5) + a3 * std::pow(tau, 3) +
                   a4 * std::pow(tau, 3.5) + a5 * std::pow(tau, 4) + a6 * std::pow(tau, 7.5);
  return pc * std::exp(tc / temperature * s);
}

}  // namespace porodem
