// What a run reports, and the interface it reports through. The solver does no I/O of its
// own: jobs/results/hdf5_result_writer implements ResultSink (and XDMF beside it); tests implement
// it in memory. Every quantity is SI; stress is positive in tension.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "interaction_state.hpp"

namespace porodem {

// The run's inputs and identity, written once before anything else.
struct RunHeader {
  std::string kind;              // "tension" or "permeability"
  nlohmann::json parameters;     // to_json(Parameters), every field
  std::string code_version;
  // The specimen: particle table and bond table at t = 0.
  std::vector<double> x, y, radius;             // [m]
  std::vector<std::uint8_t> weak, role;         // role: 0 free, 1 bottom, 2 top, 3 fixed
  std::vector<std::int32_t> bond_a, bond_b;     // particle indices, a < b
  std::vector<double> bond_u0;                  // reference overlap U0 [m]
  std::vector<double> bond_tensile_limit;       // T Rs^2 [N]
  std::vector<double> bond_shear_limit;         // C Rs^2 [N]
  double width = 0, height = 0, thickness = 0;  // [m]
  double dt = 0;                                // DEM time step [s]
  double dt_fluid = 0;                          // fluid time step [s], 0 when dry
};

// One row of the curve, written at the curve interval (and at the peak and the end).
// strain, gauge_strain, stress and stress_bottom are positive in the test's own sense:
// extension and tension in a tension run, shortening and compression in a compression run.
struct CurvePoint {
  double time = 0;            // [s]
  double strain = 0;          // eps_y = top displacement / H0 [-]
  double gauge_strain = 0;    // eps_g of the virtual extensometer (extensometer.hpp) [-]
  double stress = 0;          // sigma_y [Pa], tension positive (the top row's force)
  double stress_bottom = 0;   // the same from the force the bottom row receives [Pa]
  std::int64_t broken_tension = 0;
  std::int64_t broken_shear = 0;
  double kinetic_energy = 0;  // [J]
  // Fluid, zero when dry.
  double mean_pressure = 0;        // volume-weighted mean pore pressure [Pa]
  double mean_fluid_speed = 0;     // mean channel speed [m/s]
  double max_fluid_speed = 0;      // [m/s]
  double liquid_mass = 0;          // liquid water [kg] (specimen, unit third dimension)
  double gas_mass = 0;             // air [kg]
  double mean_liquid_fraction = 0; // volume-weighted [-]
  double vapour_mass = 0;          // water vapour from cavitation [kg]
  double vapour_fraction = 0;      // share of the pore volume holding vapour [-]
  // Issue 22 (both tests; lateral_gauge.hpp): the width change over the gauged middle and
  // at the end rows, expansion positive, and the area strain eps_x + eps_y over the gauged
  // middle (the extensometer's eps_y), dilation positive [-].
  double lateral_strain = 0;
  double lateral_strain_ends = 0;
  double volumetric_strain = 0;
  double max_pressure = 0;         // highest cell pressure [Pa], zero when dry
};

template <class Archive>
void describe(Archive& a, CurvePoint& c) {  // checkpoints (state_archive.hpp)
  a("time", c.time), a("strain", c.strain), a("gauge_strain", c.gauge_strain), a("stress", c.stress);
  a("stress_bottom", c.stress_bottom), a("broken_tension", c.broken_tension), a("broken_shear", c.broken_shear);
  a("kinetic_energy", c.kinetic_energy), a("mean_pressure", c.mean_pressure);
  a("mean_fluid_speed", c.mean_fluid_speed), a("max_fluid_speed", c.max_fluid_speed);
  a("liquid_mass", c.liquid_mass), a("gas_mass", c.gas_mass), a("mean_liquid_fraction", c.mean_liquid_fraction);
  a("vapour_mass", c.vapour_mass), a("vapour_fraction", c.vapour_fraction);
  a("lateral_strain", c.lateral_strain), a("lateral_strain_ends", c.lateral_strain_ends);
  a("volumetric_strain", c.volumetric_strain), a("max_pressure", c.max_pressure);
}

struct BondBreak {
  double time = 0, strain = 0;
  std::int32_t bond = 0;       // index into the header's bond table
  std::int32_t particle_a = 0, particle_b = 0;
  double x = 0, y = 0;         // contact point [m]
  BreakMode mode = BreakMode::tension;
};

template <class Archive>
void describe(Archive& a, BondBreak& e) {  // checkpoints (state_archive.hpp)
  a("time", e.time), a("strain", e.strain), a("bond", e.bond), a("particle_a", e.particle_a);
  a("particle_b", e.particle_b), a("x", e.x), a("y", e.y), a("mode", e.mode);
}

// The pore fluid at one instant (empty when dry).
struct FluidSnapshot {
  std::vector<std::int32_t> pore_a, pore_b, pore_c;  // the pore's three particles
  std::vector<double> pore_x, pore_y;                // centroid [m]
  std::vector<double> pressure;                      // [Pa]
  std::vector<double> liquid_fraction;               // [-]
  std::vector<double> vapour_fraction;               // share of the pore's volume [-]
  std::vector<double> velocity_x, velocity_y;        // pore fluid velocity [m/s]
  std::vector<double> volume;                        // void area x unit depth [m3]
  std::vector<std::int32_t> channel_pore_a, channel_pore_b;
  std::vector<double> channel_aperture;              // [m]
  std::vector<std::uint8_t> channel_type;            // 1 S2S, 2 T2T, 3 opened (broken bond)
};

template <class Archive>
void describe(Archive& a, FluidSnapshot& f) {  // checkpoints (state_archive.hpp)
  a("pore_a", f.pore_a), a("pore_b", f.pore_b), a("pore_c", f.pore_c), a("pore_x", f.pore_x);
  a("pore_y", f.pore_y), a("pressure", f.pressure), a("liquid_fraction", f.liquid_fraction);
  a("vapour_fraction", f.vapour_fraction), a("velocity_x", f.velocity_x), a("velocity_y", f.velocity_y);
  a("volume", f.volume), a("channel_pore_a", f.channel_pore_a), a("channel_pore_b", f.channel_pore_b);
  a("channel_aperture", f.channel_aperture), a("channel_type", f.channel_type);
}

struct Snapshot {
  std::string label;   // "initial", "pre_peak", "peak", "post_peak", "strain_0.0050pct", "final"
  double time = 0, strain = 0, stress = 0;
  std::vector<double> x, y;            // current positions [m]
  std::vector<double> ux, uy;          // displacement since t = 0 [m]
  std::vector<double> rotation;        // [rad]
  std::vector<double> vx, vy;          // [m/s]
  std::vector<std::uint8_t> bond_intact;  // per header bond: 1 intact, 0 broken
  FluidSnapshot fluid;
};

template <class Archive>
void describe(Archive& a, Snapshot& s) {  // checkpoints (state_archive.hpp)
  a("label", s.label), a("time", s.time), a("strain", s.strain), a("stress", s.stress);
  a("x", s.x), a("y", s.y), a("ux", s.ux), a("uy", s.uy), a("rotation", s.rotation);
  a("vx", s.vx), a("vy", s.vy), a("bond_intact", s.bond_intact), a("fluid", s.fluid);
}

// Normal and shear forces of every interaction at an instant (Fig. 8).
struct ForceNetwork {
  double time = 0, strain = 0;
  std::vector<std::int32_t> particle_a, particle_b;
  std::vector<double> normal_force;  // [N], compression positive
  std::vector<double> shear_force;   // [N]
  std::vector<std::uint8_t> bonded;  // 1 intact bond
};

template <class Archive>
void describe(Archive& a, ForceNetwork& n) {  // checkpoints (state_archive.hpp)
  a("time", n.time), a("strain", n.strain), a("particle_a", n.particle_a), a("particle_b", n.particle_b);
  a("normal_force", n.normal_force), a("shear_force", n.shear_force), a("bonded", n.bonded);
}

struct Summary {
  // "tension" or "compression" (issue 22). A compression run's peak stress is in
  // compressive_strength (compression positive) and tensile_strength is 0; summary_to_json
  // names it compressive_strength_mpa and adds "test".
  std::string test = "tension";
  double compressive_strength = 0;  // f_c [Pa]
  double tensile_strength = 0;      // f_t [Pa]
  double strain_at_peak = 0;        // [-]
  double elastic_modulus = 0;       // E from the initial linear part, gauge strain [Pa]
  double elastic_modulus_boundary = 0;  // the same fit against the boundary strain eps_y [Pa]
  double broken_fraction_at_peak = 0;
  std::int64_t particles = 0, bonds = 0, steps = 0;
  double dt = 0, dt_fluid = 0, wall_time = 0;  // [s]
  double achieved_porosity = 0, coordination_number = 0;
  std::string stop_reason;          // "max_strain", "softened" (a cancel throws RunCancelled)
  // Fluid figures (zero when dry).
  double mean_pressure_max = 0, mean_pressure_min = 0;  // [Pa]
  double mean_fluid_speed_max = 0, max_fluid_speed_at_peak = 0;  // [m/s]
  // Relative drift of the water (liquid plus vapour) and of the air. The summary also shows
  // the water's under its deprecated first name, liquid_mass_drift_rel (docs/API.md).
  double gas_mass_drift_rel = 0, water_mass_drift_rel = 0;
  // Cavitation: the largest share of the pore volume holding vapour, and the largest vapour
  // mass over the initial water mass, over the run [-].
  double cavitated_fraction_max = 0, vapour_mass_max_rel = 0;
  std::int64_t remeshes = 0;
  double time_dem = 0, time_fluid = 0, time_remesh = 0;  // [s] wall split
  nlohmann::json extra = nlohmann::json::object();  // anything else worth keeping
  // The macro-crack's broken bonds (indices into the header's bond table, ascending); in
  // the result file, not in summary_to_json (its count is `macro_crack_bonds` there).
  std::vector<std::int32_t> macro_crack_bonds;
};

class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void begin(const RunHeader& header) = 0;
  virtual void curve_point(const CurvePoint& point) = 0;
  virtual void bond_break(const BondBreak& event) = 0;
  virtual void snapshot(const Snapshot& snap) = 0;
  virtual void force_network(const ForceNetwork& network) = 0;
  // Last call of a complete run: the file becomes visible as complete only now.
  virtual void finish(const Summary& summary) = 0;
};

// A sink that keeps nothing (benchmarks, quick checks).
class NullResultSink final : public ResultSink {
 public:
  void begin(const RunHeader&) override {}
  void curve_point(const CurvePoint&) override {}
  void bond_break(const BondBreak&) override {}
  void snapshot(const Snapshot&) override {}
  void force_network(const ForceNetwork&) override {}
  void finish(const Summary&) override {}
};

// JSON of the summary with the field names of `porodem run --json` and the API (mm, MPa, GPa, %).
nlohmann::json summary_to_json(const Summary& s);

}  // namespace porodem
