// Two bonded particles against the contact law (A1-A6): normal stiffness, tensile breakage
// at exactly T Rs^2, shear breakage at C Rs^2 + Fn tan(mu), the friction limit and no
// tension after breakage, weak bonds, and never-bonded contacts (U0 = 0).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "dem/cohesive_contact.hpp"
#include "dem/dem_model.hpp"
#include "result_sink.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

struct TwoParticles {
  double ra, rb, u0, dt = 2e-8;
  ContactParameters cp;
  std::unique_ptr<DemModel> dem;

  explicit TwoParticles(bool bonded = true, bool weak = false, double gap = 0.0) {
    const auto& ref = test::reference()["two_particles"];
    ra = ref["radius_a_m"].get<double>();
    rb = ref["radius_b_m"].get<double>();
    u0 = ref["overlap_m"].get<double>();
    cp.damping = 0.0;
    Specimen s;
    s.width = s.height = 0.01;
    s.x = {0.004, 0.004 + ra + rb - (bonded ? u0 : -gap)};
    s.y = {0.005, 0.005};
    s.radius = {ra, rb};
    s.weak = {static_cast<std::uint8_t>(weak), 0};
    s.role = {0, 0};
    const BondTable bonds = bonded ? find_bonds(s) : BondTable{};
    dem = std::make_unique<DemModel>(s, bonds, cp, 1);
    // Both particles are driven: velocities prescribed, no spin.
    auto& p = dem->particles();
    p.fix_x = {1, 1};
    p.fix_y = {1, 1};
  }
  ParticleState& p() { return dem->particles(); }
  const Interactions& c() const { return dem->interactions(); }
  double kn() const { return normal_stiffness(cp.modulus, ra, rb); }
  double rs2() const { return std::min(ra, rb) * std::min(ra, rb); }
  double tan_mu() const { return std::tan(cp.friction_angle); }
  void forces() {
    p().spin = {0.0, 0.0};
    dem->compute_forces(dt);
  }
  void step() {
    forces();
    dem->advance(dt);
  }
};

TEST(CohesiveContact, NormalStiffnessA3) {
  TwoParticles t;
  const double tol = test::reference()["two_particles"]["stiffness_rel_tolerance"].get<double>();
  ASSERT_EQ(t.c().bonds, 1u);
  EXPECT_NEAR(t.c().kn[0], 27e9 * 2 * t.ra * t.rb / (t.ra + t.rb), 1e-6);
  EXPECT_NEAR(t.c().ks[0], 0.2 * t.c().kn[0], 1e-6);
  t.forces();
  EXPECT_EQ(t.c().fn[0], 0.0);  // stress-free at U0
  for (double delta : {-2e-6, 2e-7, 3.5e-7}) {  // T Rs^2 / Kn is 3.8e-7 m
    t.p().x[1] += delta;
    t.forces();
    const double want = -t.kn() * delta;  // separation is tension (negative)
    EXPECT_NEAR(t.c().fn[0], want, tol * std::fabs(want));
    EXPECT_NEAR(t.p().fx[0], -want, tol * std::fabs(want));
    EXPECT_NEAR(t.p().fx[1], want, tol * std::fabs(want));
    EXPECT_EQ(t.c().state[0], kBonded);
    t.p().x[1] -= delta;
  }
}

TEST(CohesiveContact, TensileBreakageAtExactlyTRs2) {
  TwoParticles t;
  const double v = 1e-3;  // separation speed [m/s]
  t.p().vx[1] = v;
  const double limit = t.cp.tensile_strength * t.rs2();
  double max_tension = 0;
  bool broke = false;
  for (int s = 0; s < 1000000 && !broke; ++s) {
    t.forces();
    if (!t.dem->broken_now().empty()) {
      broke = true;
      EXPECT_EQ(t.c().broke[0], static_cast<std::uint8_t>(BreakMode::tension));
      EXPECT_EQ(t.c().state[0], kBroken);
      EXPECT_EQ(t.c().fn[0], 0.0);
    } else {
      max_tension = std::max(max_tension, -t.c().fn[0]);
    }
    t.dem->advance(t.dt);
  }
  ASSERT_TRUE(broke);
  // The last intact step carried at most T Rs^2 and at least one increment less.
  EXPECT_LE(max_tension, limit);
  EXPECT_GT(max_tension, limit - 1.0001 * t.kn() * v * t.dt);
  EXPECT_LT(t.kn() * v * t.dt, 1e-3 * limit);  // the bracket is tight
}

TEST(CohesiveContact, ShearBreakageAtCRs2PlusFnTanMuThenFriction) {
  TwoParticles t;
  const double tol = test::reference()["two_particles"]["friction_rel_tolerance"].get<double>();
  // Compress by 5 um (Fn = Kn 5e-6, about 79 N), then slide sideways.
  t.p().x[1] -= 5e-6;
  const double v = 2e-3;
  t.p().vy[1] = v;
  double last_fs = 0, last_limit = 0;
  bool broke = false;
  int s = 0;
  for (; s < 2000000 && !broke; ++s) {
    t.forces();
    if (!t.dem->broken_now().empty()) {
      broke = true;
      EXPECT_EQ(t.c().broke[0], static_cast<std::uint8_t>(BreakMode::shear));
    } else {
      last_fs = std::fabs(t.c().fs[0]);
      last_limit = t.cp.cohesion * t.rs2() + t.c().fn[0] * t.tan_mu();
      ASSERT_LE(last_fs, last_limit);
    }
    t.dem->advance(t.dt);
  }
  ASSERT_TRUE(broke);
  EXPECT_GT(t.c().fn[0], 0.0);
  // Intact up to the limit, within one shear increment.
  EXPECT_GT(last_fs, last_limit - 1.0001 * t.c().ks[0] * v * t.dt);
  // After breakage the contact slides: |Fs| = Fn tan(mu) exactly, still in compression.
  for (int k = 0; k < 200; ++k) {
    t.step();
    ASSERT_EQ(t.c().state[0], kBroken);
    const double fn = t.c().fn[0];
    ASSERT_GT(fn, 0.0);
    EXPECT_NEAR(std::fabs(t.c().fs[0]), fn * t.tan_mu(), tol * fn * t.tan_mu());
  }
}

TEST(CohesiveContact, NoTensionAfterBreakageAndU0Kept) {
  TwoParticles t;
  t.p().vx[1] = 5e-3;
  while (t.c().state[0] == kBonded) t.step();
  t.forces();
  EXPECT_EQ(t.c().fn[0], 0.0);
  // Apart but still overlapping (U < U0): no force at all.
  t.p().vx[1] = 0.0;
  const double d_ref = t.ra + t.rb - t.u0;
  t.p().x[1] = t.p().x[0] + d_ref + 1e-6;
  t.forces();
  EXPECT_EQ(t.c().fn[0], 0.0);
  EXPECT_EQ(t.p().fx[0], 0.0);
  EXPECT_EQ(t.p().fy[1], 0.0);
  // Closed beyond U0: compression Kn (U - U0), measured from the kept U0.
  t.p().x[1] = t.p().x[0] + d_ref - 2e-6;
  t.forces();
  EXPECT_NEAR(t.c().fn[0], t.kn() * 2e-6, 1e-9 * t.kn() * 2e-6);
  EXPECT_EQ(t.c().state[0], kBroken);
}

TEST(CohesiveContact, WeakBondHasNoStrength) {
  TwoParticles t(true, true);
  EXPECT_EQ(t.c().tensile_limit[0], 0.0);
  EXPECT_EQ(t.c().shear_limit[0], 0.0);
  t.p().x[1] += 1e-9;
  t.forces();
  EXPECT_EQ(t.c().state[0], kBroken);
  EXPECT_EQ(t.c().broke[0], static_cast<std::uint8_t>(BreakMode::tension));
}

TEST(CohesiveContact, NewContactMeasuredFromZeroOverlap) {
  TwoParticles t(false, false, 1e-6);
  ASSERT_EQ(t.c().bonds, 0u);
  t.p().vx[1] = -5e-2;
  double u = 0;
  for (int s = 0; s < 20000 && u < 3e-6; ++s) {
    t.step();
    u = t.ra + t.rb - (t.p().x[1] - t.p().x[0]);
  }
  t.forces();
  ASSERT_EQ(t.c().size(), 1u);
  EXPECT_EQ(t.c().state[0], kContact);
  u = t.ra + t.rb - (t.p().x[1] - t.p().x[0]);
  EXPECT_NEAR(t.c().fn[0], t.kn() * u, 1e-6 * t.kn() * u);
}

}  // namespace
}  // namespace porodem
