#include "tension_boundary.hpp"

namespace porodem {

EndRows apply_end_rows(ParticleState& p, const Specimen& s, double vy_top) {
  EndRows rows;
  for (std::size_t i = 0; i < s.size(); ++i) {
    switch (static_cast<ParticleRole>(s.role[i])) {
      case ParticleRole::bottom:
        p.fix_y[i] = 1;
        p.vy[i] = 0.0;
        rows.bottom.push_back(static_cast<std::int32_t>(i));
        break;
      case ParticleRole::fixed:
        p.fix_x[i] = 1;
        p.fix_y[i] = 1;
        p.vx[i] = 0.0;
        p.vy[i] = 0.0;
        rows.bottom.push_back(static_cast<std::int32_t>(i));
        break;
      case ParticleRole::top:
        p.fix_y[i] = 1;
        p.vy[i] = vy_top;
        rows.top.push_back(static_cast<std::int32_t>(i));
        break;
      case ParticleRole::free:
        break;
    }
  }
  return rows;
}

std::vector<std::int32_t> apply_tension_boundary(ParticleState& p, const Specimen& s, double v_top) {
  return apply_end_rows(p, s, v_top).top;
}

}  // namespace porodem
