// Disjoint sets over 0..n-1 with path halving: groups pores into fluid cells
// (pore_fluid.cpp) and new pores into the regions that share old mass (remesh.cpp).
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

namespace porodem {

struct UnionFind {
  std::vector<std::int32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t find(std::int32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  // Puts a's set under b's root.
  void unite(std::int32_t a, std::int32_t b) { parent[find(a)] = find(b); }
};

}  // namespace porodem
