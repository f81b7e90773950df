// Hydraulic aperture of a channel (paper B1, B2; model-notes section 3).
//
//   S2S (the two particles are bonded, or touch in compression):
//     h = beta (h_inf + (h0 - h_inf) exp(-1.5e-7 sigma_n)),  sigma_n = max(0, Fn) / Rs^2 (B1)
//   T2T (the two particles do not touch):
//     h = gamma e sin(omega)                                                         (B2)
//   opened (a broken bond whose surfaces carry no compression):
//     h = max(beta h0, gamma e sin(omega)), so the aperture does not jump at breakage.
//
// h_inf, h0, h [m]; beta, gamma [-]; Fn [N] (compression positive); Rs = min(R_a, R_b)
// [m]; sigma_n [Pa]; the constant 1.5e-7 [1/Pa] is the paper's. e [m] is the free part of
// the triangulation edge between the two circles, |x_a - x_b| - R_a - R_b (0 when they
// overlap); omega is the angle between that edge and the channel centre line (the segment
// between the two pores' centroids).
//
// Which law: an intact bond, or any interaction with Fn > 0, is S2S. A broken bond with
// Fn <= 0 is opened. Any other pair is T2T if the circles are apart; a pair whose circles
// overlap without a listed interaction (possible only between DEM neighbour-list updates)
// is treated as S2S at sigma_n = 0, the aperture of an unloaded contact.
#pragma once

#include <cstdint>

#include "model_parameters.hpp"

namespace porodem {

enum class ChannelType : std::uint8_t { s2s = 1, t2t = 2, opened = 3 };

struct ApertureLaw {
  double h_inf = 4.5e-7, h0 = 3.25e-6, beta = 1.0, gamma = 0.012;
  static ApertureLaw from(const FluidParameters& p) { return {p.h_inf, p.h0, p.beta, p.gamma}; }
};

// B1
double s2s_aperture(const ApertureLaw& law, double normal_force, double rs);
// B2: free gap e [m] and sin(omega) [-]
double t2t_aperture(const ApertureLaw& law, double free_gap, double sin_omega);

struct ApertureResult {
  double aperture = 0;
  ChannelType type = ChannelType::t2t;
};

// interaction_state: -1 when the pair has no DEM interaction, else an InteractionState
// value (0 contact, 1 bonded, 2 broken).
ApertureResult channel_aperture(const ApertureLaw& law, int interaction_state,
                                double normal_force, double ra, double rb, double centre_distance,
                                double sin_omega);

}  // namespace porodem
