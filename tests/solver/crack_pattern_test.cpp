// The crack-cluster measure on hand-made break sets whose answer is known: a straight crack
// from notch to notch, a zig-zag of known length, two cracks, a crack that stops short, and
// bonds that share no particle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_pattern.hpp"

namespace porodem {
namespace {

// Particles in two rows (below and above y = 0.5) at x = 0.5, 1.5, ..., 9.5 over a width of
// 10; particle k is below, 10 + k above. Weak: the first and last of each row.
struct Specimen10 {
  std::vector<double> x, radius;
  std::vector<std::uint8_t> weak;
  Specimen10() {
    for (int row = 0; row < 2; ++row)
      for (int k = 0; k < 10; ++k) {
        x.push_back(k + 0.5);
        radius.push_back(0.5);
        weak.push_back(k == 0 || k == 9);
      }
  }
};

struct Breaks {
  std::vector<std::int32_t> bond, a, b;
  std::vector<double> x, y;
  void add(std::int32_t pa, std::int32_t pb, double bx, double by) {
    bond.push_back(static_cast<std::int32_t>(bond.size()) + 100);
    a.push_back(pa);
    b.push_back(pb);
    x.push_back(bx);
    y.push_back(by);
  }
};

CrackPattern measure(const Specimen10& s, const Breaks& br, double column = 1.0, double link = 1.0) {
  CrackInput in;
  in.width = 10;
  in.x = s.x.data();
  in.radius = s.radius.data();
  in.weak = s.weak.data();
  in.particles = s.x.size();
  in.bond = br.bond.data();
  in.particle_a = br.a.data();
  in.particle_b = br.b.data();
  in.break_x = br.x.data();
  in.break_y = br.y.data();
  in.breaks = br.bond.size();
  in.edge_reach = 1.0;
  in.link_distance = link;
  in.column_width = column;
  return find_crack_pattern(in);
}

// The bonds across the crack: below k to above k, and below k to above k + 1 (a zig-zag
// through shared particles, as a crack between two rows of bonded discs runs).
Breaks straight_crack(int from, int to, double y = 0.5) {
  Breaks br;
  for (int k = from; k <= to; ++k) {
    br.add(k, 10 + k, k + 0.5, y);
    if (k < to) br.add(k, 10 + k + 1, k + 1.0, y);
  }
  return br;
}

TEST(CrackPattern, StraightCrackBetweenTheNotchesIsOneSingleMacroCrack) {
  const Specimen10 s;
  const CrackPattern c = measure(s, straight_crack(0, 9));
  EXPECT_EQ(c.clusters, 1u);
  EXPECT_EQ(c.spanning_clusters, 1u);
  EXPECT_TRUE(c.spans_width);
  EXPECT_TRUE(c.joins_notches);
  EXPECT_TRUE(c.single_macro_crack);
  EXPECT_EQ(c.bonds.size(), 19u);
  EXPECT_DOUBLE_EQ(c.mean_height, 0.5);
  EXPECT_DOUBLE_EQ(c.height_range, 0.0);
  EXPECT_DOUBLE_EQ(c.tortuosity, 1.0);
}

TEST(CrackPattern, ZigZagProfileHasItsPolylineLength) {
  const Specimen10 s;
  Breaks br;
  // One break per column, alternating 0.5 above and below: each segment is sqrt(1 + 1).
  for (int k = 0; k < 10; ++k) br.add(k, 10 + k, k + 0.5, 5.0 + (k % 2 ? 0.5 : -0.5));
  for (int k = 0; k < 9; ++k) br.add(k, 10 + k + 1, k + 1.0, 5.0);  // joins them, on a column edge
  const CrackPattern c = measure(s, br, 1.0);
  // Columns now hold the zig-zag points and the joins (x = k + 1 falls in column k + 1).
  ASSERT_TRUE(c.single_macro_crack);
  EXPECT_DOUBLE_EQ(c.height_range, 1.0);
  EXPECT_GT(c.tortuosity, 1.0);
  // Profile: column 0 at 4.5; columns 1-9 average (5 +- 0.5, 5): 5.25, 4.75, ...
  double length = 0;
  double prev = 4.5;
  for (int k = 1; k < 10; ++k) {
    const double y = 0.5 * ((5.0 + (k % 2 ? 0.5 : -0.5)) + 5.0);
    length += std::hypot(1.0, y - prev);
    prev = y;
  }
  EXPECT_NEAR(c.tortuosity, length / 9.0, 1e-12);
}

TEST(CrackPattern, TwoSpanningCracksAreNotASingleOne) {
  Specimen10 s;
  // A third row, above: particles 20-29 at the same x.
  for (int k = 0; k < 10; ++k) {
    s.x.push_back(k + 0.5);
    s.radius.push_back(0.5);
    s.weak.push_back(0);
  }
  Breaks br = straight_crack(0, 9);
  // A second crack along the third row, 1.5 above the first: no shared particle, beyond the link.
  for (int k = 0; k < 9; ++k) br.add(20 + k, 20 + k + 1, k + 1.0, 2.0);
  const CrackPattern c = measure(s, br);
  EXPECT_EQ(c.clusters, 2u);
  EXPECT_EQ(c.spanning_clusters, 2u);
  EXPECT_TRUE(c.spans_width);
  EXPECT_TRUE(c.joins_notches);  // the larger one is the notch-to-notch crack
  EXPECT_EQ(c.bonds.size(), 19u);
  EXPECT_FALSE(c.single_macro_crack);
}

TEST(CrackPattern, CrackThatStopsShortDoesNotSpan) {
  const Specimen10 s;
  const CrackPattern c = measure(s, straight_crack(0, 6));
  EXPECT_EQ(c.spanning_clusters, 0u);
  EXPECT_FALSE(c.spans_width);
  EXPECT_FALSE(c.joins_notches);  // only the left notch
  EXPECT_FALSE(c.single_macro_crack);
  EXPECT_EQ(c.bonds.size(), 13u);  // the largest cluster stands in
}

TEST(CrackPattern, BondsThatShareNoParticleAreSeparateClusters) {
  const Specimen10 s;
  Breaks br;
  br.add(0, 10, 0.5, 0.5);
  br.add(2, 12, 2.5, 0.5);
  br.add(2, 13, 3.0, 0.5);
  const CrackPattern c = measure(s, br);
  EXPECT_EQ(c.clusters, 2u);
  EXPECT_EQ(c.bonds.size(), 2u);  // the larger: bonds 101 and 102
  EXPECT_EQ(c.bonds.front(), 101);
}

TEST(CrackPattern, BreaksWithinTheLinkDistanceJoinWithoutASharedParticle) {
  const Specimen10 s;
  Breaks br;
  // Two crack segments that share no particle, their facing break points 0.9 apart.
  for (int k = 0; k <= 4; ++k) br.add(k, 10 + k, k + 0.5, 0.5);
  for (int k = 5; k <= 9; ++k) br.add(k, 10 + k, k + 0.5 + 0.4, 0.5);  // 4.5 -> 5.9: 1.4 apart
  EXPECT_EQ(measure(s, br, 1.0, 1.0).clusters, 2u);   // within a segment, 1.0 apart: joined
  EXPECT_EQ(measure(s, br, 1.0, 0.5).clusters, 10u);  // nothing shared, nothing within 0.5
  const CrackPattern c = measure(s, br, 1.0, 1.5);
  EXPECT_EQ(c.clusters, 1u);
  EXPECT_TRUE(c.single_macro_crack);
}

TEST(CrackPattern, NoBreaksNoCrack) {
  const Specimen10 s;
  const CrackPattern c = measure(s, Breaks{});
  EXPECT_EQ(c.clusters, 0u);
  EXPECT_FALSE(c.single_macro_crack);
  EXPECT_TRUE(c.bonds.empty());
}

}  // namespace
}  // namespace porodem
