// A specimen: the packed, bonded particles of one tension or permeability test.
// Structure of arrays, SI units. Produced by generate_specimen() (specimen_generator.cpp)
// or read from CSV (specimen_csv.cpp); bonds are formed by bond_specimen().
#pragma once

#include <cstdint>
#include <vector>

namespace porodem {

enum class ParticleRole : std::uint8_t { free = 0, bottom = 1, top = 2, fixed = 3 };

struct Specimen {
  double width = 0, height = 0;       // W0, H0 [m]; the box is [0, W0] x [0, H0]
  std::vector<double> x, y, radius;   // centres and radii [m]
  std::vector<std::uint8_t> weak;     // 1: inside a notch, its bonds have C = T = 0
  std::vector<std::uint8_t> role;     // ParticleRole

  std::size_t size() const { return x.size(); }
};

// What the generator achieved (reported by `porodem specimen` and stored in results).
struct SpecimenReport {
  std::size_t particles = 0;
  std::size_t bonds = 0;
  double void_fraction = 0;       // achieved 2D void fraction [-]
  double coordination_number = 0; // 2 bonds / particles
  double radius_scale = 1;        // final factor applied to the sampled radii
};

}  // namespace porodem

#include "model_parameters.hpp"

namespace porodem {

// Every overlapping pair of a specimen, a < b, sorted by (a, b): the bonds at t = 0.
struct BondTable {
  std::vector<std::int32_t> a, b;
  std::vector<double> u0;  // reference overlap U0 = R_a + R_b - |x_a - x_b| [m]
  std::size_t size() const { return a.size(); }
};

// Deterministic for a seed on every platform (specimen_generator.cpp, model-notes 1).
Specimen generate_specimen(const SpecimenParameters& params, SpecimenReport* report = nullptr);
// Overlapping pairs (specimen_bonds.cpp); cost linear in the particle count.
BondTable find_bonds(const Specimen& specimen);
// Exact 2D void fraction of the specimen box (area not covered by the union of the disks).
double void_fraction(const Specimen& specimen);

}  // namespace porodem
