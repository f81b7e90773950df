// Specimen generator (model-notes 1). Random placement at low density, then frictionless
// compaction inside four rigid walls by growing every radius by one common factor s until
// the exact 2D void fraction (union_area.hpp) reaches the target, relaxation at that s,
// and removal of the walls. The bonds (specimen_bonds.cpp) are then formed at the current
// overlaps, so the packing is stress-free whatever compressive state it was left in.
//
// The particle count is chosen so that s ends near 1 (the sampled diameters stay in
// [d_min, d_max] as far as possible): a first compaction measures the disk-area fraction
// that the target void fraction needs, a second one (if s was off by more than 1 %)
// uses it. Only +, -, *, / and sqrt act on the packing, in a fixed serial order, and the
// measured void fractions are quantised to 2^-32 before they steer anything, so a seed
// gives the same specimen on every IEEE-754 platform.
//
// The compaction runs in its own units (lengths / mean diameter, unit contact stiffness,
// mass ~ r^2); they have no physical meaning, only the final geometry does.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "specimen/portable_random.hpp"
#include "specimen/specimen.hpp"
#include "specimen/union_area.hpp"
#include "dem/cell_grid.hpp"

namespace porodem {
namespace {

constexpr double kDamping = 0.7;          // Cundall damping of the compaction dynamics
constexpr double kSkin = 0.1;             // pair-list skin [mean diameters]
constexpr double kInitialFill = 0.5;      // disk-area fraction of the random placement
constexpr double kGrowthFast = 1.0e-4;    // radius growth per step far from the target
constexpr double kGrowthSlow = 2.5e-5;    // ... within 1 point of it
constexpr int kCheckEvery = 50;           // steps between void-fraction checks while growing
constexpr int kRelaxSteps = 1500;
constexpr int kAdjustSteps = 300;

double quantised(double v) { return std::nearbyint(v * 0x1.0p32) * 0x1.0p-32; }

struct Packing {
  double width = 0, height = 0;  // box [mean diameters]
  std::vector<double> x, y, r0, vx, vy, fx, fy, inv_m;
  double s = 1;                  // common radius factor: radius = s r0
  // Pair list with skin.
  std::vector<std::int32_t> pa, pb;
  std::vector<double> bx, by;    // positions at the last pair-list build
  double s_built = 0;
  double r0_max = 0;
  CellGrid grid;
  std::vector<double> scratch_r;

  std::size_t size() const { return x.size(); }

  void build_pairs() {
    const std::size_t n = size();
    grid.build(x.data(), y.data(), n, 2.0 * s * r0_max + kSkin);
    pa.clear();
    pb.clear();
    std::vector<std::int32_t> near;
    for (std::size_t i = 0; i < n; ++i) {
      near.clear();
      grid.for_each_near(x[i], y[i], [&](std::int32_t j) {
        if (static_cast<std::size_t>(j) > i) near.push_back(j);
      });
      std::sort(near.begin(), near.end());
      for (std::int32_t j : near) {
        const double dx = x[j] - x[i], dy = y[j] - y[i], reach = s * (r0[i] + r0[j]) + kSkin;
        if (dx * dx + dy * dy < reach * reach) {
          pa.push_back(static_cast<std::int32_t>(i));
          pb.push_back(j);
        }
      }
    }
    bx = x;
    by = y;
    s_built = s;
  }

  void maybe_rebuild() {
    double d2 = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      const double dx = x[i] - bx[i], dy = y[i] - by[i];
      d2 = std::max(d2, dx * dx + dy * dy);
    }
    if (2.0 * std::sqrt(d2) + 2.0 * (s - s_built) * r0_max > kSkin) build_pairs();
  }

  void step(double dt) {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    for (std::size_t k = 0; k < pa.size(); ++k) {
      const std::size_t i = pa[k], j = pb[k];
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double d2 = dx * dx + dy * dy, reach = s * (r0[i] + r0[j]);
      if (d2 >= reach * reach || d2 == 0.0) continue;
      const double d = std::sqrt(d2);
      const double f = (reach - d) / d;  // unit stiffness
      fx[i] -= f * dx;
      fy[i] -= f * dy;
      fx[j] += f * dx;
      fy[j] += f * dy;
    }
    for (std::size_t i = 0; i < size(); ++i) {
      const double r = s * r0[i];
      if (x[i] < r) fx[i] += r - x[i];
      if (x[i] > width - r) fx[i] -= x[i] + r - width;
      if (y[i] < r) fy[i] += r - y[i];
      if (y[i] > height - r) fy[i] -= y[i] + r - height;
    }
    for (std::size_t i = 0; i < size(); ++i) {
      double f = fx[i];
      if (f * vx[i] > 0) f *= 1.0 - kDamping;
      else if (f * vx[i] < 0) f *= 1.0 + kDamping;
      vx[i] += f * inv_m[i] * dt;
      f = fy[i];
      if (f * vy[i] > 0) f *= 1.0 - kDamping;
      else if (f * vy[i] < 0) f *= 1.0 + kDamping;
      vy[i] += f * inv_m[i] * dt;
      x[i] += vx[i] * dt;
      y[i] += vy[i] * dt;
    }
    maybe_rebuild();
  }

  double void_fraction_now() {
    scratch_r.resize(size());
    for (std::size_t i = 0; i < size(); ++i) scratch_r[i] = s * r0[i];
    return quantised(1.0 - union_area_in_box(x.data(), y.data(), scratch_r.data(), size(), width,
                                             height) / (width * height));
  }

  double disk_fraction() const {
    double a = 0;
    for (double r : r0) a += r * r;
    return std::numbers::pi * s * s * a / (width * height);
  }
};

struct Compaction {
  Packing packing;
  double void_fraction = 1;
};

Compaction compact(const SpecimenParameters& p, std::size_t n) {
  const double unit = 0.5 * (p.d_min + p.d_max);
  Packing pk;
  pk.width = p.width / unit;
  pk.height = p.height / unit;
  PortableRandom rng(p.seed);
  pk.x.resize(n);
  pk.y.resize(n);
  pk.r0.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pk.r0[i] = 0.5 * rng.uniform(p.d_min, p.d_max) / unit;
    pk.x[i] = rng.uniform(0.0, pk.width);
    pk.y[i] = rng.uniform(0.0, pk.height);
  }
  pk.vx.assign(n, 0.0);
  pk.vy.assign(n, 0.0);
  pk.fx.assign(n, 0.0);
  pk.fy.assign(n, 0.0);
  pk.inv_m.resize(n);
  double r0_min = pk.r0[0];
  for (std::size_t i = 0; i < n; ++i) {
    pk.inv_m[i] = 1.0 / (pk.r0[i] * pk.r0[i]);
    r0_min = std::min(r0_min, pk.r0[i]);
    pk.r0_max = std::max(pk.r0_max, pk.r0[i]);
  }
  pk.s = 1.0;
  pk.s = std::sqrt(kInitialFill / pk.disk_fraction());
  // Stable for unit stiffness, mass r0_min^2 and about six neighbours.
  const double dt = 0.25 * r0_min;
  pk.build_pairs();

  const double target = p.porosity;
  // Growth: fast, then slow within 1 point of the target, until just below it.
  // slope: d phi / (d s / s), measured between checks.
  double phi = 1.0, phi_prev = 1.0, s_prev = pk.s, slope = -1.0;
  int since_check = 0;
  for (long step = 0; step < 2000000; ++step) {
    const double g = (phi - target > 0.01) ? kGrowthFast : kGrowthSlow;
    pk.s *= 1.0 + g;
    pk.step(dt);
    if (++since_check < kCheckEvery || pk.disk_fraction() < 0.8) continue;
    since_check = 0;
    phi = pk.void_fraction_now();
    if (phi_prev < 1.0 && pk.s > s_prev) slope = quantised((phi - phi_prev) / (pk.s / s_prev - 1.0));
    phi_prev = phi;
    s_prev = pk.s;
    if (phi <= target + 5e-4) break;
  }
  // Relax at fixed s, then correct s by Newton steps on phi(ln s) with the growth slope.
  for (int pass = 0; pass < 6; ++pass) {
    for (int k = 0; k < kRelaxSteps; ++k) pk.step(dt);
    phi = pk.void_fraction_now();
    if (std::fabs(phi - target) < 2e-4 || slope >= 0) break;
    const double factor = 1.0 + quantised((target - phi) / slope);
    const double s_start = pk.s, s_goal = pk.s * factor;
    for (int k = 0; k < kAdjustSteps; ++k) {
      pk.s = s_start + (s_goal - s_start) * (k + 1) / kAdjustSteps;
      pk.step(dt);
    }
  }
  Compaction c;
  c.packing = std::move(pk);
  c.void_fraction = phi;
  return c;
}

// Interleaves the bits of two 16-bit cell coordinates (Morton / Z order).
std::uint32_t morton(std::uint32_t cx, std::uint32_t cy) {
  auto spread = [](std::uint32_t v) {
    v &= 0xffff;
    v = (v | (v << 8)) & 0x00ff00ff;
    v = (v | (v << 4)) & 0x0f0f0f0f;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(cx) | (spread(cy) << 1);
}

// Numbers the particles along a Z-order curve of d_max cells, so that neighbours are close
// in memory (the DEM's per-interaction loads then hit the cache on large specimens).
void order_spatially(Specimen& s, double cell) {
  const std::size_t n = s.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::uint32_t>(std::max(0.0, std::floor(s.x[i] / cell)));
    const auto cy = static_cast<std::uint32_t>(std::max(0.0, std::floor(s.y[i] / cell)));
    key[i] = {morton(cx, cy), static_cast<std::uint32_t>(i)};
  }
  std::sort(key.begin(), key.end());
  Specimen t = s;
  for (std::size_t k = 0; k < n; ++k) {
    t.x[k] = s.x[key[k].second];
    t.y[k] = s.y[key[k].second];
    t.radius[k] = s.radius[key[k].second];
  }
  s = std::move(t);
}

void assign_roles_and_notches(Specimen& s, const SpecimenParameters& p) {
  const std::size_t n = s.size();
  s.weak.assign(n, 0);
  s.role.assign(n, static_cast<std::uint8_t>(ParticleRole::free));
  // A boundary row: particles whose rim reaches within a fifth of d_min of the edge.
  const double row = 0.2 * p.d_min;
  std::size_t middle = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.y[i] - s.radius[i] <= row) {
      s.role[i] = static_cast<std::uint8_t>(ParticleRole::bottom);
      if (middle == n || std::fabs(s.x[i] - 0.5 * s.width) < std::fabs(s.x[middle] - 0.5 * s.width))
        middle = i;
    } else if (s.y[i] + s.radius[i] >= s.height - row) {
      s.role[i] = static_cast<std::uint8_t>(ParticleRole::top);
    }
    const bool in_notch_x = s.x[i] <= p.notch_depth || s.x[i] >= s.width - p.notch_depth;
    if (p.notch_particles == 0 && p.notch_depth > 0 && in_notch_x &&
        std::fabs(s.y[i] - 0.5 * s.height) <= 0.5 * p.notch_height)
      s.weak[i] = 1;
  }
  if (middle < n) s.role[middle] = static_cast<std::uint8_t>(ParticleRole::fixed);
  if (p.notch_particles > 0) {
    // A notch of a given particle count: the band's particles nearest each side edge, by
    // distance of the centre from the edge (ties by index), so the flaw grows inward.
    std::vector<std::pair<double, std::size_t>> left, right;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::fabs(s.y[i] - 0.5 * s.height) > 0.5 * p.notch_height) continue;
      if (s.x[i] < 0.5 * s.width) left.emplace_back(s.x[i], i);
      else right.emplace_back(s.width - s.x[i], i);
    }
    for (auto* side : {&left, &right}) {
      std::sort(side->begin(), side->end());
      const std::size_t take = std::min<std::size_t>(side->size(), static_cast<std::size_t>(p.notch_particles));
      for (std::size_t k = 0; k < take; ++k) s.weak[(*side)[k].second] = 1;
    }
  }
}

}  // namespace

NotchCount count_notch_particles(const Specimen& s) {
  NotchCount c;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.weak[i]) (s.x[i] < 0.5 * s.width ? c.left : c.right)++;
  return c;
}

Specimen generate_specimen(const SpecimenParameters& p, SpecimenReport* report) {
  const double unit = 0.5 * (p.d_min + p.d_max);
  // Mean sampled disk area (diameters uniform in [d_min, d_max]).
  const double mean_area =
      std::numbers::pi / 12.0 * (p.d_min * p.d_min + p.d_min * p.d_max + p.d_max * p.d_max);
  // First guess of the disk-area fraction the target needs: jamming (0.84 at 16 % void),
  // then about 3.3 per point of void fraction below it.
  double fill = std::max(0.6, 0.84 + (0.16 - p.porosity) * 3.3);
  Compaction best;
  bool have = false;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const auto n = static_cast<std::size_t>(
        std::max(4.0, std::nearbyint(fill * p.width * p.height / mean_area)));
    Compaction c = compact(p, n);
    const double s = c.packing.s;
    if (!have || std::fabs(s - 1.0) < std::fabs(best.packing.s - 1.0)) {
      best = std::move(c);
      have = true;
    }
    if (std::fabs(s - 1.0) <= 0.01) break;
    fill *= s * s;
  }
  const Packing& pk = best.packing;
  Specimen out;
  out.width = p.width;
  out.height = p.height;
  const std::size_t n = pk.size();
  out.x.resize(n);
  out.y.resize(n);
  out.radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.x[i] = pk.x[i] * unit;
    out.y[i] = pk.y[i] * unit;
    out.radius[i] = pk.s * pk.r0[i] * unit;
  }
  order_spatially(out, p.d_max);
  assign_roles_and_notches(out, p);
  if (report) {
    const BondTable bonds = find_bonds(out);
    report->particles = n;
    report->bonds = bonds.size();
    report->void_fraction = void_fraction(out);
    report->coordination_number = n ? 2.0 * static_cast<double>(bonds.size()) / static_cast<double>(n) : 0.0;
    report->radius_scale = pk.s;
    const NotchCount notch = count_notch_particles(out);
    report->notch_particles_left = notch.left;
    report->notch_particles_right = notch.right;
  }
  return out;
}

}  // namespace porodem
