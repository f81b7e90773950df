// The elastic modulus fit (solver/elastic_modulus.hpp).
#include "elastic_modulus.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace porodem {
namespace {

constexpr double kE = 12e9;  // [Pa]

double gauge_of(const CurvePoint& c) { return c.gauge_strain; }
double mean_of(const CurvePoint& c) { return 0.5 * (c.stress + c.stress_bottom); }

// A curve under a stress wave: the gauged middle follows E exactly once the wave has reached
// it (point 20), while the top row carries 0.3 f_t more than the middle until point 100.
std::vector<CurvePoint> wave_curve() {
  std::vector<CurvePoint> curve;
  for (int i = 0; i <= 200; ++i) {
    CurvePoint p;
    p.time = i * 1e-6;
    p.gauge_strain = i * 1e-6;
    const double middle = i < 20 ? 0.0 : kE * p.gauge_strain;
    const double lead = i < 100 ? 0.3 * kE * 200e-6 : 0.0;
    p.stress = middle + lead;       // the top row
    p.stress_bottom = middle - lead;  // the bottom row lags as much
    curve.push_back(p);
  }
  return curve;
}

TEST(ElasticModulus, BandIsChosenOnTheStressThatIsFitted) {
  const auto curve = wave_curve();
  const double peak = kE * 200e-6;
  // Chosen on the top row's stress, the band would be points 0-20, before the wave reached
  // the gauge, and the slope far from E.
  const double e = elastic_modulus(curve, peak, curve.back().time, gauge_of, mean_of);
  EXPECT_NEAR(e / kE, 1.0, 1e-9);
}

TEST(ElasticModulus, SlopeOfALinearCurveIsItsModulus) {
  std::vector<CurvePoint> curve;
  for (int i = 0; i <= 50; ++i) {
    CurvePoint p;
    p.time = i;
    p.strain = i * 2e-6;
    p.stress = 16e9 * p.strain;
    curve.push_back(p);
  }
  const double e = elastic_modulus(
      curve, curve.back().stress, curve.back().time, [](const CurvePoint& c) { return c.strain; },
      [](const CurvePoint& c) { return c.stress; });
  EXPECT_NEAR(e / 16e9, 1.0, 1e-12);
}

}  // namespace
}  // namespace porodem
