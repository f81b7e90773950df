// Threads for one light loop (a few arithmetic operations per particle, interaction, cell
// or channel: the DEM step and the fluid's per-cell and per-channel loops). Below
// kMinParallelItems items OpenMP's fork and barrier, and the waiting thread's spinning on a
// shared core, cost more than the loop saves: on the default specimen (1,576 particles,
// 4,253 interactions, 3,000 cells, 4,400 channels) two threads made the quasi-static
// saturated run 10-20 % slower than one (bench/performance.sh). The count never changes a
// result (each loop writes only its own items, in a fixed order).
#pragma once

#include <cstddef>

namespace porodem {

inline constexpr std::size_t kMinParallelItems = 20000;

inline int loop_threads(int threads, std::size_t items) {
  return items >= kMinParallelItems ? threads : 1;
}

}  // namespace porodem
