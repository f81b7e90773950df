#include "tension_boundary.hpp"

namespace porodem {

std::vector<std::int32_t> apply_tension_boundary(ParticleState& p, const Specimen& s, double v_top) {
  std::vector<std::int32_t> top;
  for (std::size_t i = 0; i < s.size(); ++i) {
    switch (static_cast<ParticleRole>(s.role[i])) {
      case ParticleRole::bottom:
        p.fix_y[i] = 1;
        p.vy[i] = 0.0;
        break;
      case ParticleRole::fixed:
        p.fix_x[i] = 1;
        p.fix_y[i] = 1;
        p.vx[i] = 0.0;
        p.vy[i] = 0.0;
        break;
      case ParticleRole::top:
        p.fix_y[i] = 1;
        p.vy[i] = v_top;
        top.push_back(static_cast<std::int32_t>(i));
        break;
      case ParticleRole::free:
        break;
    }
  }
  return top;
}

}  // namespace porodem
