#include "flow/implicit_pressure.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace porodem {

struct ImplicitPressureStep::Factor {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  Matrix a;  // lower triangle (SimplicialLDLT reads only that)
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower> ldlt;
  std::vector<int> diagonal;  // value index of (i, i)
  std::vector<int> coupling;  // value index of channel k's (max, min) entry
  std::vector<std::int32_t> cell_a, cell_b;  // the channels the pattern was built for
  std::size_t cells = 0;
  bool analysed = false;
  Eigen::VectorXd rhs, solution;

  int position(int row, int col) const {
    const int* inner = a.innerIndexPtr();
    const int begin = a.outerIndexPtr()[col], end = a.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(inner + begin, inner + end, row) - inner);
  }

  bool matches(std::size_t c, const FluidChannels& ch) const {
    return analysed && cells == c && cell_a == ch.cell_a && cell_b == ch.cell_b;
  }

  void build(std::size_t c, const FluidChannels& ch) {
    const auto n = static_cast<int>(c);
    std::vector<Eigen::Triplet<double, int>> entries;
    entries.reserve(c + ch.size());
    for (int i = 0; i < n; ++i) entries.emplace_back(i, i, 1.0);
    for (std::size_t k = 0; k < ch.size(); ++k)
      entries.emplace_back(std::max(ch.cell_a[k], ch.cell_b[k]), std::min(ch.cell_a[k], ch.cell_b[k]), 1.0);
    a = Matrix(n, n);
    a.setFromTriplets(entries.begin(), entries.end());
    a.makeCompressed();
    diagonal.resize(c);
    for (int i = 0; i < n; ++i) diagonal[i] = position(i, i);
    coupling.resize(ch.size());
    for (std::size_t k = 0; k < ch.size(); ++k)
      coupling[k] = position(std::max(ch.cell_a[k], ch.cell_b[k]), std::min(ch.cell_a[k], ch.cell_b[k]));
    ldlt.analyzePattern(a);
    cell_a = ch.cell_a;
    cell_b = ch.cell_b;
    cells = c;
    analysed = true;
    rhs.resize(n);
    solution.resize(n);
  }
};

ImplicitPressureStep::ImplicitPressureStep() : factor_(std::make_unique<Factor>()) {}
ImplicitPressureStep::~ImplicitPressureStep() = default;
ImplicitPressureStep::ImplicitPressureStep(ImplicitPressureStep&&) noexcept = default;
ImplicitPressureStep& ImplicitPressureStep::operator=(ImplicitPressureStep&&) noexcept = default;

namespace {

// Jacobi-preconditioned conjugate gradients over the free cells only (compact indices; a
// saturated specimen under tension is mostly cavities, which are fixed), matrix-free over
// the free-free couplings, warm-started from x (P*): with a step of a few explicit limits
// the system is strongly diagonally dominant and converges in a few iterations. Serial,
// fixed order. Returns false when `max_iterations` did not reach the tolerance.
bool conjugate_gradients(const ImplicitPressureStep::System& sys, ImplicitPressureStep::Workspace& w,
                         std::vector<double>& x, int max_iterations, double tolerance, int& iterations) {
  const std::size_t n = sys.diagonal.size();
  auto& r = w.r;
  auto& z = w.z;
  auto& p = w.p;
  auto& q = w.q;
  r.resize(n);
  z.resize(n);
  p.resize(n);
  q.resize(n);
  auto multiply = [&](const std::vector<double>& v, std::vector<double>& out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = sys.diagonal[i] * v[i];
    for (std::size_t k = 0; k < sys.coupling.size(); ++k) {
      const auto a = static_cast<std::size_t>(sys.coupling_a[k]), b = static_cast<std::size_t>(sys.coupling_b[k]);
      out[a] -= sys.coupling[k] * v[b];
      out[b] -= sys.coupling[k] * v[a];
    }
  };
  multiply(x, q);
  double rz = 0, bb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = sys.rhs[i] - q[i];
    z[i] = r[i] / sys.diagonal[i];
    p[i] = z[i];
    rz += r[i] * z[i];
    bb += sys.rhs[i] * sys.rhs[i] / sys.diagonal[i];
  }
  const double stop = tolerance * tolerance * bb;
  for (iterations = 0; iterations < max_iterations; ++iterations) {
    if (!(rz > stop)) return true;
    multiply(p, q);
    double pq = 0;
    for (std::size_t i = 0; i < n; ++i) pq += p[i] * q[i];
    if (!(pq > 0)) return false;
    const double step = rz / pq;
    double rz_next = 0;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += step * p[i];
      r[i] -= step * q[i];
      z[i] = r[i] / sys.diagonal[i];
      rz_next += r[i] * z[i];
    }
    const double beta = rz_next / rz;
    rz = rz_next;
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  return !(rz > stop);
}

}  // namespace

bool fixed_in_pressure_step(const FluidCells& cells, std::size_t i) {
  const double c = cells.compliance[i], p = cells.pressure[i];
  return cells.held[i] || !(cells.volume[i] > 0) || !std::isfinite(c) || !std::isfinite(p) || cells.vapour_mass[i] > 0;
}

void ImplicitPressureStep::solve(double h, const FluidCells& cells, const FluidChannels& ch,
                                 std::vector<double>& pressure) {
  const std::size_t n = cells.size();
  fixed_input_.resize(n);
  fixed_pressure_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    fixed_input_[i] = fixed_in_pressure_step(cells, i);
    fixed_pressure_[i] = fixed_step_pressure(cells, i);
  }
  solve(h, PressureStepCells{cells.volume, cells.compliance, cells.pressure, fixed_input_, fixed_pressure_}, ch,
        pressure);
}

void ImplicitPressureStep::solve(double h, const PressureStepCells& cells, const FluidChannels& ch,
                                 std::vector<double>& pressure) {
  if (!(h > 0)) throw std::invalid_argument("ImplicitPressureStep: the step must be positive");
  const std::size_t n = cells.volume.size();
  auto& fixed = fixed_;
  fixed.assign(cells.fixed.begin(), cells.fixed.end());
  auto fixed_pressure = [&](std::size_t i) { return cells.fixed_pressure[i]; };
  // Conductance sums and the fixed neighbours' share of the right-hand side, per cell.
  auto& diagonal = diagonal_;
  auto& rhs = rhs_;
  diagonal.assign(n, 0.0);
  rhs.assign(n, 0.0);
  for (std::size_t k = 0; k < ch.size(); ++k) {
    const auto a = static_cast<std::size_t>(ch.cell_a[k]), b = static_cast<std::size_t>(ch.cell_b[k]);
    const double g = ch.conductance[k];
    if (!(g > 0)) continue;
    if (!fixed[a]) {
      diagonal[a] += g;
      if (fixed[b]) rhs[a] += g * fixed_pressure(b);
    }
    if (!fixed[b]) {
      diagonal[b] += g;
      if (fixed[a]) rhs[b] += g * fixed_pressure(a);
    }
  }
  pressure.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pressure[i] = fixed[i] ? fixed_pressure(i) : cells.start[i];  // the fixed values, and P* as the free cells' first guess
    if (fixed[i]) continue;
    // A rigid cell (zero compliance: liquid at its dense end) is held to P* by a storage
    // of 1e-12 of its channels' conductance, so that a group of them cut off from every
    // compliant cell still has one solution; a cell with neither is fixed at P*.
    const double storage = std::max(cells.volume[i] * cells.compliance[i] / h, 1e-12 * diagonal[i]);
    if (!(storage > 0)) {
      fixed[i] = 1;
      continue;
    }
    diagonal[i] += storage;
    rhs[i] += storage * cells.start[i];
  }
  // The free cells' system in compact indices.
  auto& sys = system_;
  auto& index = compact_;
  index.assign(n, -1);
  sys.diagonal.clear();
  sys.rhs.clear();
  sys.start.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i]) continue;
    index[i] = static_cast<std::int32_t>(sys.diagonal.size());
    sys.diagonal.push_back(diagonal[i]);
    sys.rhs.push_back(rhs[i]);
    sys.start.push_back(pressure[i]);
  }
  sys.coupling_a.clear();
  sys.coupling_b.clear();
  sys.coupling.clear();
  for (std::size_t k = 0; k < ch.size(); ++k) {
    const auto a = static_cast<std::size_t>(ch.cell_a[k]), b = static_cast<std::size_t>(ch.cell_b[k]);
    if (fixed[a] || fixed[b] || !(ch.conductance[k] > 0)) continue;
    sys.coupling_a.push_back(index[a]);
    sys.coupling_b.push_back(index[b]);
    sys.coupling.push_back(ch.conductance[k]);
  }
  int iterations = 0;
  const bool converged =
      conjugate_gradients(sys, workspace_, sys.start, kMaxIterations, kTolerance, iterations);
  iterations_ += iterations;
  if (converged) {
    for (std::size_t i = 0; i < n; ++i)
      if (index[i] >= 0) pressure[i] = sys.start[static_cast<std::size_t>(index[i])];
  } else {
    ++direct_solves_;
    solve_directly(n, ch, pressure);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(pressure[i]))
      throw std::runtime_error("PoreFluid: the implicit pressure solve gave a non-finite pressure "
                               "in cell " + std::to_string(i) + " (fluid_scheme = implicit)");
}

void ImplicitPressureStep::solve_directly(std::size_t n, const FluidChannels& ch, std::vector<double>& pressure) {
  auto& f = *factor_;
  if (!f.matches(n, ch)) f.build(n, ch);
  double* value = f.a.valuePtr();
  std::fill(value, value + f.a.nonZeros(), 0.0);
  for (std::size_t k = 0; k < ch.size(); ++k) {
    const auto a = static_cast<std::size_t>(ch.cell_a[k]), b = static_cast<std::size_t>(ch.cell_b[k]);
    if (!fixed_[a] && !fixed_[b] && ch.conductance[k] > 0) value[f.coupling[k]] -= ch.conductance[k];
  }
  for (std::size_t i = 0; i < n; ++i) {
    value[f.diagonal[i]] = fixed_[i] ? 1.0 : diagonal_[i];
    f.rhs[static_cast<Eigen::Index>(i)] = fixed_[i] ? pressure[i] : rhs_[i];
  }
  f.ldlt.factorize(f.a);
  if (f.ldlt.info() != Eigen::Success)
    throw std::runtime_error("PoreFluid: the implicit pressure system of " + std::to_string(n) +
                             " cells could not be factorised (fluid_scheme = implicit)");
  f.solution = f.ldlt.solve(f.rhs);
  // Fixed cells keep their value exactly (not the solve's round-off of it).
  for (std::size_t i = 0; i < n; ++i)
    if (!fixed_[i]) pressure[i] = f.solution[static_cast<Eigen::Index>(i)];
}

}  // namespace porodem
