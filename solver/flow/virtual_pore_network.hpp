// The virtual pore network (paper section 2.2, Appendix B; model-notes section 3): the
// faces of the 2D regular (weighted Delaunay) triangulation of the particle centres with
// weights R^2, trimmed at the specimen boundary. One virtual pore (VP) per kept face; one
// channel per edge shared by two kept faces.
//
// Trimming rule: a face is dropped when its void is part of the open space outside the
// specimen, i.e. when it can be reached from the outside (the infinite face) by crossing
// only open edges (edges whose two circles do not overlap, so that their gap leads outside),
// every face on the way being in the outer layer: it has a particle on the convex hull, or it
// is a sliver (its orthogonal circle is larger than its largest disk: nearly collinear
// boundary particles give stacked slivers, the inner ones touching no hull particle). An
// edge whose circles overlap is closed: the segment between two overlapping circles'
// centres is covered by the two disks, so a face behind it holds an enclosed pore. The
// outer-layer condition keeps the flood at the boundary, so a chain of gaps cannot drain
// the interior.
//
// Open-edge hysteresis: a pair whose circles nearly touch would flip between open and closed
// with every small motion, and the face behind it would appear at one remesh and vanish at
// the next. Given the previous network, a pair keeps its state until its gap
// |c_a - c_b| - (R_a + R_b) has crossed the other side of a margin of
// kOpenEdgeHysteresis (R_a + R_b); a pair new to the network is open when its gap is > 0.
//
// Topology only: coordinates change every step and the geometry (void areas, lengths,
// apertures, forces) is evaluated from the current positions by pore_geometry.
// CGAL is included only in virtual_pore_network.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace porodem {

struct PoreNetwork {
  // Every finite face of the triangulation, counter-clockwise.
  std::vector<std::int32_t> face_a, face_b, face_c;
  // Per face and edge k (the edge opposite vertex k): the particle on the other side
  // (the neighbouring face's third vertex), -1 on the convex hull. Three per face.
  std::vector<std::int32_t> face_apex;
  std::vector<std::int32_t> face_pore;   // pore index, or -1 for a trimmed face
  std::vector<std::int32_t> pore_face;   // pore -> face

  // Every finite edge (a, b): the face on the left of a -> b and on the right (-1 = none).
  std::vector<std::int32_t> edge_a, edge_b, edge_left, edge_right;
  std::vector<std::int32_t> channel_edge;  // edges with a pore on both sides
  std::vector<std::int32_t> outer_edge;    // edges with a pore on exactly one side
  std::vector<std::uint8_t> edge_open;     // per edge: 1 open (the trimming rule's test)

  // Neighbours of each particle in the triangulation (CSR), with the edge to each.
  std::vector<std::int32_t> neighbour_offset, neighbours, neighbour_edge;
  // Faces incident to each particle (CSR).
  std::vector<std::int32_t> incident_offset, incident_face;

  std::size_t hidden_particles = 0;  // weighted points the regular triangulation hides
  std::size_t trimmed_faces = 0;

  std::size_t faces() const { return face_a.size(); }
  std::size_t pores() const { return pore_face.size(); }
  std::size_t edges() const { return edge_a.size(); }
};

// Checkpoints (state_archive.hpp): the triangulation, whose edge_open carries the
// opening hysteresis into the next one.
template <class Archive>
void describe(Archive& a, PoreNetwork& n) {
  a("face_a", n.face_a), a("face_b", n.face_b), a("face_c", n.face_c), a("face_apex", n.face_apex);
  a("face_pore", n.face_pore), a("pore_face", n.pore_face);
  a("edge_a", n.edge_a), a("edge_b", n.edge_b), a("edge_left", n.edge_left), a("edge_right", n.edge_right);
  a("channel_edge", n.channel_edge), a("outer_edge", n.outer_edge), a("edge_open", n.edge_open);
  a("neighbour_offset", n.neighbour_offset), a("neighbours", n.neighbours), a("neighbour_edge", n.neighbour_edge);
  a("incident_offset", n.incident_offset), a("incident_face", n.incident_face);
  a("hidden_particles", n.hidden_particles), a("trimmed_faces", n.trimmed_faces);
}

inline constexpr double kOpenEdgeHysteresis = 0.01;  // [-], of R_a + R_b

// Triangulates the particles (x, y, radius: equal lengths, metres). `previous`: the network
// of the last triangulation (same particle numbering), for the open-edge hysteresis.
PoreNetwork build_pore_network(std::span<const double> x, std::span<const double> y,
                               std::span<const double> radius,
                               const PoreNetwork* previous = nullptr);

}  // namespace porodem
