// Crack clusters by union-find over the break rows; see crack_pattern.hpp.
#include "crack_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <unordered_map>

namespace porodem {
namespace {

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);  // the smaller index roots: deterministic
  }

 private:
  std::vector<std::size_t> parent_;
};

struct Cluster {
  std::vector<std::size_t> rows;  // break rows
  double reach_left = std::numeric_limits<double>::infinity();   // min (x - R) [m]
  double reach_right = -std::numeric_limits<double>::infinity(); // max (x + R) [m]
  bool left_notch = false, right_notch = false;
};

// Length of the polyline through the columns' (centre x, mean y), over its x extent.
double profile_tortuosity(const Cluster& c, const CrackInput& in) {
  if (!(in.column_width > 0)) return 0.0;
  std::map<long, std::pair<double, std::size_t>> columns;  // column -> (sum y, count)
  for (std::size_t r : c.rows) {
    auto& col = columns[static_cast<long>(std::floor(in.break_x[r] / in.column_width))];
    col.first += in.break_y[r];
    ++col.second;
  }
  if (columns.size() < 2) return 0.0;
  double length = 0, px = 0, py = 0;
  bool first = true;
  for (const auto& [k, col] : columns) {
    const double cx = (static_cast<double>(k) + 0.5) * in.column_width;
    const double cy = col.first / static_cast<double>(col.second);
    if (!first) length += std::hypot(cx - px, cy - py);
    px = cx;
    py = cy;
    first = false;
  }
  const double extent = (static_cast<double>(columns.rbegin()->first - columns.begin()->first)) * in.column_width;
  return extent > 0 ? length / extent : 0.0;
}

}  // namespace

CrackPattern find_crack_pattern(const CrackInput& in) {
  CrackPattern out;
  if (in.breaks == 0 || in.particles == 0) return out;
  DisjointSets sets(in.breaks);
  // Shared particles: every break joins the first break of each of its particles.
  std::unordered_map<std::int32_t, std::size_t> first_break;
  for (std::size_t r = 0; r < in.breaks; ++r)
    for (std::int32_t p : {in.particle_a[r], in.particle_b[r]}) {
      const auto [at, fresh] = first_break.emplace(p, r);
      if (!fresh) sets.join(at->second, r);
    }
  // Nearby break points: a grid of cells link_distance wide, each break against its 3 x 3 cells.
  if (in.link_distance > 0) {
    const double cell = in.link_distance, link2 = cell * cell;
    const auto key = [](long i, long j) { return (static_cast<std::int64_t>(i) << 32) ^ (j & 0xffffffffL); };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
    for (std::size_t r = 0; r < in.breaks; ++r)
      grid[key(static_cast<long>(std::floor(in.break_x[r] / cell)), static_cast<long>(std::floor(in.break_y[r] / cell)))]
          .push_back(r);
    for (std::size_t r = 0; r < in.breaks; ++r) {
      const long ci = static_cast<long>(std::floor(in.break_x[r] / cell));
      const long cj = static_cast<long>(std::floor(in.break_y[r] / cell));
      for (long di = -1; di <= 1; ++di)
        for (long dj = -1; dj <= 1; ++dj) {
          const auto it = grid.find(key(ci + di, cj + dj));
          if (it == grid.end()) continue;
          for (std::size_t q : it->second) {
            const double dx = in.break_x[q] - in.break_x[r], dy = in.break_y[q] - in.break_y[r];
            if (q > r && dx * dx + dy * dy <= link2) sets.join(r, q);
          }
        }
    }
  }

  std::map<std::size_t, Cluster> clusters;  // by root: ordered, so ties resolve the same way
  const double half = 0.5 * in.width;
  for (std::size_t r = 0; r < in.breaks; ++r) {
    Cluster& c = clusters[sets.find(r)];
    c.rows.push_back(r);
    for (std::int32_t p : {in.particle_a[r], in.particle_b[r]}) {
      const auto i = static_cast<std::size_t>(p);
      c.reach_left = std::min(c.reach_left, in.x[i] - in.radius[i]);
      c.reach_right = std::max(c.reach_right, in.x[i] + in.radius[i]);
      if (in.weak && in.weak[i]) (in.x[i] < half ? c.left_notch : c.right_notch) = true;
    }
  }
  out.clusters = clusters.size();

  const auto spans = [&](const Cluster& c) {
    return c.reach_left <= in.edge_reach && c.reach_right >= in.width - in.edge_reach;
  };
  const Cluster* macro = nullptr;
  for (const auto& [root, c] : clusters) {
    const bool s = spans(c);
    out.spanning_clusters += s;
    if (!macro) { macro = &c; continue; }
    const bool ms = spans(*macro);
    const bool larger = c.rows.size() > macro->rows.size();
    if (in.prefer_spanning ? (s && !ms) || (s == ms && larger) : larger) macro = &c;
  }

  out.spans_width = spans(*macro);
  out.joins_notches = macro->left_notch && macro->right_notch;
  out.single_macro_crack = out.spans_width && out.joins_notches && out.spanning_clusters == 1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  for (std::size_t r : macro->rows) {
    out.bonds.push_back(in.bond[r]);
    lo = std::min(lo, in.break_y[r]);
    hi = std::max(hi, in.break_y[r]);
    sum += in.break_y[r];
  }
  std::sort(out.bonds.begin(), out.bonds.end());
  out.mean_height = sum / static_cast<double>(macro->rows.size());
  out.height_range = hi - lo;
  out.tortuosity = profile_tortuosity(*macro, in);
  return out;
}

}  // namespace porodem
