// The crack pattern at the end of a tension run: clusters of broken bonds and the
// macro-crack among them (docs/MODEL.md section 4, "Crack pattern"; the paper's outcome,
// section 4: "a single macrocrack of a sinusoidal shape between two opposing material flaws").
//
// A crack cluster is a connected set of broken bonds, two broken bonds being adjacent when
// they share a particle or their break points lie within `link_distance` (d_max: a crack
// also runs through gaps between particles that were never bonded, so consecutive breaks
// along it need not share a particle). The macro-crack is the cluster that spans the width
// with the most broken bonds (none spans: the largest cluster).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace porodem {

// Plain data in, SI units. Particle arrays are of one length (positions at the end of the
// run); break arrays are of one length, one row per broken bond.
struct CrackInput {
  double width = 0;                    // W0 [m]
  const double* x = nullptr;           // particle centres [m]
  const double* radius = nullptr;      // [m]
  const std::uint8_t* weak = nullptr;  // 1: a notch particle
  std::size_t particles = 0;
  const std::int32_t* bond = nullptr;  // index of the broken bond
  const std::int32_t* particle_a = nullptr;
  const std::int32_t* particle_b = nullptr;
  const double* break_x = nullptr;     // contact point where the bond broke [m]
  const double* break_y = nullptr;
  std::size_t breaks = 0;
  double edge_reach = 0;    // a cluster touches a side edge within this distance [m] (d_max)
  double link_distance = 0; // break points this close are adjacent [m] (d_max); 0: shared particles only
  double column_width = 0;  // profile column width for the tortuosity [m] (2 d50)
  // true: the macro-crack is the spanning cluster with the most breaks (tension); false:
  // the cluster with the most breaks, spanning or not (compression, issue 22).
  bool prefer_spanning = true;
};

struct CrackPattern {
  std::size_t clusters = 0;             // crack clusters (of at least one broken bond)
  std::size_t spanning_clusters = 0;    // clusters reaching both side edges
  bool spans_width = false;             // the macro-crack reaches both side edges
  bool joins_notches = false;           // it holds a broken bond of each notch
  bool single_macro_crack = false;      // spans, joins the notches, and is the only spanning one
  std::vector<std::int32_t> bonds;      // the macro-crack's broken bonds, ascending
  double mean_height = 0;               // mean y of its break points [m]
  double height_range = 0;              // max - min y of its break points [m]
  double tortuosity = 0;                // profile length / horizontal extent [-], 0 if < 2 columns
};

CrackPattern find_crack_pattern(const CrackInput& in);

}  // namespace porodem
