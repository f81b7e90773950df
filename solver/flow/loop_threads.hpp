// Threads for one of the fluid's light loops (a few arithmetic operations per cell or
// channel). Below kMinParallelItems items OpenMP's fork and barrier cost more than the
// loop saves: on the default specimen (3,000 cells, 4,400 channels) two threads made the
// quasi-static saturated run 20 % slower than one (bench/performance.sh). The count never
// changes a result (each loop writes only its own items, in a fixed order).
#pragma once

#include <cstddef>

namespace porodem {

inline constexpr std::size_t kMinParallelItems = 20000;

inline int loop_threads(int threads, std::size_t items) {
  return items >= kMinParallelItems ? threads : 1;
}

}  // namespace porodem
