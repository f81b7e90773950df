// PoreFluid::State: what the pore fluid holds, private to solver/flow/pore_fluid*.cpp
// (the public face is pore_fluid.hpp). Its methods live in three files, by subject:
//   pore_fluid_network.cpp  the network and its geometry: triangulation, exact and
//                           extrapolated pore geometry, apertures, cells, holds, remeshing
//   pore_fluid_advance.cpp  the time integration: explicit and implicit advances, the
//                           advance interval and its limits, the multi-rate tracking,
//                           forces on the particles
//   pore_fluid.cpp          the public methods: construction, forces, totals, snapshots,
//                           statistics, boundary holds, checkpoints
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <stdexcept>
#include <unordered_map>

#include "flow/pore_fluid.hpp"
#include "flow/channel_aperture.hpp"
#include "flow/flow_between_solves.hpp"
#include "flow/fluid_forces.hpp"
#include "flow/implicit_pressure.hpp"
#include "flow/pore_geometry.hpp"
#include "flow/pore_mass_balance.hpp"
#include "flow/remesh.hpp"
#include "flow/two_layer_channel.hpp"
#include "flow/undrained_pressure.hpp"
#include "flow/union_find.hpp"
#include "flow/virtual_pore_network.hpp"
#include "state_archive.hpp"

namespace porodem {
// Internal linkage: each of the three files has its own copy.
namespace {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

inline ParticleCoordinates coordinates(const ParticleView& p) {
  return {std::span<const double>(p.x, p.n), std::span<const double>(p.y, p.n),
          std::span<const double>(p.radius, p.n)};
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

struct PoreFluid::State {
  FluidParameters params;
  PhaseEos eos;
  Viscosities mu;
  ApertureLaw law;
  double width = 0, height = 0, thickness = 0;
  std::size_t particles = 0;

  PoreNetwork net;
  PoreGeometry geom;
  std::vector<double> x_ref, y_ref;  // positions at the last triangulation

  // Per network channel (net.channel_edge order).
  std::vector<double> aperture;
  std::vector<std::uint8_t> channel_type;
  std::vector<std::int32_t> interaction;  // index into the InteractionView, -1 none
  std::vector<std::int32_t> fluid_channel;  // -1: inside one cell
  std::uint64_t interaction_version = std::numeric_limits<std::uint64_t>::max();
  std::size_t interaction_count = std::numeric_limits<std::size_t>::max();

  // Cells.
  std::vector<std::int32_t> pore_cell;
  FluidCells cells;
  FluidChannels channels;
  std::vector<std::int32_t> channel_net;  // fluid channel -> network channel
  std::vector<double> volume_start, volume_end;  // cell volumes at the ends of an advance
  MassBalanceScratch scratch;
  ImplicitPressureStep implicit_step;
  std::vector<double> implicit_pressure;
  int threads = 1;

  // Boundary: per pore a bit mask of the sides its outer edges face; held pressure per side.
  std::vector<std::uint8_t> pore_sides;
  std::array<double, 4> side_pressure{kNaN, kNaN, kNaN, kNaN};

  // Fluid forces at the last advance.
  std::vector<double> force_x, force_y, force_t;
  std::vector<double> pore_gauge, shear;

  FluidStatistics stats;
  // The totals change only where the cells do (an advance, a hold): computed at the first
  // read after that and kept, since the DEM loop reads them at every new peak.
  mutable FluidTotals totals;
  mutable double totals_volume = 0;  // the cells' volume in `totals` [m3]
  mutable bool totals_stale = true;
  FluidTotals compute_totals() const;

  State(const FluidParameters& p, double w, double h, double t)
      : params(p), eos(PhaseModel{p.temperature, p.liquid_eos, p.cavitation, p.cavitation_pressure}), mu{p.liquid_viscosity, p.gas_viscosity},
        law(ApertureLaw::from(p)), width(w), height(h), thickness(t) {
    stats.min_pressure = kInfinity;  // lowered by track_extremes()
    if (p.boundary == FluidBoundary::drained)
      side_pressure = {p.initial_pressure, p.initial_pressure, p.initial_pressure, p.initial_pressure};
  }

  // Exact geometry: volumes with their gradients (which also give the pressure forces),
  // channel geometry.
  void exact_geometry(const ParticleCoordinates& pc);

  void triangulate(const ParticleCoordinates& pc, const PoreNetwork* previous = nullptr);

  void classify_boundary(const ParticleCoordinates& pc);

  void update_interactions(const InteractionView& iv);

  void update_apertures(const ParticleCoordinates& pc, const InteractionView& iv);

  // Groups pores into cells and sets up the fluid channels. Cell masses come from
  // `pore_liquid` / `pore_gas`.
  void build_cells(const std::vector<double>& pore_liquid, const std::vector<double>& pore_gas);

  void apply_holds_to_cells();

  // Cell masses shared among the cell's pores in proportion to volume (a cell is uniform).
  void pore_masses(std::vector<double>& liquid, std::vector<double>& gas) const;

  void remesh(const ParticleCoordinates& pc, const InteractionView& iv);

  void compute_forces(const ParticleCoordinates& pc);

  void track_extremes();

  // Volume of the cell's vapour [m3]: the gas volume's vapour share, by volume at the
  // cavity's pressure (vapour and air at one pressure fill volumes in proportion to m / rho).
  double vapour_volume(std::size_t c) const;

  void cell_volumes(std::vector<double>& v) const;

  bool implicit() const { return params.scheme == FluidScheme::implicit_euler; }

  // The interval between two advances the caller may take [s]. Explicit: the stable step
  // and the deformation limit. Implicit: the same interval wherever that is at least the
  // coupling step (the fluid is then advanced as often as in the reference and each advance
  // is computed as there, see implicit_needed), and never below the coupling step otherwise: a
  // saturated fluid is advanced once per DEM step instead of in sub-steps of 2e-8 s. The
  // deformation limit still bounds both.
  // `stable`: the stable explicit step (time_step_safety x the limit).
  // Multi-rate coupling: while liquid cells follow their volume between solves, the floor is
  // flow_solve_steps coupling steps.
  double advance_interval(double stable) const;
  double implicit_floor() const;  // the implicit scheme's least interval [s]
  bool multi_rate() const { return implicit() && params.flow_solve_steps > 1; }
  UndrainedTracking undrained;
  double coupling_step = 0;

  double current_stability_limit() const;

  // The flow limit bounds what the channels do within a step, not what the particles do to
  // a cell between two advances: a gas-free cell among partly saturated ones (whose gas
  // allows advances hundreds of DEM steps apart) would be squeezed by its particles past
  // the liquid's dense limit before the next advance (seed 28, saturation 0.99, reached
  // 67 GPa). So the advance interval is also bounded by the time in which each cell's own
  // deformation, at the rate of the last advance, changes its pressure by
  // kDeformationPressureChange x P0: min over free cells of f P0 V C / |dV/dt|.
  static constexpr double kDeformationPressureChange = 0.1;
  double deformation_limit = std::numeric_limits<double>::infinity();
  // The rate is the larger of the last advance's mean and the current one from the
  // particles' velocities (sum of dV/dx . v over the pore's disks): a cell whose particles
  // have just started to move fast must not wait for the next advance to show it.
  std::vector<double> volume_rate;
  std::vector<std::uint8_t> tracked;  // per cell: followed undrained (multi-rate coupling)
  void update_deformation_limit(double dt, const ParticleView& pv);

  // The explicit step has collapsed: name the cell that sets it, so the reason is visible.
  [[noreturn]] void throw_stalled(double dt, double limit, std::int64_t sub_steps) const;

  // Each cell's gradients, gathered again after every exact evaluation (which a remesh has).
  CellGradients cell_gradients;
  const CellGradients& current_cell_gradients();

  void start_tracking(const ParticleCoordinates& pc);

  // `since_solve`: the time since the last advance [s] (the flow between solves integrates it).
  bool follow_deformation(const ParticleView& pv, double since_solve);
  FlowBetweenSolves flow_between;  // scratch of flow_between_solves = linear

  // Cells at least 1 / kStiffCellRatio as stiff as the liquid at P0 follow undrained.
  static constexpr double kStiffCellRatio = 100;
  double stiff_cell_compliance() const;

  void note_undrained_stiffness();

  void set_volumes(double w);

  void update_states_and_holds();

  // Explicit sub-steps below the stability limit (pore_mass_balance.hpp); returns the last,
  // and sets `stable` to the stable step of the last one.
  double advance_explicit(double dt, double& stable);

  // The implicit scheme steps only where the explicit one would need sub-steps shorter than
  // the coupling step: an advance within the explicit stable step, or one that the explicit
  // scheme splits into sub-steps still longer than a DEM step, is computed explicitly in both
  // schemes (so a partly saturated run, whose gas allows advances hundreds of DEM steps
  // apart, is the reference's bit for bit). Without a coupling step (0): wherever the
  // explicit scheme would sub-step.
  double explicit_limit = 0;
  bool implicit_needed(double dt);

  // Linearly implicit steps (implicit_pressure.hpp), as few as the accuracy bound
  // implicit_step_ratio x the explicit limit allows (usually one); returns their length.
  // Uses the explicit limit of implicit_needed().
  double advance_implicit(double dt);

  void advance(double dt, const ParticleView& particles_view, const InteractionView& iv);

  // Checkpoints: every member above that an advance reads and the parameters do not give;
  // the totals are a cache, computed again at their first read.
  template <class Archive>
  void describe(Archive& a) {
    a("network", net), a("geometry", geom), a("x_ref", x_ref), a("y_ref", y_ref);
    a("aperture", aperture), a("channel_type", channel_type), a("interaction", interaction);
    a("fluid_channel", fluid_channel), a("interaction_version", interaction_version);
    a("interaction_count", interaction_count), a("pore_cell", pore_cell);
    a("cells", cells), a("channels", channels), a("channel_net", channel_net);
    a("volume_start", volume_start), a("volume_end", volume_end), a("scratch", scratch);
    a("implicit_step", implicit_step), a("implicit_pressure", implicit_pressure);
    a("pore_sides", pore_sides), a("side_pressure", side_pressure);
    a("force_x", force_x), a("force_y", force_y), a("force_t", force_t);
    a("pore_gauge", pore_gauge), a("shear", shear), a("statistics", stats);
    a("deformation_limit", deformation_limit), a("volume_rate", volume_rate), a("tracked", tracked);
    a("undrained", undrained), a("coupling_step", coupling_step), a("cell_gradients", cell_gradients);
    a("explicit_limit", explicit_limit);
    if constexpr (Archive::reading) totals_stale = true;
  }
};

}  // namespace porodem
