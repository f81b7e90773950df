// 2D void fraction of a specimen box (model-notes 1): the part of [0, W0] x [0, H0] not
// covered by the union of the particles' projected circles, computed exactly
// (union_area.hpp).
#include "specimen/specimen.hpp"
#include "specimen/union_area.hpp"

namespace porodem {

double void_fraction(const Specimen& s) {
  const double box = s.width * s.height;
  if (box <= 0) return 0.0;
  return 1.0 - union_area_in_box(s.x.data(), s.y.data(), s.radius.data(), s.size(), s.width,
                                 s.height) / box;
}

}  // namespace porodem
