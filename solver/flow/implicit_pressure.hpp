// Linearly implicit (backward Euler) pressure step of the two-phase mass balance
// (B18-B20 with B3-B7), the `fluid_scheme = implicit` alternative to the explicit update of
// pore_mass_balance.hpp. It removes the explicit stability limit V / (K_mix sum C) (about
// 2e-8 s in saturated pores) so one step can span many DEM steps.
//
// For a step of length h [s] with the cell volumes already at V^{n+1}:
//   V_i C_i (P_i - P*_i) / h = sum_f G_f (P_j - P_i)      free cell i (f: its channels)
//   P_i = P_held,i                                         held cell
// P*_i [Pa] is the cell's EOS pressure with its masses of step n in V^{n+1} (the
// compression of the step, no flow yet: update_states), C_i = 1 / K_mix [1/Pa] its Wood
// compliance and G_f = (c_q + c_p) / L [m3/(Pa s)] the channel's two-layer conductance
// (channel_flows). The matrix is diag(V C / h) plus the network's graph Laplacian:
// symmetric positive definite and an M-matrix, so every P_i lies between the P* and held
// pressures around it (no overshoot, for any h). The caller then sends the channel mass
// flows of these pressures through update_masses (the same conservative, limited transfer
// as the explicit scheme, so each phase's mass is conserved exactly) and takes the cell
// pressures from the EOS of the new masses (update_states): the linear system only chooses
// how much mass moves, the equation of state (B10, B23, cavitation) still sets P.
//
// Solved by Jacobi-preconditioned conjugate gradients from P* (a step of a few explicit
// limits converges in tens of iterations); a step that does not converge within
// kMaxIterations falls back to a sparse Cholesky (LDL^T) factorisation, whose pattern is
// analysed again only when the cells or channels differ from the last one's. Both are
// serial, so the result does not depend on the thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "flow/pore_mass_balance.hpp"

namespace porodem {

// The system's cells, one entry each: V [m3] and C [1/Pa] (the storage V C), P* [Pa] (the free
// cells' right-hand side and first guess), and the cells fixed at a pressure [Pa].
struct PressureStepCells {
  std::span<const double> volume, compliance, start;
  std::span<const std::uint8_t> fixed;
  std::span<const double> fixed_pressure;
};

// Whether the solve of `cells` holds cell i at a value, and the value: held cells at their
// held pressure; cavities (a cell holding vapour stays at p_cav while its vapour takes up the
// flow: treated as liquid it would take far too little), cells without volume, and cells
// whose compliance is infinite (gas at its branch minimum) or whose state is not finite (the
// caller reports a compressed-past-the-EOS cell after the step) at their pressure.
bool fixed_in_pressure_step(const FluidCells& cells, std::size_t i);
inline double fixed_step_pressure(const FluidCells& cells, std::size_t i) {
  return cells.held[i] ? cells.held_pressure[i] : cells.pressure[i];
}

class ImplicitPressureStep {
 public:
  ImplicitPressureStep();
  ~ImplicitPressureStep();
  ImplicitPressureStep(ImplicitPressureStep&&) noexcept;
  ImplicitPressureStep& operator=(ImplicitPressureStep&&) noexcept;

  // Solves the system above for the step h; `cells.pressure` holds P*, `ch.conductance` the
  // G_f of the current state. Writes P^{n+1} into `pressure`. Throws std::runtime_error
  // naming the reason when the direct solve fails or a pressure is not finite.
  void solve(double h, const FluidCells& cells, const FluidChannels& ch, std::vector<double>& pressure);
  // The same system for cells given one by one (the flow between solves,
  // flow_between_solves.hpp, whose storage and fixed cells are not the cells' own).
  void solve(double h, const PressureStepCells& cells, const FluidChannels& ch, std::vector<double>& pressure);

  // Conjugate-gradient iterations and direct (Cholesky) solves so far.
  std::int64_t iterations() const { return iterations_; }
  std::int64_t direct_solves() const { return direct_solves_; }
  // Checkpoints (state_archive.hpp): the counters only. The factorisation's pattern and
  // ordering follow from the channels alone, so one analysed again after a resume is the same.
  template <class Archive>
  void describe(Archive& a) {
    a("iterations", iterations_), a("direct_solves", direct_solves_);
  }

  // Conjugate gradients stop at a residual of kTolerance x |b| (Jacobi norm); after
  // kMaxIterations without it the step is solved directly.
  static constexpr int kMaxIterations = 200;
  static constexpr double kTolerance = 1e-12;

  // The free cells' system in compact indices, and the conjugate-gradient vectors.
  struct System {
    std::vector<double> diagonal, rhs, start;  // start: P* in, the solution out
    std::vector<std::int32_t> coupling_a, coupling_b;
    std::vector<double> coupling;  // G of each free-free channel
  };
  struct Workspace {
    std::vector<double> r, z, p, q;
  };

 private:
  void solve_directly(std::size_t cells, const FluidChannels& ch, std::vector<double>& pressure);

  struct Factor;
  std::unique_ptr<Factor> factor_;
  std::vector<std::uint8_t> fixed_, fixed_input_;
  std::vector<double> fixed_pressure_;
  std::vector<double> diagonal_, rhs_;
  std::vector<std::int32_t> compact_;
  System system_;
  Workspace workspace_;
  std::int64_t iterations_ = 0, direct_solves_ = 0;
};

}  // namespace porodem
