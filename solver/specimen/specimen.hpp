// A specimen: the packed, bonded particles of one tension or permeability test.
// Structure of arrays, SI units. Produced by generate_specimen() (specimen_generator.cpp)
// or read from CSV (specimen_csv.cpp); bonds are formed by bond_specimen()
// (initial_state.hpp), stress-free or with a relaxed residual field.
#pragma once

#include <cstdint>
#include <vector>

namespace porodem {

enum class ParticleRole : std::uint8_t { free = 0, bottom = 1, top = 2, fixed = 3 };

// The bonds of a specimen at t = 0, a < b, sorted by (a, b). A stress-free specimen has
// U0 = the overlap at bonding (find_bonds); a residual one (initial_state.cpp) has U0 below
// it, so each bond already carries Kn (U - U0), and after relaxation a shear force and
// possibly a few bonds broken. shear_force and broken are empty or of the bonds' size.
struct BondTable {
  std::vector<std::int32_t> a, b;
  std::vector<double> u0;           // reference overlap U0 [m]
  std::vector<double> shear_force;  // Fs at t = 0 along t = (-n_y, n_x) on a [N]
  std::vector<std::uint8_t> broken; // 1: broken while the residual field relaxed
  std::size_t size() const { return a.size(); }
  bool has_state() const { return !shear_force.empty(); }
};

template <class Archive>
void describe(Archive& a, BondTable& t) {  // checkpoints (state_archive.hpp)
  a("a", t.a), a("b", t.b), a("u0", t.u0), a("shear_force", t.shear_force), a("broken", t.broken);
}

struct Specimen {
  double width = 0, height = 0;       // W0, H0 [m]; the box is [0, W0] x [0, H0]
  std::vector<double> x, y, radius;   // centres and radii [m]
  std::vector<std::uint8_t> weak;     // 1: inside a notch, its bonds have C = T = 0
  std::vector<std::uint8_t> role;     // ParticleRole
  BondTable bonds;                    // empty until bond_specimen() (or a CSV with bonds)

  std::size_t size() const { return x.size(); }
  bool bonded() const { return bonds.size() > 0; }
};

template <class Archive>
void describe(Archive& a, Specimen& s) {  // checkpoints (state_archive.hpp)
  a("width", s.width), a("height", s.height), a("x", s.x), a("y", s.y), a("radius", s.radius);
  a("weak", s.weak), a("role", s.role), a("bonds", s.bonds);
}

// What the generator achieved (reported by `porodem specimen` and stored in results).
struct SpecimenReport {
  std::size_t particles = 0;
  std::size_t bonds = 0;
  double void_fraction = 0;       // achieved 2D void fraction [-]
  double coordination_number = 0; // 2 bonds / particles
  double radius_scale = 1;        // final factor applied to the sampled radii
  std::size_t notch_particles_left = 0, notch_particles_right = 0;  // weak particles per notch
};

template <class Archive>
void describe(Archive& a, SpecimenReport& r) {  // checkpoints (state_archive.hpp)
  a("particles", r.particles), a("bonds", r.bonds), a("void_fraction", r.void_fraction);
  a("coordination_number", r.coordination_number), a("radius_scale", r.radius_scale);
  a("notch_particles_left", r.notch_particles_left), a("notch_particles_right", r.notch_particles_right);
}

// Weak particles of each notch (left: centre in the left half) of a specimen.
struct NotchCount {
  std::size_t left = 0, right = 0;
};
NotchCount count_notch_particles(const Specimen& specimen);

}  // namespace porodem

#include "model_parameters.hpp"

namespace porodem {

// Deterministic for a seed on every platform (specimen_generator.cpp, model-notes 1).
Specimen generate_specimen(const SpecimenParameters& params, SpecimenReport* report = nullptr);
// Every overlapping pair, U0 = R_a + R_b - |x_a - x_b|: the stress-free bonds
// (specimen_bonds.cpp); cost linear in the particle count.
BondTable find_bonds(const Specimen& specimen);
// Exact 2D void fraction of the specimen box (area not covered by the union of the disks).
double void_fraction(const Specimen& specimen);

}  // namespace porodem
