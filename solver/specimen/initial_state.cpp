#include "specimen/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/cohesive_contact.hpp"
#include "dem/dem_model.hpp"
#include "dem/time_step.hpp"

namespace porodem {
namespace {

// Kinetic energy checked every this many steps while relaxing (the peak is found to
// within that many steps; the energy varies over hundreds).
constexpr std::int64_t kCheckEvery = 50;

// Kinetic energy of the particles held by at least one intact bond [J]. A particle whose
// bonds have all broken (a notch particle pushed out of its seat) moves on force-free,
// which Cundall damping cannot stop; it is not part of the field that relaxes.
double bonded_kinetic_energy(const ParticleState& p, const Interactions& it,
                             std::vector<std::uint8_t>& held) {
  held.assign(p.size(), 0);
  for (std::size_t k = 0; k < it.bonds; ++k)
    if (it.state[k] == kBonded) held[it.a[k]] = held[it.b[k]] = 1;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (held[i])
      e += 0.5 * (p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
                  p.inertia[i] * p.spin[i] * p.spin[i]);
  return e;
}

void relax(Specimen& s, const InitialStateParameters& state, const ContactParameters& contact,
           double dt, int threads, const RunControl& control, InitialStateReport& r) {
  ContactParameters relaxing = contact;
  relaxing.damping = state.relaxation_damping;
  DemModel dem(s, s.bonds, relaxing, threads);
  double ke_peak = 0, ke = 0;
  std::vector<std::uint8_t> held;
  // Steps of two crossings of the specimen by a compression wave, c = sqrt(E_c / rho).
  const double wave_speed = std::sqrt(contact.modulus / contact.density);
  const auto window = static_cast<std::int64_t>(
      std::ceil(2.0 * std::max(s.width, s.height) / (wave_speed * dt)));
  std::int64_t step = 0, quiet_since = 0;
  for (; step < state.max_steps; ++step) {
    dem.step(dt);
    if (step % kCheckEvery != kCheckEvery - 1) continue;
    if (control.cancelled()) throw RunCancelled();
    ke = bonded_kinetic_energy(dem.particles(), dem.interactions(), held);
    ke_peak = std::max(ke_peak, ke);
    // Quiet for two wave crossings in a row, so that a standing wave passing through a
    // turning point (zero kinetic energy for an instant) does not count as rest.
    if (!(ke_peak > 0 && ke < state.kinetic_fraction * ke_peak)) quiet_since = step;
    else if (step - quiet_since >= window) break;
    if (ke_peak == 0 && step + 1 >= 10 * kCheckEvery) break;  // nothing moves: at rest
  }
  if (step >= state.max_steps)
    throw std::runtime_error(
        "relaxation_max_steps: the residual field did not relax within " +
        std::to_string(state.max_steps) + " steps (kinetic energy at " +
        std::to_string(ke_peak > 0 ? ke / ke_peak : 0.0) + " of its peak, asked below " +
        std::to_string(state.kinetic_fraction) + ")");
  r.relaxation_steps = step + 1;
  r.kinetic_ratio = ke_peak > 0 ? ke / ke_peak : 0.0;
  const ParticleState& p = dem.particles();
  const Interactions& it = dem.interactions();
  s.x = p.x;
  s.y = p.y;
  const std::size_t nb = s.bonds.size();
  s.bonds.shear_force.assign(it.fs.begin(), it.fs.begin() + static_cast<std::ptrdiff_t>(nb));
  s.bonds.broken.assign(nb, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    if (it.state[k] != kBroken) continue;
    s.bonds.broken[k] = 1;
    ++r.broken_bonds;
    if (it.tensile_limit[k] > 0 || it.shear_limit[k] > 0) ++r.broken_strong_bonds;
  }
}

}  // namespace

double specimen_time_step(const Specimen& s, const ModelParameters& m) {
  return dem_time_step(make_particle_state(s, m.contact.density), m.contact.modulus,
                       m.loading.time_step_safety, m.loading.dt_cap);
}

void describe_initial_state(const DemModel& dem, const Specimen& s, double thickness,
                            InitialStateReport& r) {
  const Interactions& it = dem.interactions();
  const ParticleState& p = dem.particles();
  double sum = 0, sum_c = 0, sxx = 0, syy = 0;
  std::size_t intact = 0, compressed = 0, tensile = 0;
  for (std::size_t k = 0; k < it.bonds; ++k) {
    const std::int32_t a = it.a[k], b = it.b[k];
    const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
    const double d = std::sqrt(dx * dx + dy * dy);
    // Love-Weber: sigma_ij = -(1/V) sum f_i l_j, with compression positive here.
    if (d > 0) {
      sxx += it.fn[k] * dx * dx / d;
      syy += it.fn[k] * dy * dy / d;
    }
    if (it.state[k] != kBonded) continue;
    const double rs = std::min(p.radius[a], p.radius[b]);
    const double sigma = it.fn[k] / (rs * rs);
    sum += sigma;
    ++intact;
    if (it.fn[k] > 0) {
      sum_c += sigma;
      ++compressed;
    } else if (it.fn[k] < 0) {
      ++tensile;
      if (it.tensile_limit[k] > 0)
        r.max_tension_to_strength = std::max(r.max_tension_to_strength, -it.fn[k] / it.tensile_limit[k]);
    }
  }
  r.mean_contact_stress = intact ? sum / static_cast<double>(intact) : 0.0;
  r.mean_compressive_stress = compressed ? sum_c / static_cast<double>(compressed) : 0.0;
  r.tension_fraction = intact ? static_cast<double>(tensile) / static_cast<double>(intact) : 0.0;
  const double volume = s.width * s.height * thickness;
  r.mean_stress = volume > 0 ? 0.5 * (sxx + syy) / volume : 0.0;
}

InitialStateReport bond_specimen(Specimen& s, const InitialStateParameters& state,
                                 const ContactParameters& contact, double dt, int threads,
                                 const RunControl& control) {
  InitialStateReport r;
  if (s.bonded()) return r;  // read with its bonds: already in its initial state
  s.bonds = find_bonds(s);
  if (state.kind == InitialStateKind::stress_free || state.bonding_stress <= 0) return r;
  const std::size_t nb = s.bonds.size();
  double mean = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double ra = s.radius[s.bonds.a[k]], rb = s.radius[s.bonds.b[k]];
    const double rs = std::min(ra, rb);
    mean += normal_stiffness(contact.modulus, ra, rb) * s.bonds.u0[k] / (rs * rs);
  }
  mean /= static_cast<double>(std::max<std::size_t>(1, nb));
  r.bonding_scale = mean > 0 ? state.bonding_stress / mean : 0.0;
  if (!(r.bonding_scale < 1))
    throw std::runtime_error("bonding_stress_mpa: a bonding stress of " +
                             std::to_string(state.bonding_stress * 1e-6) +
                             " MPa needs more than the whole overlap of every bond (at most " +
                             std::to_string(mean * 1e-6) + " MPa for this specimen)");
  for (double& u0 : s.bonds.u0) u0 *= 1.0 - r.bonding_scale;
  relax(s, state, contact, dt, threads, control, r);
  return r;
}

}  // namespace porodem
