#include "compression_boundary.hpp"

namespace porodem {

EndRows apply_compression_boundary(ParticleState& p, const Specimen& s, double v_top) {
  return apply_end_rows(p, s, -v_top);
}

}  // namespace porodem
