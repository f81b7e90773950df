// Remeshing: a new triangulation once any particle has moved more than the remesh distance
// since the last one (paper section 2.2; model-notes section 3), with the phase masses
// carried from the old pores to the new ones.
//
// Transfer rule (each phase separately, masses [kg]):
//  - a new pore with the same three particles as an old one keeps that pore's masses;
//  - the new pores that have no old counterpart form cavities (connected groups of such
//    pores); the mass of every vanished old pore goes to the cavity that contains its
//    centroid (at the current positions); a centroid in no new pore (a face trimmed at the
//    boundary) goes to the nearest new pore of any kind, its cavity or the kept pore itself,
//    so mass never leaves its neighbourhood (issue 20: the nearest cavity pore alone could
//    lie across the specimen); each cavity shares what it received among its pores in
//    proportion to their volumes (equal density and liquid fraction across the cavity);
//  - a cavity that received no mass (a face that opens where the trimmed boundary layer
//    changed, or whose vanished old pores had no void and hence no mass) is filled from its
//    neighbouring pores: their masses and its own volume are
//    pooled and shared in proportion to volume;
//  - a cavity (or a pore that took vanished mass directly) whose void cannot hold what it
//    received at the old densities (the old pores' void went to the trimmed boundary layer)
//    is pooled the same way, the pool growing ring by ring over the channels until its
//    volume holds the pooled masses within 1 % of the density they had;
//  - a kept pore whose void shrank so much since the last advance that its water would be
//    denser than max_liquid_density in it (the remesh's exact volume against the one its
//    masses filled: a compression of a tenth and more, which the fluid never integrated) is
//    pooled the same way, from the volume its masses filled.
// The last pore of every share takes the remainder, so each phase's total is conserved to
// round-off whatever happens.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "flow/pore_geometry.hpp"
#include "flow/virtual_pore_network.hpp"

namespace porodem {

// True when any particle is more than `distance` [m] from its position at the last
// triangulation.
bool needs_remesh(const ParticleCoordinates& now, std::span<const double> x_ref,
                  std::span<const double> y_ref, double distance);

struct RemeshReport {
  std::size_t kept = 0, vanished = 0, created = 0, refilled = 0;
  // Vanished pores whose centroid lay in no new pore, and the largest distance from such a
  // centroid to the new pore that took its masses [m].
  std::size_t fallbacks = 0;
  double max_fallback_distance = 0;
  // Kept pores whose water their shrunk void could not hold (pooled, counted in refilled).
  std::size_t squeezed = 0;
};

// old_liquid, old_gas: masses per old pore [kg]; old_volume: the old pores' volumes [m3] just
// before the remesh; new_volume: the new pores' volumes at the current positions.
// max_liquid_density [kg/m3]: the densest water a kept pore may hold (the liquid EOS at
// kKeptPoreMaxPressure; infinite: no kept pore is pooled).
// Fills new_liquid / new_gas (resized to the new pore count).
RemeshReport transfer_pore_masses(const PoreNetwork& old_net, std::span<const double> old_liquid,
                                  std::span<const double> old_gas, std::span<const double> old_volume,
                                  const PoreNetwork& new_net, const ParticleCoordinates& p,
                                  std::span<const double> new_volume,
                                  std::vector<double>& new_liquid, std::vector<double>& new_gas,
                                  double max_liquid_density = std::numeric_limits<double>::infinity());

// The pressure past which a kept pore's water counts as squeezed by the remesh, not by the
// flow: 1 GPa, far above any pore pressure a run reaches (at most about 80 MPa in the
// saturated compression runs) and below the Peng-Robinson liquid's dense limit (P -> inf
// at 1157 kg/m3; at 1 GPa it is 1081, against 1014 at 0.1 MPa) [Pa].
inline constexpr double kKeptPoreMaxPressure = 1e9;

// Key of a face by its three particles, independent of their order.
std::uint64_t face_key(std::int32_t a, std::int32_t b, std::int32_t c);

}  // namespace porodem
