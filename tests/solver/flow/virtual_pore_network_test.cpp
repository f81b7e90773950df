#include "flow/virtual_pore_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "flow/pore_geometry.hpp"
#include "flow_test_support.hpp"
#include "model_parameters.hpp"
#include "specimen/specimen.hpp"

namespace porodem {
namespace {

test::Packing small_packing(std::uint64_t seed) {
  return test::lattice_packing(6e-3, 6e-3, 1.2e-3, 0.62e-3, 0.85e-3, 0.15, seed);
}

ParticleCoordinates coords(const test::Packing& p) { return {p.x, p.y, p.radius}; }

TEST(VirtualPoreNetwork, TopologyIsConsistent) {
  const auto p = small_packing(1);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  ASSERT_GT(net.pores(), 10u);
  EXPECT_EQ(net.face_pore.size(), net.faces());
  // Euler for a triangulated point set with h hull vertices: F = 2n - h - 2, E = 3n - h - 3.
  const std::size_t n = p.size() - net.hidden_particles;
  std::size_t hull = 0;
  for (std::size_t e = 0; e < net.edges(); ++e) hull += net.edge_right[e] < 0;
  EXPECT_EQ(net.faces(), 2 * n - hull - 2);
  EXPECT_EQ(net.edges(), 3 * n - hull - 3);
  EXPECT_EQ(net.channel_edge.size() + net.outer_edge.size() <= net.edges(), true);
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) {
    const auto e = net.channel_edge[k];
    EXPECT_GE(net.face_pore[net.edge_left[e]], 0);
    EXPECT_GE(net.face_pore[net.edge_right[e]], 0);
  }
  // Each face is counter-clockwise.
  for (std::size_t f = 0; f < net.faces(); ++f) {
    const auto a = net.face_a[f], b = net.face_b[f], c = net.face_c[f];
    EXPECT_GT((p.x[b] - p.x[a]) * (p.y[c] - p.y[a]) - (p.x[c] - p.x[a]) * (p.y[b] - p.y[a]), 0);
  }
  // Neighbour lists are symmetric.
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = net.neighbour_offset[i]; k < net.neighbour_offset[i + 1]; ++k)
      pairs.insert({static_cast<int>(i), net.neighbours[k]});
  for (auto [a, b] : pairs) EXPECT_TRUE(pairs.count({b, a}));
}

TEST(VirtualPoreNetwork, TrimmingOnlyTouchesTheHullLayer) {
  const auto p = small_packing(2);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  for (std::size_t f = 0; f < net.faces(); ++f) {
    if (net.face_pore[f] >= 0) continue;
    // A trimmed face has a particle within one spacing of the box edge.
    double m = 1e9;
    for (auto v : {net.face_a[f], net.face_b[f], net.face_c[f]})
      m = std::min({m, p.x[v], p.y[v], p.width - p.x[v], p.height - p.y[v]});
    EXPECT_LT(m, 1.2e-3);
  }
}

TEST(VirtualPoreNetwork, VoidOfAllFacesIsHullMinusUnion) {
  const auto p = small_packing(3);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  double faces_void = 0;
  for (std::size_t f = 0; f < net.faces(); ++f) faces_void += face_void_area(net, coords(p), f);
  // Sample: points inside some face and outside every disk.
  const int grid = 1500;
  double sampled = 0;
  const double h = p.width / grid;
  for (std::size_t f = 0; f < net.faces(); ++f) {
    const int v[3] = {net.face_a[f], net.face_b[f], net.face_c[f]};
    const double x0 = std::min({p.x[v[0]], p.x[v[1]], p.x[v[2]]}), x1 = std::max({p.x[v[0]], p.x[v[1]], p.x[v[2]]});
    const double y0 = std::min({p.y[v[0]], p.y[v[1]], p.y[v[2]]}), y1 = std::max({p.y[v[0]], p.y[v[1]], p.y[v[2]]});
    for (double x = (std::floor(x0 / h) + 0.5) * h; x < x1; x += h)
      for (double y = (std::floor(y0 / h) + 0.5) * h; y < y1; y += h) {
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const int a = v[k], b = v[(k + 1) % 3];
          inside = (p.x[b] - p.x[a]) * (y - p.y[a]) - (p.y[b] - p.y[a]) * (x - p.x[a]) >= 0;
        }
        if (!inside) continue;
        bool covered = false;
        for (std::size_t i = 0; i < p.size() && !covered; ++i)
          covered = (x - p.x[i]) * (x - p.x[i]) + (y - p.y[i]) * (y - p.y[i]) < p.radius[i] * p.radius[i];
        sampled += covered ? 0 : h * h;
      }
  }
  EXPECT_GT(faces_void, 0);
  EXPECT_NEAR(faces_void, sampled, 0.01 * sampled);
}

TEST(PoreGeometry, FirstOrderVolumesBetweenExactEvaluations) {
  auto p = small_packing(4);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  PoreGeometry g;
  compute_pore_geometry(net, coords(p), g);
  test::Random rng(21);
  for (double step : {1e-9, 1e-8, 1e-6}) {
    auto q = p;
    for (std::size_t i = 0; i < q.size(); ++i) {
      q.x[i] += step * rng.uniform(-1, 1);
      q.y[i] += step * rng.uniform(-1, 1);
    }
    PoreGeometry lin = g, exact;
    extrapolate_pore_geometry(net, coords(q), lin);
    compute_pore_geometry(net, coords(q), exact);
    int first_order_checked = 0;
    for (std::size_t i = 0; i < net.pores(); ++i) {
      const double err = std::fabs(lin.volume[i] - exact.volume[i]);
      const double change = std::fabs(exact.volume[i] - g.volume[i]);
      // Second order in the displacement [m2]...
      EXPECT_LT(err, 5 * step * step) << "pore " << i << " step " << step;
      // ...so it removes nearly all of a first-order change.
      if (change > 100 * step * step) {
        EXPECT_LT(err, 0.05 * change) << "pore " << i << " step " << step;
        ++first_order_checked;
      }
    }
    EXPECT_GT(first_order_checked, step <= 1e-8 ? 5 : 2) << "step " << step;
    EXPECT_LE(deformation_since_exact(net, g, coords(q)), 2 * std::sqrt(2.0) * step);
  }
  // A rigid translation changes nothing and does not count as deformation.
  auto t = p;
  for (auto& x : t.x) x += 3e-6;
  PoreGeometry lin = g;
  extrapolate_pore_geometry(net, coords(t), lin);
  for (std::size_t i = 0; i < net.pores(); ++i) EXPECT_NEAR(lin.volume[i], g.volume[i], 1e-20);
  EXPECT_LT(deformation_since_exact(net, g, coords(t)), 1e-15);
}

// Issue 20, lever 4: only the pores whose own particles moved relative to each other are
// evaluated again; they then equal a full exact evaluation, and the rest stay first order.
TEST(PoreGeometry, RefreshEvaluatesOnlyThePoresOfTheParticleThatMoved) {
  auto p = small_packing(4);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  PoreGeometry g;
  compute_pore_geometry(net, coords(p), g);
  const double distance = 1e-7;
  // A rigid translation deforms no pore.
  auto t = p;
  for (auto& x : t.x) x += 5e-6;
  PoreGeometry shifted = g;
  EXPECT_EQ(refresh_pore_geometry(net, coords(t), shifted, distance), 0u);
  // One interior particle moves by 3 distances: exactly the pores it bounds are evaluated.
  const std::size_t moved = p.size() / 2;
  auto q = p;
  q.x[moved] += 3 * distance;
  std::size_t bounded = 0;
  for (std::size_t i = 0; i < net.pores(); ++i)
    for (int k = 0; k < 6; ++k) bounded += g.volume_particle[6 * i + k] == static_cast<std::int32_t>(moved);
  ASSERT_GT(bounded, 2u);
  PoreGeometry refreshed = g, exact;
  EXPECT_EQ(refresh_pore_geometry(net, coords(q), refreshed, distance), bounded);
  compute_pore_geometry(net, coords(q), exact);
  for (std::size_t i = 0; i < net.pores(); ++i) {
    if (refreshed.evaluated[i]) {
      EXPECT_EQ(refreshed.volume[i], exact.volume[i]) << "pore " << i;
      EXPECT_EQ(refreshed.centroid_x[i], exact.centroid_x[i]) << "pore " << i;
    } else {
      EXPECT_EQ(refreshed.volume[i], g.volume[i]) << "pore " << i;  // its particles did not move
    }
  }
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) EXPECT_NEAR(refreshed.length[k], exact.length[k], 1e-18);
  // Nothing has moved since: no pore is due again.
  EXPECT_EQ(refresh_pore_geometry(net, coords(q), refreshed, distance), 0u);
  EXPECT_LE(deformation_since_exact(net, refreshed, coords(q)), 1e-18);
}

// Nearly collinear particles along a side give stacked slivers between the hull and the
// real boundary; the inner ones touch no hull particle. Seed 23 of the default specimen
// had a 16 mm sliver along its left side kept as a pore: its tiny width against its length
// made it a fluid spring far stiffer than any contact, and the coupled run diverged.
TEST(VirtualPoreNetwork, NoKeptPoreIsASliverAlongTheBoundary) {
  for (std::uint64_t seed : {23u, 21u}) {
    SpecimenParameters sp;
    sp.seed = seed;
    const Specimen spec = generate_specimen(sp);
    const auto net = build_pore_network(spec.x, spec.y, spec.radius);
    std::size_t kept = 0;
    for (std::size_t f = 0; f < net.faces(); ++f) {
      if (net.face_pore[f] < 0) continue;
      ++kept;
      const std::int32_t v[3] = {net.face_a[f], net.face_b[f], net.face_c[f]};
      for (int k = 0; k < 3; ++k) {
        const auto a = v[k], b = v[(k + 1) % 3];
        const double len = std::hypot(spec.x[a] - spec.x[b], spec.y[a] - spec.y[b]);
        EXPECT_LT(len, 3 * sp.d_max) << "seed " << seed << ", face " << f;
      }
    }
    // Only the outer layer goes: nearly every face of the packing stays a pore.
    EXPECT_GT(kept, 0.95 * static_cast<double>(net.faces())) << "seed " << seed;
  }
}

// A boundary pair whose circles nearly touch keeps its open/closed state through small
// motions (the face behind it does not appear at one remesh and vanish at the next), and
// changes it once the gap has crossed the margin.
TEST(VirtualPoreNetwork, NearlyTouchingBoundaryPairKeepsItsStateWithinTheMargin) {
  auto p = small_packing(4);
  const auto net0 = build_pore_network(p.x, p.y, p.radius);
  // An open hull edge: the face behind it is trimmed because of it.
  std::int32_t a = -1, b = -1;
  for (std::size_t e = 0; e < net0.edges() && a < 0; ++e)
    if (net0.edge_right[e] < 0 && net0.edge_open[e] && net0.face_pore[net0.edge_left[e]] < 0) {
      a = net0.edge_a[e];
      b = net0.edge_b[e];
    }
  ASSERT_GE(a, 0);
  const double s = p.radius[a] + p.radius[b];
  const double ux0 = p.x[b] - p.x[a], uy0 = p.y[b] - p.y[a], d0 = std::hypot(ux0, uy0);
  auto set_gap = [&](double gap) {
    p.x[b] = p.x[a] + ux0 / d0 * (s + gap);
    p.y[b] = p.y[a] + uy0 / d0 * (s + gap);
  };
  auto pair_open = [&](const PoreNetwork& net) {
    for (std::size_t e = 0; e < net.edges(); ++e)
      if ((net.edge_a[e] == a && net.edge_b[e] == b) || (net.edge_a[e] == b && net.edge_b[e] == a))
        return static_cast<int>(net.edge_open[e]);
    return -1;
  };
  const double delta = 0.1 * kOpenEdgeHysteresis * s;
  set_gap(delta);
  const auto open = build_pore_network(p.x, p.y, p.radius);
  ASSERT_EQ(pair_open(open), 1);
  set_gap(-delta);
  // Without history the pair closes and the trimming changes; with it nothing changes.
  const auto fresh = build_pore_network(p.x, p.y, p.radius);
  ASSERT_EQ(pair_open(fresh), 0);
  EXPECT_NE(fresh.trimmed_faces, open.trimmed_faces);
  const auto kept = build_pore_network(p.x, p.y, p.radius, &open);
  EXPECT_EQ(pair_open(kept), 1);
  EXPECT_EQ(kept.trimmed_faces, open.trimmed_faces);
  EXPECT_EQ(kept.pores(), open.pores());
  // Back and forth within the margin: still the same.
  set_gap(delta);
  const auto again = build_pore_network(p.x, p.y, p.radius, &kept);
  EXPECT_EQ(again.pores(), open.pores());
  // Past the margin the pair closes, and then stays closed within the margin.
  set_gap(-2 * kOpenEdgeHysteresis * s);
  const auto closed = build_pore_network(p.x, p.y, p.radius, &again);
  EXPECT_EQ(pair_open(closed), 0);
  set_gap(delta);
  const auto still_closed = build_pore_network(p.x, p.y, p.radius, &closed);
  EXPECT_EQ(pair_open(still_closed), 0);
}

}  // namespace
}  // namespace porodem
