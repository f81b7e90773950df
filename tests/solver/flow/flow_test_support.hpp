// Shared helpers of the pore-fluid tests: reference data files (tests/data) and small
// hand-built particle packings.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "flow/pore_mass_balance.hpp"

namespace porodem::test {

// "key value" lines (and "# comments") -> map. Rows with more columns: see read_rows.
inline std::map<std::string, double> read_values(const std::string& file) {
  std::ifstream in(std::string(PORODEM_TEST_DATA) + "/" + file);
  if (!in) throw std::runtime_error("cannot read test data " + file);
  std::map<std::string, double> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    double v = 0;
    if (s >> key >> v) out[key] = v;
  }
  return out;
}

inline std::vector<std::vector<std::string>> read_rows(const std::string& file) {
  std::ifstream in(std::string(PORODEM_TEST_DATA) + "/" + file);
  if (!in) throw std::runtime_error("cannot read test data " + file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<std::string> row;
    std::string w;
    while (s >> w) row.push_back(w);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

// Water and air at 20 C (Peng-Robinson, cavitation off).
inline const PhaseEos& eos() {
  static const PhaseEos e(293.15);
  return e;
}

// Two fluid cells of volumes v1, v2 at pressures p1, p2 and liquid fractions alpha1,
// alpha2, joined by one channel of aperture h and length l.
struct TwoPores {
  FluidCells cells;
  FluidChannels ch;
  TwoPores(double v1, double v2, double p1, double p2, double alpha1, double alpha2, double h,
           double l) {
    cells.resize(2);
    ch.resize(1);
    const double ps[2] = {p1, p2}, vs[2] = {v1, v2}, as[2] = {alpha1, alpha2};
    for (int i = 0; i < 2; ++i) {
      cells.volume[i] = vs[i];
      cells.water_mass[i] = as[i] * eos().liquid.density(ps[i]) * vs[i];
      cells.air_mass[i] = (1 - as[i]) * eos().gas.density(ps[i]) * vs[i];
      cells.liquid_fraction[i] = as[i];
      cells.liquid_density[i] = eos().liquid.density(ps[i]);
      cells.gas_density[i] = eos().gas.density(ps[i]);
    }
    update_states(eos(), cells);
    ch.cell_a[0] = 0;
    ch.cell_b[0] = 1;
    ch.aperture[0] = h;
    ch.length[0] = l;
  }
};

// splitmix64: a portable deterministic stream of uniform doubles in [0, 1).
struct Random {
  std::uint64_t state;
  explicit Random(std::uint64_t seed) : state(seed) {}
  double uniform() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

struct Packing {
  double width = 0, height = 0;
  std::vector<double> x, y, radius;
  std::size_t size() const { return x.size(); }
};

// A jittered triangular lattice of overlapping disks filling [0, width] x [0, height]:
// spacing s, radii uniform in [r_min, r_max], centres jittered by up to `jitter` x s.
// With r_min >= s / 2 neighbouring disks overlap and the void fraction is a few percent.
inline Packing lattice_packing(double width, double height, double spacing, double r_min,
                               double r_max, double jitter, std::uint64_t seed) {
  Packing p;
  p.width = width;
  p.height = height;
  Random rng(seed);
  const double dy = spacing * std::sqrt(3.0) / 2.0;
  const int rows = static_cast<int>(std::floor((height - spacing) / dy)) + 1;
  for (int j = 0; j < rows; ++j) {
    const double y0 = 0.5 * spacing + j * dy;
    const double x_start = 0.5 * spacing + ((j % 2) ? 0.5 * spacing : 0.0);
    for (double x0 = x_start; x0 <= width - 0.5 * spacing + 1e-12; x0 += spacing) {
      p.x.push_back(x0 + jitter * spacing * rng.uniform(-1, 1));
      p.y.push_back(y0 + jitter * spacing * rng.uniform(-1, 1));
      p.radius.push_back(rng.uniform(r_min, r_max));
    }
  }
  return p;
}

// Equal disks on a square lattice: every lattice square has four cocircular corners, so the
// (regular = Delaunay, equal weights) triangulation flips a diagonal at the smallest
// perturbation. Used to make remeshing change faces all the time. r / s = 0.55 makes the
// side neighbours overlap and leaves a void in every square.
inline Packing square_packing(int columns, int rows, double spacing, double radius) {
  Packing p;
  p.width = columns * spacing;
  p.height = rows * spacing;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      p.x.push_back((i + 0.5) * spacing);
      p.y.push_back((j + 0.5) * spacing);
      p.radius.push_back(radius);
    }
  return p;
}

}  // namespace porodem::test
