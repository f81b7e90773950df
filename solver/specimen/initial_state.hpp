// The specimen's state at t = 0: its bonds, stress-free or with a residual field
// (model-notes 1, docs/MODEL.md 3.3).
//
// stress_free: every overlapping pair is bonded at its overlap, U0 = U, so Fn = 0 for
//   every bond at t = 0 (find_bonds).
// residual: the paper's A1 reads Fn = Kn U, as in YADE's cohesive law, where a packing is
//   bonded while its contacts carry the compaction forces and then relaxes, with its
//   walls gone, into a self-equilibrated field. At 5 % void fraction the overlaps (about
//   15 % of Rs) are far too large for Fn = Kn U literally, so the bonding stress is an
//   explicit parameter sigma_b [Pa]: each bond carries, at bonding, the share of the
//   compaction force that its overlap gives it, scaled to a mean contact stress sigma_b,
//     Fn_k = lambda Kn_k U_k,   lambda = sigma_b / mean_k(Kn_k U_k / Rs_k^2),
//   i.e. U0_k = (1 - lambda) U_k (Kn from A3, Rs = min(RA, RB)). The bonded specimen then
//   relaxes with every particle free, under Cundall damping (A7) alpha_relax, until its
//   kinetic energy has fallen below `kinetic_fraction` of its peak. Bonds obey A4-A6 while
//   it relaxes: a bond whose residual force exceeds its strength (every notch bond in
//   tension) breaks then. The relaxed positions, U0, Fs and broken flags are the specimen.
#pragma once

#include <cstdint>

#include "model_parameters.hpp"
#include "run_control.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

// What the initial state holds (summary keys initial_*, `porodem specimen`).
struct InitialStateReport {
  std::int64_t relaxation_steps = 0;
  double bonding_scale = 0;              // lambda [-]
  double kinetic_ratio = 0;              // final E_kin / peak E_kin [-]
  std::int64_t broken_bonds = 0;         // broken while relaxing (all bonds)
  std::int64_t broken_strong_bonds = 0;  // ... of those with nonzero strength
  double mean_contact_stress = 0;        // mean Fn / Rs^2 over intact bonds [Pa], signed
  double mean_compressive_stress = 0;    // mean Fn / Rs^2 over intact bonds in compression [Pa]
  double tension_fraction = 0;           // intact bonds with Fn < 0 [-]
  double max_tension_to_strength = 0;    // max over strong intact bonds of -Fn / (T Rs^2) [-]
  double mean_stress = 0;                // specimen mean stress (sigma_xx + sigma_yy) / 2 [Pa]
};

template <class Archive>
void describe(Archive& a, InitialStateReport& r) {  // checkpoints (state_archive.hpp)
  a("relaxation_steps", r.relaxation_steps), a("bonding_scale", r.bonding_scale);
  a("kinetic_ratio", r.kinetic_ratio), a("broken_bonds", r.broken_bonds);
  a("broken_strong_bonds", r.broken_strong_bonds), a("mean_contact_stress", r.mean_contact_stress);
  a("mean_compressive_stress", r.mean_compressive_stress), a("tension_fraction", r.tension_fraction);
  a("max_tension_to_strength", r.max_tension_to_strength), a("mean_stress", r.mean_stress);
}

// The DEM step a run with `m` takes on `specimen` (dem/time_step.hpp): the relaxation and
// the run that follows it use the same one.
double specimen_time_step(const Specimen& specimen, const ModelParameters& m);

// Bonds the specimen (fills specimen.bonds) unless it already carries bonds (a CSV with a
// bond section). dt is the DEM step; threads as for the run. Throws std::runtime_error
// naming the bound when the relaxation does not finish within max_steps, RunCancelled on
// cancel.
InitialStateReport bond_specimen(Specimen& specimen, const InitialStateParameters& state,
                                 const ContactParameters& contact, double dt, int threads,
                                 const RunControl& control = {});

// The residual statistics of a bonded specimen's interactions at rest (also used for a
// specimen read with its bonds).
class DemModel;
void describe_initial_state(const DemModel& dem, const Specimen& specimen, double thickness,
                            InitialStateReport& report);

}  // namespace porodem
