#include "flow/remesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "flow/union_find.hpp"

namespace porodem {

bool needs_remesh(const ParticleCoordinates& now, std::span<const double> x_ref,
                  std::span<const double> y_ref, double distance) {
  const double d2 = distance * distance;
  for (std::size_t i = 0; i < now.x.size(); ++i) {
    const double dx = now.x[i] - x_ref[i], dy = now.y[i] - y_ref[i];
    if (dx * dx + dy * dy > d2) return true;
  }
  return false;
}

std::uint64_t face_key(std::int32_t a, std::int32_t b, std::int32_t c) {
  std::int32_t v[3] = {a, b, c};
  std::sort(v, v + 3);
  return (static_cast<std::uint64_t>(v[0]) << 42) | (static_cast<std::uint64_t>(v[1]) << 21) |
         static_cast<std::uint64_t>(v[2]);
}

namespace {

// Shares `total` among `members` in proportion to `weight` (equally when all are zero);
// the last member takes the remainder so that the shares add up to total exactly... to
// round-off of one subtraction.
void share(double total, const std::vector<std::int32_t>& members, std::span<const double> weight,
           std::vector<double>& out) {
  if (members.empty()) return;
  double wsum = 0;
  for (auto m : members) wsum += weight[m];
  double given = 0;
  for (std::size_t k = 0; k + 1 < members.size(); ++k) {
    const double w = wsum > 0 ? weight[members[k]] / wsum : 1.0 / static_cast<double>(members.size());
    const double part = total * w;
    out[members[k]] += part;
    given += part;
  }
  out[members.back()] += total - given;
}

std::uint64_t pore_key(const PoreNetwork& net, std::size_t i) {
  const auto f = net.pore_face[i];
  return face_key(net.face_a[f], net.face_b[f], net.face_c[f]);
}

void pore_centroid(const PoreNetwork& net, const ParticleCoordinates& p, std::size_t i, double& cx, double& cy) {
  const auto f = net.pore_face[i];
  cx = (p.x[net.face_a[f]] + p.x[net.face_b[f]] + p.x[net.face_c[f]]) / 3.0;
  cy = (p.y[net.face_a[f]] + p.y[net.face_b[f]] + p.y[net.face_c[f]]) / 3.0;
}

bool pore_contains(const PoreNetwork& net, const ParticleCoordinates& p, std::size_t i, double x, double y) {
  const auto f = net.pore_face[i];
  const std::int32_t v[3] = {net.face_a[f], net.face_b[f], net.face_c[f]};
  for (int k = 0; k < 3; ++k) {
    const auto a = v[k], b = v[(k + 1) % 3];
    if ((p.x[b] - p.x[a]) * (y - p.y[a]) - (p.y[b] - p.y[a]) * (x - p.x[a]) < 0) return false;
  }
  return true;
}

// The new pore that takes vanished pore o's masses: the cavity (a fresh pore) its centroid
// lies in, else the nearest new pore of any kind (a face trimmed at the boundary, or a
// centroid on an edge), so the mass stays where it was; choosing among the fresh pores only
// could send it across the specimen. A fallback is counted in `rep`.
std::int32_t destination_pore(const PoreNetwork& old_net, const PoreNetwork& new_net, const ParticleCoordinates& p,
                              std::int32_t o, const std::vector<std::int32_t>& fresh, RemeshReport& rep) {
  double cx = 0, cy = 0;
  pore_centroid(old_net, p, o, cx, cy);
  std::int32_t target = -1;
  for (std::size_t k = 0; k < fresh.size() && target < 0; ++k)
    if (pore_contains(new_net, p, fresh[k], cx, cy)) target = fresh[k];
  if (target >= 0) return target;
  double distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < new_net.pores(); ++i) {
    double x = 0, y = 0;
    pore_centroid(new_net, p, i, x, y);
    const double d = std::hypot(x - cx, y - cy);
    if (d < distance) { distance = d; target = static_cast<std::int32_t>(i); }
  }
  ++rep.fallbacks;
  rep.max_fallback_distance = std::max(rep.max_fallback_distance, distance);
  return target;
}

// Pools `seed` pores and their neighbours, then grows the pool ring by ring over the
// channels until its volume holds the pooled masses at (within kDensityRise of) the
// densities they had: a cavity without enough void (it lost void to the trimmed boundary
// layer, or its disks cover it) must not squeeze what it received into a few small pores,
// past the equation of state's dense limit. Masses and needs are shared in proportion to
// volume.
constexpr double kDensityRise = 1e-2;

struct Pooling {
  const std::vector<std::vector<std::int32_t>>& adjacent;  // pore adjacency over the channels
  std::span<const double> volume;
  std::vector<double>& need;
  std::vector<double>& liquid;
  std::vector<double>& gas;
  std::vector<std::uint8_t> in_pool = std::vector<std::uint8_t>(volume.size(), 0);

  void pool_and_share(std::vector<std::int32_t> pool, double ml, double mg, double vneed) {
    for (auto i : pool) in_pool[i] = 1;
    double vol = 0;
    for (auto i : pool) {
      vneed += need[i];
      vol += volume[i];
    }
    std::vector<std::int32_t> ring = pool;
    bool first = true;
    while (!ring.empty() && (first || vol * (1.0 + kDensityRise) < vneed)) {
      first = false;
      std::vector<std::int32_t> next;
      for (auto i : ring)
        for (auto j : adjacent[i])
          if (!in_pool[j]) {
            in_pool[j] = 1;
            next.push_back(j);
            vneed += need[j];
            vol += volume[j];
          }
      pool.insert(pool.end(), next.begin(), next.end());
      ring = std::move(next);
    }
    for (auto i : pool) {
      in_pool[i] = 0;
      ml += liquid[i];
      mg += gas[i];
      liquid[i] = 0;
      gas[i] = 0;
      need[i] = 0;
    }
    std::sort(pool.begin(), pool.end());
    share(ml, pool, volume, liquid);
    share(mg, pool, volume, gas);
    share(vneed, pool, volume, need);
  }
};

}  // namespace

RemeshReport transfer_pore_masses(const PoreNetwork& old_net, std::span<const double> old_liquid,
                                  std::span<const double> old_gas, std::span<const double> old_volume,
                                  const PoreNetwork& new_net, const ParticleCoordinates& p,
                                  std::span<const double> new_volume,
                                  std::vector<double>& new_liquid, std::vector<double>& new_gas,
                                  double max_liquid_density) {
  RemeshReport rep;
  const std::size_t nn = new_net.pores();
  new_liquid.assign(nn, 0.0);
  new_gas.assign(nn, 0.0);
  if (nn == 0) return rep;

  std::unordered_map<std::uint64_t, std::int32_t> index;
  index.reserve(2 * nn);
  for (std::size_t i = 0; i < nn; ++i) index.emplace(pore_key(new_net, i), static_cast<std::int32_t>(i));

  // need[i]: the volume that pore i's masses fill at the densities they had (a kept pore's
  // masses are at their density in its current volume; a vanished pore's filled its old one).
  std::vector<double> need(nn, 0.0);
  std::vector<std::uint8_t> kept(nn, 0);
  std::vector<std::int32_t> vanished;
  for (std::size_t i = 0; i < old_net.pores(); ++i) {
    auto it = index.find(pore_key(old_net, i));
    if (it != index.end()) {
      kept[it->second] = 1;
      new_liquid[it->second] += old_liquid[i];
      new_gas[it->second] += old_gas[i];
      // Water that its shrunk void cannot hold (below) needs the volume it filled.
      const bool squeezed = old_liquid[i] > max_liquid_density * new_volume[it->second];
      need[it->second] = squeezed ? old_volume[i] : new_volume[it->second];
      rep.squeezed += squeezed ? 1 : 0;
      ++rep.kept;
    } else {
      vanished.push_back(static_cast<std::int32_t>(i));
    }
  }
  rep.vanished = vanished.size();

  // Cavities: connected groups of new pores without an old counterpart.
  std::vector<std::int32_t> fresh;
  for (std::size_t i = 0; i < nn; ++i)
    if (!kept[i]) fresh.push_back(static_cast<std::int32_t>(i));
  rep.created = fresh.size();
  UnionFind uf(nn);
  for (auto e : new_net.channel_edge) {
    const auto a = new_net.face_pore[new_net.edge_left[e]], b = new_net.face_pore[new_net.edge_right[e]];
    if (!kept[a] && !kept[b]) uf.unite(a, b);
  }

  // Mass received per cavity root, and direct deposits when there is no cavity.
  std::vector<double> cavity_liquid(nn, 0.0), cavity_gas(nn, 0.0), cavity_need(nn, 0.0);
  std::vector<std::uint8_t> received(nn, 0);
  for (auto o : vanished) {
    const std::int32_t target = destination_pore(old_net, new_net, p, o, fresh, rep);
    if (!kept[target]) {
      const auto root = uf.find(target);
      cavity_liquid[root] += old_liquid[o];
      cavity_gas[root] += old_gas[o];
      cavity_need[root] += old_volume[o];
      // A vanished pore without void carries no mass (a merged cell shares its masses by
      // pore volume); it must not mark the cavity as filled, or the cavity stays empty (both
      // masses zero: P = 0 and zero compliance, a zero explicit step).
      if (old_liquid[o] > 0 || old_gas[o] > 0) received[root] = 1;
    } else {
      new_liquid[target] += old_liquid[o];
      new_gas[target] += old_gas[o];
      need[target] += old_volume[o];
    }
  }

  // Pore adjacency of the new network (channels).
  std::vector<std::vector<std::int32_t>> adjacent(nn);
  for (auto e : new_net.channel_edge) {
    const auto a = new_net.face_pore[new_net.edge_left[e]], b = new_net.face_pore[new_net.edge_right[e]];
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  Pooling pooling{adjacent, new_volume, need, new_liquid, new_gas};

  // Share within cavities that can hold what they received.
  std::unordered_map<std::int32_t, std::vector<std::int32_t>> members;
  for (auto i : fresh) members[uf.find(i)].push_back(i);
  std::vector<std::int32_t> roots;
  for (auto& [root, list] : members) roots.push_back(root);
  std::sort(roots.begin(), roots.end());
  std::vector<std::int32_t> starving;
  for (auto root : roots) {
    const auto& list = members[root];
    double cavity_volume = 0;
    for (auto i : list) cavity_volume += new_volume[i];
    if (received[root] && cavity_volume > 0 && cavity_volume * (1.0 + kDensityRise) >= cavity_need[root]) {
      share(cavity_liquid[root], list, new_volume, new_liquid);
      share(cavity_gas[root], list, new_volume, new_gas);
      share(cavity_need[root], list, new_volume, need);
    } else {
      starving.push_back(root);
    }
  }
  // Cavities that received nothing, or too much for their void: pool with the pores around.
  for (auto root : starving) {
    pooling.pool_and_share(members[root], cavity_liquid[root], cavity_gas[root], cavity_need[root]);
    ++rep.refilled;
  }
  // Kept pores that took vanished mass directly (no cavity) or were squeezed, and cannot
  // hold what they have.
  for (std::size_t i = 0; i < nn; ++i)
    if (new_volume[i] * (1.0 + kDensityRise) < need[i] && need[i] > 0) {
      pooling.pool_and_share({static_cast<std::int32_t>(i)}, 0.0, 0.0, 0.0);
      ++rep.refilled;
    }
  return rep;
}

}  // namespace porodem
