// Specimen exchange as CSV, so that the identical packing can be run in another DEM code:
// header `x,y,r,weak,role`, one particle per line, metres; weak 0/1; role 0 free,
// 1 bottom row, 2 top row, 3 fixed (bottom-middle). Doubles are written in the shortest
// form that reads back to the same bits.
//
// A specimen with a residual initial state (initial_state.hpp) adds a bond section after
// the particles: the header `a,b,u0,fs,broken`, one bond per line, a < b, sorted by (a, b),
// particle indices from 0 in file order; u0 the reference overlap [m] (its normal force is
// Kn (R_a + R_b - |x_b - x_a| - u0)), fs the shear force [N], broken 0/1. A file without
// the section (every file written before it existed) is bonded stress-free on reading.
#pragma once

#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "specimen/specimen.hpp"

namespace porodem {

// A malformed CSV: the message names the line ("line 12: ...").
class SpecimenFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void write_specimen_csv(std::ostream& out, const Specimen& specimen);

// Reads particles for the box [0, width] x [0, height] (the CSV carries no box). Every
// centre must lie inside the box, r > 0, weak in {0, 1}, role in {0, 1, 2, 3}; at least one
// bottom (or fixed) and one top particle. A bond section fills specimen.bonds.
// Throws SpecimenFormatError.
Specimen read_specimen_csv(std::istream& in, double width, double height);

}  // namespace porodem
