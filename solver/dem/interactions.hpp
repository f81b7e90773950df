// The DEM interactions as a structure of arrays. Entries [0, bonds) are the specimen's
// bonds in bond-table order; they stay in the list forever, intact or broken (a broken
// bond keeps its U0 and acts in compression only). Entries [bonds, size) are the contacts
// between never-bonded particles found by the Verlet list (U0 = 0), sorted by (a, b).
// Each particle reaches its interactions through a CSR adjacency in ascending index order,
// which fixes the order of every force sum.
#pragma once

#include <cstdint>
#include <vector>

#include "interaction_state.hpp"

namespace porodem {

struct Interactions {
  std::size_t bonds = 0;
  std::vector<std::int32_t> a, b;         // particles, a < b
  std::vector<std::uint8_t> state;        // kContact, kBonded, kBroken
  std::vector<double> u0;                 // reference overlap U0 [m]
  std::vector<double> kn, ks;             // Kn, Ks [N/m] (A3)
  std::vector<double> tensile_limit;      // T Rs^2 [N] (A6), bonds only
  std::vector<double> shear_limit;        // C Rs^2 [N] (A6), bonds only
  std::vector<double> fs;                 // tangential force along t = (-n_y, n_x) on a [N]
  // Results of the current step.
  std::vector<double> fn;                 // normal force [N], compression positive
  std::vector<double> fxa, fya;           // force on a [N] (b gets the opposite)
  std::vector<double> ta, tb;             // torque on a and on b [N m]
  std::vector<std::uint8_t> broke;        // BreakMode of a bond broken in this step, else 0
  // CSR adjacency: entries adj[adj_start[i] .. adj_start[i+1]) of particle i are 2k + side,
  // side 0 when i is a[k], 1 when i is b[k].
  std::vector<std::int32_t> adj_start, adj;
  std::uint64_t version = 0;              // bumped whenever the list is rebuilt

  std::size_t size() const { return a.size(); }
};

// Checkpoints (state_archive.hpp): the list, its shear state and this step's results.
template <class Archive>
void describe(Archive& a, Interactions& c) {
  a("bonds", c.bonds), a("a", c.a), a("b", c.b), a("state", c.state), a("u0", c.u0);
  a("kn", c.kn), a("ks", c.ks), a("tensile_limit", c.tensile_limit), a("shear_limit", c.shear_limit);
  a("fs", c.fs), a("fn", c.fn), a("fxa", c.fxa), a("fya", c.fya), a("ta", c.ta), a("tb", c.tb);
  a("broke", c.broke), a("adj_start", c.adj_start), a("adj", c.adj), a("version", c.version);
}

}  // namespace porodem
