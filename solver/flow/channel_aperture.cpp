#include "flow/channel_aperture.hpp"

#include <algorithm>
#include <cmath>

#include "interaction_state.hpp"

namespace porodem {

double s2s_aperture(const ApertureLaw& law, double normal_force, double rs) {
  const double sigma_n = std::max(0.0, normal_force) / (rs * rs);
  // exp(-0) is exactly 1: a contact without compression (most bonds of a tension test) needs
  // no exp.
  const double closure = sigma_n > 0 ? std::exp(-1.5e-7 * sigma_n) : 1.0;
  return law.beta * (law.h_inf + (law.h0 - law.h_inf) * closure);
}

double t2t_aperture(const ApertureLaw& law, double free_gap, double sin_omega) {
  return law.gamma * std::max(0.0, free_gap) * std::fabs(sin_omega);
}

ApertureResult channel_aperture(const ApertureLaw& law, int state, double fn, double ra,
                                double rb, double d, double sin_omega) {
  const double rs = std::min(ra, rb);
  const double gap = d - ra - rb;
  if (state == kBonded || (state >= 0 && fn > 0)) return {s2s_aperture(law, fn, rs), ChannelType::s2s};
  if (state == kBroken)
    return {std::max(law.beta * law.h0, t2t_aperture(law, gap, sin_omega)), ChannelType::opened};
  if (gap > 0) return {t2t_aperture(law, gap, sin_omega), ChannelType::t2t};
  return {s2s_aperture(law, 0.0, rs), ChannelType::s2s};
}

}  // namespace porodem
