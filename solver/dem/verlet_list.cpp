#include "dem/verlet_list.hpp"

#include <algorithm>

#include "dem/cohesive_contact.hpp"

namespace porodem {

VerletList::VerletList(const ParticleState& p, const Interactions& c, double skin) : skin_(skin) {
  const std::size_t n = p.size();
  for (double r : p.radius) r_max_ = std::max(r_max_, r);
  bond_start_.assign(n + 1, 0);
  for (std::size_t k = 0; k < c.bonds; ++k) ++bond_start_[c.a[k] + 1];
  for (std::size_t i = 0; i < n; ++i) bond_start_[i + 1] += bond_start_[i];
  bond_partner_.resize(c.bonds);
  std::vector<std::int32_t> fill(bond_start_.begin(), bond_start_.end() - 1);
  for (std::size_t k = 0; k < c.bonds; ++k) bond_partner_[fill[c.a[k]]++] = c.b[k];
  for (std::size_t i = 0; i < n; ++i)
    std::sort(bond_partner_.begin() + bond_start_[i], bond_partner_.begin() + bond_start_[i + 1]);
}

void VerletList::rebuild(ParticleState& p, Interactions& c, const ContactParameters& prm) {
  const std::size_t n = p.size();
  grid_.build(p.x.data(), p.y.data(), n, 2.0 * r_max_ + skin_);
  // New contact pairs in (a, b) order.
  std::vector<std::int32_t> na, nb, near;
  for (std::size_t i = 0; i < n; ++i) {
    near.clear();
    grid_.for_each_near(p.x[i], p.y[i], [&](std::int32_t j) {
      if (static_cast<std::size_t>(j) > i) near.push_back(j);
    });
    std::sort(near.begin(), near.end());
    const std::int32_t* bp = bond_partner_.data() + bond_start_[i];
    const std::int32_t* be = bond_partner_.data() + bond_start_[i + 1];
    for (std::int32_t j : near) {
      while (bp != be && *bp < j) ++bp;
      if (bp != be && *bp == j) continue;
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const double reach = p.radius[i] + p.radius[j] + skin_;
      if (dx * dx + dy * dy < reach * reach) {
        na.push_back(static_cast<std::int32_t>(i));
        nb.push_back(j);
      }
    }
  }
  // Carry the shear force of contacts that persist (both lists are sorted by (a, b)).
  const std::size_t nbond = c.bonds, old_end = c.size(), m = na.size();
  std::vector<double> fs(m, 0.0), fn(m, 0.0);
  std::size_t o = nbond;
  for (std::size_t k = 0; k < m; ++k) {
    while (o < old_end && (c.a[o] < na[k] || (c.a[o] == na[k] && c.b[o] < nb[k]))) ++o;
    if (o < old_end && c.a[o] == na[k] && c.b[o] == nb[k]) {
      fs[k] = c.fs[o];
      fn[k] = c.fn[o];
    }
  }
  const std::size_t total = nbond + m;
  c.a.resize(nbond);
  c.b.resize(nbond);
  c.a.insert(c.a.end(), na.begin(), na.end());
  c.b.insert(c.b.end(), nb.begin(), nb.end());
  c.state.resize(total, kContact);
  c.u0.resize(total, 0.0);
  c.kn.resize(total);
  c.ks.resize(total);
  c.tensile_limit.resize(total, 0.0);
  c.shear_limit.resize(total, 0.0);
  c.fs.resize(total);
  c.fn.resize(total);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t e = nbond + k;
    c.state[e] = kContact;
    c.u0[e] = 0.0;
    c.kn[e] = normal_stiffness(prm.modulus, p.radius[na[k]], p.radius[nb[k]]);
    c.ks[e] = shear_stiffness(prm.poisson_ratio, c.kn[e]);
    c.tensile_limit[e] = 0.0;
    c.shear_limit[e] = 0.0;
    c.fs[e] = fs[k];
    c.fn[e] = fn[k];
  }
  c.fxa.assign(total, 0.0);
  c.fya.assign(total, 0.0);
  c.ta.assign(total, 0.0);
  c.tb.assign(total, 0.0);
  c.broke.resize(total, 0);
  // Adjacency in ascending interaction index for every particle.
  c.adj_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < total; ++k) {
    ++c.adj_start[c.a[k] + 1];
    ++c.adj_start[c.b[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) c.adj_start[i + 1] += c.adj_start[i];
  c.adj.resize(2 * total);
  std::vector<std::int32_t> fill(c.adj_start.begin(), c.adj_start.end() - 1);
  for (std::size_t k = 0; k < total; ++k) {
    const auto e = static_cast<std::int32_t>(k);
    c.adj[fill[c.a[k]]++] = 2 * e;
    c.adj[fill[c.b[k]]++] = 2 * e + 1;
  }
  p.x_built = p.x;
  p.y_built = p.y;
  ++c.version;
  ++builds_;
}

}  // namespace porodem
