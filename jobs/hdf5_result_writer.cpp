#include "hdf5_result_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "hdf5_support.hpp"
#include "result_layout.hpp"

namespace porodem {

namespace {

using hdf5::Handle;

// Rows buffered per table before they go to the extendible datasets (also their chunk).
constexpr hsize_t kBufferRows = 4096;

// One extendible column and the rows not yet written to it.
template <typename T>
class BufferedColumn {
 public:
  BufferedColumn(hid_t group, const std::string& name, const char* unit)
      : column_(group, name, hdf5::native_type<T>(), hdf5::native_type<T>(), kBufferRows) {
    if (unit != nullptr && unit[0] != '\0') {
      Handle d(hdf5::check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "opening a column"),
               H5Dclose);
      hdf5::write_attribute(d.get(), "unit", std::string(unit));
    }
    rows_.reserve(kBufferRows);
  }
  void push(T v) { rows_.push_back(v); }
  void flush() {
    column_.append(rows_.data(), rows_.size());
    rows_.clear();
  }
  void close() {
    flush();
    column_.close();
  }

 private:
  hdf5::AppendableColumn column_;
  std::vector<T> rows_;
};

template <typename T>
void write_column(hid_t group, const std::string& name, const std::vector<T>& v,
                  const char* unit = "") {
  hdf5::write_array(group, name, v);
  if (unit[0] != '\0') {
    Handle d(hdf5::check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "opening a dataset"),
             H5Dclose);
    hdf5::write_attribute(d.get(), "unit", std::string(unit));
  }
}

// Three components per row; the third is zero (the model is 2-D, ParaView wants 3-D).
std::vector<double> interleave3(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(3 * a.size(), 0.0);
  for (size_t i = 0; i < a.size(); ++i) {
    out[3 * i] = a[i];
    out[3 * i + 1] = b[i];
  }
  return out;
}

void write_vector3(hid_t group, const std::string& name, const std::vector<double>& a,
                   const std::vector<double>& b, const char* unit) {
  const std::vector<double> v = interleave3(a, b);
  hdf5::write_array(group, name, H5T_NATIVE_DOUBLE, v.data(), a.size(), 3);
  Handle d(hdf5::check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "opening a dataset"),
           H5Dclose);
  hdf5::write_attribute(d.get(), "unit", std::string(unit));
}

// JSON scalars as HDF5 attributes; anything else only lives in the stored JSON.
void write_json_attribute(hid_t loc, const std::string& name, const nlohmann::json& v) {
  if (v.is_number_integer() || v.is_boolean()) {
    hdf5::write_attribute(loc, name, v.is_boolean() ? std::int64_t{v.get<bool>()}
                                                    : v.get<std::int64_t>());
  } else if (v.is_number()) {
    hdf5::write_attribute(loc, name, v.get<double>());
  } else if (v.is_string()) {
    hdf5::write_attribute(loc, name, v.get<std::string>());
  } else if (!v.is_null()) {
    hdf5::write_attribute(loc, name, v.dump());
  }
}

template <typename V>
void require_size(const V& v, size_t n, const char* what) {
  if (v.size() != n)
    throw std::invalid_argument(std::string("Hdf5ResultWriter: ") + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
}

// A fluid model without cavitation leaves vapour_fraction empty: no pore holds vapour. Every
// wet snapshot gets the dataset, so a reader finds it wherever it finds liquid_fraction.
std::vector<double> vapour_fraction_of(const FluidSnapshot& f) {
  return f.vapour_fraction.empty() ? std::vector<double>(f.pore_a.size(), 0.0)
                                   : f.vapour_fraction;
}

// Group names keep to [A-Za-z0-9._-] so that they are safe in HDF5 paths and in XDMF's
// "file:/path" references; the label itself is kept verbatim as an attribute.
std::string group_label(const std::string& label) {
  std::string s = label.empty() ? std::string("snapshot") : label;
  for (char& c : s) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!keep) c = '_';
  }
  return s;
}

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  const std::string ext = ".h5";
  if (h5_path.size() > ext.size() &&
      h5_path.compare(h5_path.size() - ext.size(), ext.size(), ext) == 0)
    return h5_path.substr(0, h5_path.size() - ext.size()) + ".xdmf";
  return h5_path + ".xdmf";
}

struct Hdf5ResultWriter::State {
  struct SnapshotEntry {
    std::string name;
    double time;
    size_t pores;  // 0: dry
  };

  Handle file;
  Handle curve_group, breaks_group, snapshots_group;
  bool begun = false;
  bool finished = false;
  size_t particles = 0, bonds = 0;
  std::vector<SnapshotEntry> snapshots;

  std::optional<BufferedColumn<double>> c_time, c_strain, c_gauge_strain, c_stress, c_stress_bottom;
  std::optional<BufferedColumn<std::int64_t>> c_broken_tension, c_broken_shear;
  std::optional<BufferedColumn<double>> c_kinetic_energy, c_mean_pressure, c_mean_fluid_speed,
      c_max_fluid_speed, c_liquid_mass, c_gas_mass, c_mean_liquid_fraction, c_vapour_mass,
      c_vapour_fraction, c_lateral_strain, c_lateral_strain_ends, c_volumetric_strain, c_max_pressure;
  size_t curve_rows = 0;

  std::optional<BufferedColumn<double>> b_time, b_strain;
  std::optional<BufferedColumn<std::int32_t>> b_bond, b_particle_a, b_particle_b;
  std::optional<BufferedColumn<double>> b_x, b_y;
  std::optional<BufferedColumn<std::uint8_t>> b_mode;
  size_t break_rows = 0;

  void flush_curve() {
    c_time->flush(); c_strain->flush(); c_gauge_strain->flush(); c_stress->flush(); c_stress_bottom->flush();
    c_broken_tension->flush(); c_broken_shear->flush(); c_kinetic_energy->flush();
    c_mean_pressure->flush(); c_mean_fluid_speed->flush(); c_max_fluid_speed->flush();
    c_liquid_mass->flush(); c_gas_mass->flush(); c_mean_liquid_fraction->flush();
    c_vapour_mass->flush(); c_vapour_fraction->flush();
    c_lateral_strain->flush(); c_lateral_strain_ends->flush(); c_volumetric_strain->flush(); c_max_pressure->flush();
  }
  void flush_breaks() {
    b_time->flush(); b_strain->flush(); b_bond->flush(); b_particle_a->flush();
    b_particle_b->flush(); b_x->flush(); b_y->flush(); b_mode->flush();
  }
  void close_tables() {
    c_time->close(); c_strain->close(); c_gauge_strain->close(); c_stress->close(); c_stress_bottom->close();
    c_broken_tension->close(); c_broken_shear->close(); c_kinetic_energy->close();
    c_mean_pressure->close(); c_mean_fluid_speed->close(); c_max_fluid_speed->close();
    c_liquid_mass->close(); c_gas_mass->close(); c_mean_liquid_fraction->close();
    c_vapour_mass->close(); c_vapour_fraction->close();
    c_lateral_strain->close(); c_lateral_strain_ends->close(); c_volumetric_strain->close(); c_max_pressure->close();
    b_time->close(); b_strain->close(); b_bond->close(); b_particle_a->close();
    b_particle_b->close(); b_x->close(); b_y->close(); b_mode->close();
  }
  // Closes the datasets before the file: their handles would otherwise keep it open.
  void release() {
    c_time.reset(); c_strain.reset(); c_gauge_strain.reset(); c_stress.reset(); c_stress_bottom.reset(); c_broken_tension.reset();
    c_broken_shear.reset(); c_kinetic_energy.reset(); c_mean_pressure.reset();
    c_mean_fluid_speed.reset(); c_max_fluid_speed.reset(); c_liquid_mass.reset();
    c_gas_mass.reset(); c_mean_liquid_fraction.reset(); c_vapour_mass.reset();
    c_vapour_fraction.reset();
    c_lateral_strain.reset(); c_lateral_strain_ends.reset(); c_volumetric_strain.reset(); c_max_pressure.reset();
    b_time.reset(); b_strain.reset(); b_bond.reset(); b_particle_a.reset();
    b_particle_b.reset(); b_x.reset(); b_y.reset(); b_mode.reset();
    curve_group.reset(); breaks_group.reset(); snapshots_group.reset();
  }
};

Hdf5ResultWriter::Hdf5ResultWriter(std::string path)
    : path_(std::move(path)),
      part_path_(path_ + ".part"),
      xdmf_path_(xdmf_path_for(path_)),
      state_(std::make_unique<State>()) {
  hdf5::Lock lock;
  Handle fapl(hdf5::check(H5Pcreate(H5P_FILE_ACCESS), "creating file properties"), H5Pclose);
  hdf5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "setting the close degree");
  const hid_t f = H5Fcreate(part_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (f < 0) throw hdf5::Error("cannot create result file " + part_path_);
  state_->file = Handle(f, H5Fclose);
}

Hdf5ResultWriter::~Hdf5ResultWriter() {
  if (state_->finished) return;
  hdf5::Lock lock;
  state_->release();
  state_->file.reset();
  std::error_code ec;
  // When the close failed (disk full), libhdf5 keeps the file open: emptied first, the
  // deleted .part gives its space back at once instead of when the process ends.
  std::filesystem::resize_file(part_path_, 0, ec);
  std::filesystem::remove(part_path_, ec);
  std::filesystem::remove(xdmf_path_ + ".part", ec);
}

void Hdf5ResultWriter::begin(const RunHeader& h) {
  if (state_->begun) throw std::logic_error("Hdf5ResultWriter: begin() called twice");
  const size_t n = h.x.size();
  const size_t m = h.bond_a.size();
  require_size(h.y, n, "header y");
  require_size(h.radius, n, "header radius");
  require_size(h.weak, n, "header weak");
  require_size(h.role, n, "header role");
  require_size(h.bond_b, m, "header bond_b");
  require_size(h.bond_u0, m, "header bond_u0");
  require_size(h.bond_tensile_limit, m, "header bond_tensile_limit");
  require_size(h.bond_shear_limit, m, "header bond_shear_limit");

  hdf5::Lock lock;
  State& s = *state_;
  const hid_t root = s.file.get();
  hdf5::write_attribute(root, "format", std::string(result_layout::kFormat));
  hdf5::write_attribute(root, "format_version", std::int64_t{result_layout::kFormatVersion});
  hdf5::write_attribute(root, "code_version", h.code_version);
  hdf5::write_attribute(root, "kind", h.kind);
  hdf5::write_attribute(root, "complete", std::int64_t{0});
  if (h.parameters.is_object()) {
    for (const auto& [key, value] : h.parameters.items())
      if (!result_layout::is_reserved_root_attribute(key)) write_json_attribute(root, key, value);
  }
  {
    Handle inputs = hdf5::create_group(root, "inputs");
    hdf5::write_string_dataset(inputs.get(), "parameters_json", h.parameters.dump());
  }
  {
    Handle spec = hdf5::create_group(root, "specimen");
    const hid_t g = spec.get();
    hdf5::write_attribute(g, "width", h.width);
    hdf5::write_attribute(g, "height", h.height);
    hdf5::write_attribute(g, "thickness", h.thickness);
    hdf5::write_attribute(g, "dt", h.dt);
    hdf5::write_attribute(g, "dt_fluid", h.dt_fluid);
    hdf5::write_attribute(g, "particles", static_cast<std::int64_t>(n));
    hdf5::write_attribute(g, "bonds", static_cast<std::int64_t>(m));
    write_column(g, "x", h.x, "m");
    write_column(g, "y", h.y, "m");
    write_column(g, "radius", h.radius, "m");
    write_column(g, "weak", h.weak);
    write_column(g, "role", h.role);
    std::vector<std::int32_t> index(n);
    std::iota(index.begin(), index.end(), 0);
    write_column(g, "vertex_index", index);
    Handle bonds = hdf5::create_group(g, "bonds");
    write_column(bonds.get(), "a", h.bond_a);
    write_column(bonds.get(), "b", h.bond_b);
    write_column(bonds.get(), "u0", h.bond_u0, "m");
    write_column(bonds.get(), "tensile_limit", h.bond_tensile_limit, "N");
    write_column(bonds.get(), "shear_limit", h.bond_shear_limit, "N");
  }
  s.curve_group = hdf5::create_group(root, "curve");
  const hid_t c = s.curve_group.get();
  s.c_time.emplace(c, "time", "s");
  s.c_strain.emplace(c, "strain", "1");
  s.c_gauge_strain.emplace(c, "gauge_strain", "1");
  s.c_stress.emplace(c, "stress", "Pa");
  s.c_stress_bottom.emplace(c, "stress_bottom", "Pa");
  s.c_broken_tension.emplace(c, "broken_tension", "1");
  s.c_broken_shear.emplace(c, "broken_shear", "1");
  s.c_kinetic_energy.emplace(c, "kinetic_energy", "J");
  s.c_mean_pressure.emplace(c, "mean_pressure", "Pa");
  s.c_mean_fluid_speed.emplace(c, "mean_fluid_speed", "m/s");
  s.c_max_fluid_speed.emplace(c, "max_fluid_speed", "m/s");
  s.c_liquid_mass.emplace(c, "liquid_mass", "kg");
  s.c_gas_mass.emplace(c, "gas_mass", "kg");
  s.c_mean_liquid_fraction.emplace(c, "mean_liquid_fraction", "1");
  s.c_vapour_mass.emplace(c, "vapour_mass", "kg");
  s.c_vapour_fraction.emplace(c, "vapour_fraction", "1");
  s.c_lateral_strain.emplace(c, "lateral_strain", "1");
  s.c_lateral_strain_ends.emplace(c, "lateral_strain_ends", "1");
  s.c_volumetric_strain.emplace(c, "volumetric_strain", "1");
  s.c_max_pressure.emplace(c, "max_pressure", "Pa");

  s.breaks_group = hdf5::create_group(root, "breaks");
  const hid_t b = s.breaks_group.get();
  s.b_time.emplace(b, "time", "s");
  s.b_strain.emplace(b, "strain", "1");
  s.b_bond.emplace(b, "bond", "");
  s.b_particle_a.emplace(b, "particle_a", "");
  s.b_particle_b.emplace(b, "particle_b", "");
  s.b_x.emplace(b, "x", "m");
  s.b_y.emplace(b, "y", "m");
  s.b_mode.emplace(b, "mode", "");
  {
    Handle d(hdf5::check(H5Dopen2(b, "mode", H5P_DEFAULT), "opening breaks/mode"), H5Dclose);
    hdf5::write_attribute(d.get(), "meaning", std::string("1 tension, 2 shear"));
  }

  s.snapshots_group = hdf5::create_group(root, "snapshots");
  s.particles = n;
  s.bonds = m;
  s.begun = true;
}

void Hdf5ResultWriter::curve_point(const CurvePoint& p) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: curve_point outside a run");
  hdf5::Lock lock;
  s.c_time->push(p.time);
  s.c_strain->push(p.strain);
  s.c_gauge_strain->push(p.gauge_strain);
  s.c_stress->push(p.stress);
  s.c_stress_bottom->push(p.stress_bottom);
  s.c_broken_tension->push(p.broken_tension);
  s.c_broken_shear->push(p.broken_shear);
  s.c_kinetic_energy->push(p.kinetic_energy);
  s.c_mean_pressure->push(p.mean_pressure);
  s.c_mean_fluid_speed->push(p.mean_fluid_speed);
  s.c_max_fluid_speed->push(p.max_fluid_speed);
  s.c_liquid_mass->push(p.liquid_mass);
  s.c_gas_mass->push(p.gas_mass);
  s.c_mean_liquid_fraction->push(p.mean_liquid_fraction);
  s.c_vapour_mass->push(p.vapour_mass);
  s.c_lateral_strain->push(p.lateral_strain);
  s.c_lateral_strain_ends->push(p.lateral_strain_ends);
  s.c_volumetric_strain->push(p.volumetric_strain);
  s.c_max_pressure->push(p.max_pressure);
  s.c_vapour_fraction->push(p.vapour_fraction);
  if (++s.curve_rows % kBufferRows == 0) s.flush_curve();
}

void Hdf5ResultWriter::bond_break(const BondBreak& e) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: bond_break outside a run");
  hdf5::Lock lock;
  s.b_time->push(e.time);
  s.b_strain->push(e.strain);
  s.b_bond->push(e.bond);
  s.b_particle_a->push(e.particle_a);
  s.b_particle_b->push(e.particle_b);
  s.b_x->push(e.x);
  s.b_y->push(e.y);
  s.b_mode->push(static_cast<std::uint8_t>(e.mode));
  if (++s.break_rows % kBufferRows == 0) s.flush_breaks();
}

void Hdf5ResultWriter::snapshot(const Snapshot& snap) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: snapshot outside a run");
  const size_t n = s.particles;
  require_size(snap.x, n, "snapshot x");
  require_size(snap.y, n, "snapshot y");
  require_size(snap.ux, n, "snapshot ux");
  require_size(snap.uy, n, "snapshot uy");
  require_size(snap.rotation, n, "snapshot rotation");
  require_size(snap.vx, n, "snapshot vx");
  require_size(snap.vy, n, "snapshot vy");
  require_size(snap.bond_intact, s.bonds, "snapshot bond_intact");
  const FluidSnapshot& f = snap.fluid;
  const size_t pores = f.pore_a.size();
  const size_t channels = f.channel_pore_a.size();
  require_size(f.pore_b, pores, "fluid pore_b");
  require_size(f.pore_c, pores, "fluid pore_c");
  require_size(f.pore_x, pores, "fluid pore_x");
  require_size(f.pore_y, pores, "fluid pore_y");
  require_size(f.pressure, pores, "fluid pressure");
  require_size(f.liquid_fraction, pores, "fluid liquid_fraction");
  if (!f.vapour_fraction.empty()) require_size(f.vapour_fraction, pores, "fluid vapour_fraction");
  require_size(f.velocity_x, pores, "fluid velocity_x");
  require_size(f.velocity_y, pores, "fluid velocity_y");
  require_size(f.volume, pores, "fluid volume");
  require_size(f.channel_pore_b, channels, "fluid channel_pore_b");
  require_size(f.channel_aperture, channels, "fluid channel_aperture");
  require_size(f.channel_type, channels, "fluid channel_type");
  for (size_t i = 0; i < pores; ++i) {
    for (std::int32_t v : {f.pore_a[i], f.pore_b[i], f.pore_c[i]})
      if (v < 0 || static_cast<size_t>(v) >= n)
        throw std::invalid_argument("Hdf5ResultWriter: pore corner outside the particle table");
  }

  char prefix[24];
  std::snprintf(prefix, sizeof prefix, "%03zu_", s.snapshots.size());
  const std::string name = prefix + group_label(snap.label);

  hdf5::Lock lock;
  Handle g = hdf5::create_group(s.snapshots_group.get(), name);
  const hid_t gid = g.get();
  hdf5::write_attribute(gid, "label", snap.label);
  hdf5::write_attribute(gid, "time", snap.time);
  hdf5::write_attribute(gid, "strain", snap.strain);
  hdf5::write_attribute(gid, "stress", snap.stress);
  hdf5::write_attribute(gid, "index", static_cast<std::int64_t>(s.snapshots.size()));
  write_column(gid, "x", snap.x, "m");
  write_column(gid, "y", snap.y, "m");
  write_column(gid, "ux", snap.ux, "m");
  write_column(gid, "uy", snap.uy, "m");
  write_column(gid, "rotation", snap.rotation, "rad");
  write_column(gid, "vx", snap.vx, "m/s");
  write_column(gid, "vy", snap.vy, "m/s");
  write_column(gid, "bond_intact", snap.bond_intact);
  write_vector3(gid, "xyz", snap.x, snap.y, "m");
  write_vector3(gid, "displacement", snap.ux, snap.uy, "m");
  write_vector3(gid, "velocity", snap.vx, snap.vy, "m/s");
  if (pores > 0 || channels > 0) {
    Handle fg = hdf5::create_group(gid, "fluid");
    const hid_t fid = fg.get();
    write_column(fid, "pore_a", f.pore_a);
    write_column(fid, "pore_b", f.pore_b);
    write_column(fid, "pore_c", f.pore_c);
    write_column(fid, "pore_x", f.pore_x, "m");
    write_column(fid, "pore_y", f.pore_y, "m");
    write_column(fid, "pressure", f.pressure, "Pa");
    write_column(fid, "liquid_fraction", f.liquid_fraction, "1");
    write_column(fid, "vapour_fraction", vapour_fraction_of(f), "1");
    write_column(fid, "velocity_x", f.velocity_x, "m/s");
    write_column(fid, "velocity_y", f.velocity_y, "m/s");
    write_column(fid, "volume", f.volume, "m3");
    write_column(fid, "channel_pore_a", f.channel_pore_a);
    write_column(fid, "channel_pore_b", f.channel_pore_b);
    write_column(fid, "channel_aperture", f.channel_aperture, "m");
    write_column(fid, "channel_type", f.channel_type);
    std::vector<std::int32_t> triangles(3 * pores);
    for (size_t i = 0; i < pores; ++i) {
      triangles[3 * i] = f.pore_a[i];
      triangles[3 * i + 1] = f.pore_b[i];
      triangles[3 * i + 2] = f.pore_c[i];
    }
    hdf5::write_array(fid, "triangles", H5T_NATIVE_INT32, triangles.data(), pores, 3);
    write_vector3(fid, "velocity", f.velocity_x, f.velocity_y, "m/s");
  }
  s.snapshots.push_back({name, snap.time, pores});
}

void Hdf5ResultWriter::force_network(const ForceNetwork& net) {
  State& s = *state_;
  if (!s.begun || s.finished)
    throw std::logic_error("Hdf5ResultWriter: force_network outside a run");
  const size_t k = net.particle_a.size();
  require_size(net.particle_b, k, "force network particle_b");
  require_size(net.normal_force, k, "force network normal_force");
  require_size(net.shear_force, k, "force network shear_force");
  require_size(net.bonded, k, "force network bonded");
  hdf5::Lock lock;
  const hid_t root = s.file.get();
  // A later peak replaces the network recorded at an earlier one.
  if (hdf5::exists(root, "force_network"))
    hdf5::check(H5Ldelete(root, "force_network", H5P_DEFAULT), "replacing force_network");
  Handle g = hdf5::create_group(root, "force_network");
  hdf5::write_attribute(g.get(), "time", net.time);
  hdf5::write_attribute(g.get(), "strain", net.strain);
  write_column(g.get(), "particle_a", net.particle_a);
  write_column(g.get(), "particle_b", net.particle_b);
  write_column(g.get(), "normal_force", net.normal_force, "N");
  write_column(g.get(), "shear_force", net.shear_force, "N");
  write_column(g.get(), "bonded", net.bonded);
}

void Hdf5ResultWriter::finish(const Summary& summary) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: finish outside a run");
  const nlohmann::json j = summary_to_json(summary);
  {
    hdf5::Lock lock;
    s.close_tables();
    const hid_t root = s.file.get();
    {
      Handle g = hdf5::create_group(root, "summary");
      for (const auto& [key, value] : j.items()) {
        if (key != "json") write_json_attribute(g.get(), key, value);
      }
      hdf5::write_string_dataset(g.get(), "json", j.dump());
    }
    {
      // The macro-crack (docs/MODEL.md "Crack pattern"): bond indices into /specimen's bonds.
      Handle g = hdf5::create_group(root, "crack");
      write_column(g.get(), "macro_crack_bonds", summary.macro_crack_bonds);
    }
    hdf5::write_attribute(root, "complete", std::int64_t{1});
    s.release();
    s.file.close("closing the result file");
  }

  // XDMF first: once the .h5 exists under its final name, everything beside it does too.
  const std::string xdmf_part = xdmf_path_ + ".part";
  {
    std::ofstream out(xdmf_part, std::ios::trunc);
    const std::string h5_name = std::filesystem::path(path_).filename().string();
    out << result_layout::xdmf_document(h5_name, s.particles, [&] {
      std::vector<result_layout::XdmfStep> steps;
      for (const auto& e : s.snapshots) steps.push_back({e.name, e.time, e.pores});
      return steps;
    }());
    out.close();
    if (!out) throw std::runtime_error("cannot write " + xdmf_part);
  }
  hdf5::durable_rename(xdmf_part, xdmf_path_);
  hdf5::durable_rename(part_path_, path_);
  s.finished = true;
}

}  // namespace porodem
