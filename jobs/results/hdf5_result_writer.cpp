#include "jobs/results/hdf5_result_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <variant>

#include "jobs/results/hdf5_support.hpp"
#include "jobs/results/result_layout.hpp"

namespace porodem {

namespace {

using hdf5::Handle;
using result_layout::Dataset;

// Rows buffered per table before they go to the extendible datasets (also their chunk).
constexpr hsize_t kBufferRows = 4096;

// The attributes the layout gives a dataset.
void label(hid_t group, const Dataset& d) {
  if (d.unit[0] == '\0' && d.meaning == nullptr) return;
  Handle ds(hdf5::check(H5Dopen2(group, d.name, H5P_DEFAULT), "opening a dataset"), H5Dclose);
  if (d.unit[0] != '\0') hdf5::write_attribute(ds.get(), "unit", std::string(d.unit));
  if (d.meaning != nullptr) hdf5::write_attribute(ds.get(), "meaning", std::string(d.meaning));
}

// `table`'s dataset `name`, shaped, typed and labelled as the layout says; one the layout
// does not list, or of another element type, is a programming error.
template <typename T>
void write_dataset(hid_t group, const std::vector<Dataset>& table, std::string_view name,
                   const std::vector<T>& v) {
  const Dataset& d = result_layout::find(table, name);
  if (d.type != result_layout::type_of<T>())
    throw std::logic_error("Hdf5ResultWriter: " + std::string(name) +
                           " is not of the layout's type");
  hdf5::write_array(group, d.name, hdf5::native_type<T>(), v.data(), v.size() / d.components,
                    d.components);
  label(group, d);
}

void write_text(hid_t group, const std::vector<Dataset>& table, std::string_view name,
                const std::string& text) {
  const Dataset& d = result_layout::find(table, name);
  if (d.type != result_layout::Type::text)
    throw std::logic_error("Hdf5ResultWriter: " + std::string(name) + " is not a text dataset");
  hdf5::write_string_dataset(group, d.name, text);
}

// One extendible column of a streamed table, filled from its field of each record.
template <class Record>
class StreamedColumn {
 public:
  virtual ~StreamedColumn() = default;
  virtual void push(const Record& r) = 0;
  virtual void flush() = 0;
  virtual void close() = 0;
};

template <class Record, typename Field>
class FieldColumn final : public StreamedColumn<Record> {
  using Stored = result_layout::stored_t<Field>;

 public:
  FieldColumn(hid_t group, const Dataset& d, Field Record::*field)
      : field_(field),
        column_(group, d.name, hdf5::native_type<Stored>(), hdf5::native_type<Stored>(),
                kBufferRows) {
    label(group, d);
    rows_.reserve(kBufferRows);
  }
  void push(const Record& r) override { rows_.push_back(static_cast<Stored>(r.*field_)); }
  void flush() override {
    column_.append(rows_.data(), rows_.size());
    rows_.clear();
  }
  void close() override {
    flush();
    column_.close();
  }

 private:
  Field Record::*field_;
  hdf5::AppendableColumn column_;
  std::vector<Stored> rows_;
};

// /curve or /breaks: a column per layout column, written kBufferRows records at a time.
template <class Record>
class StreamedTable {
 public:
  StreamedTable(hid_t group, const std::vector<result_layout::Column<Record>>& columns) {
    for (const auto& c : columns)
      std::visit(
          [&]<typename Field>(Field Record::*field) {
            columns_.push_back(std::make_unique<FieldColumn<Record, Field>>(group, c, field));
          },
          c.field);
  }
  void push(const Record& r) {
    for (auto& c : columns_) c->push(r);
    if (++rows_ % kBufferRows == 0)
      for (auto& c : columns_) c->flush();
  }
  void close() {
    for (auto& c : columns_) c->close();
  }

 private:
  std::vector<std::unique_ptr<StreamedColumn<Record>>> columns_;
  size_t rows_ = 0;
};

// Three components per row; the third is zero (the model is 2-D, ParaView wants 3-D).
std::vector<double> interleave3(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(3 * a.size(), 0.0);
  for (size_t i = 0; i < a.size(); ++i) {
    out[3 * i] = a[i];
    out[3 * i + 1] = b[i];
  }
  return out;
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

  std::optional<StreamedTable<CurvePoint>> curve;
  std::optional<StreamedTable<BondBreak>> breaks;

  // Closes the datasets before the file: their handles would otherwise keep it open.
  void release() {
    curve.reset();
    breaks.reset();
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
    write_text(inputs.get(), result_layout::input_datasets(), "parameters_json",
               h.parameters.dump());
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
    const auto& specimen = result_layout::specimen_datasets();
    write_dataset(g, specimen, "x", h.x);
    write_dataset(g, specimen, "y", h.y);
    write_dataset(g, specimen, "radius", h.radius);
    write_dataset(g, specimen, "role", h.role);
    write_dataset(g, specimen, "weak", h.weak);
    std::vector<std::int32_t> index(n);
    std::iota(index.begin(), index.end(), 0);
    write_dataset(g, specimen, "vertex_index", index);
    Handle bonds_group = hdf5::create_group(g, "bonds");
    const hid_t bg = bonds_group.get();
    const auto& bonds = result_layout::specimen_bond_datasets();
    write_dataset(bg, bonds, "a", h.bond_a);
    write_dataset(bg, bonds, "b", h.bond_b);
    write_dataset(bg, bonds, "u0", h.bond_u0);
    write_dataset(bg, bonds, "tensile_limit", h.bond_tensile_limit);
    write_dataset(bg, bonds, "shear_limit", h.bond_shear_limit);
  }
  s.curve_group = hdf5::create_group(root, "curve");
  s.curve.emplace(s.curve_group.get(), result_layout::curve_columns());
  s.breaks_group = hdf5::create_group(root, "breaks");
  s.breaks.emplace(s.breaks_group.get(), result_layout::break_columns());

  s.snapshots_group = hdf5::create_group(root, "snapshots");
  s.particles = n;
  s.bonds = m;
  s.begun = true;
}

void Hdf5ResultWriter::curve_point(const CurvePoint& p) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: curve_point outside a run");
  hdf5::Lock lock;
  s.curve->push(p);
}

void Hdf5ResultWriter::bond_break(const BondBreak& e) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: bond_break outside a run");
  hdf5::Lock lock;
  s.breaks->push(e);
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
  const auto& datasets = result_layout::snapshot_datasets();
  write_dataset(gid, datasets, "x", snap.x);
  write_dataset(gid, datasets, "y", snap.y);
  write_dataset(gid, datasets, "xyz", interleave3(snap.x, snap.y));
  write_dataset(gid, datasets, "ux", snap.ux);
  write_dataset(gid, datasets, "uy", snap.uy);
  write_dataset(gid, datasets, "displacement", interleave3(snap.ux, snap.uy));
  write_dataset(gid, datasets, "rotation", snap.rotation);
  write_dataset(gid, datasets, "vx", snap.vx);
  write_dataset(gid, datasets, "vy", snap.vy);
  write_dataset(gid, datasets, "velocity", interleave3(snap.vx, snap.vy));
  write_dataset(gid, datasets, "bond_intact", snap.bond_intact);
  if (pores > 0 || channels > 0) {
    Handle fg = hdf5::create_group(gid, "fluid");
    const hid_t fid = fg.get();
    const auto& fluid = result_layout::fluid_datasets();
    write_dataset(fid, fluid, "pore_a", f.pore_a);
    write_dataset(fid, fluid, "pore_b", f.pore_b);
    write_dataset(fid, fluid, "pore_c", f.pore_c);
    std::vector<std::int32_t> triangles(3 * pores);
    for (size_t i = 0; i < pores; ++i) {
      triangles[3 * i] = f.pore_a[i];
      triangles[3 * i + 1] = f.pore_b[i];
      triangles[3 * i + 2] = f.pore_c[i];
    }
    write_dataset(fid, fluid, "triangles", triangles);
    write_dataset(fid, fluid, "pore_x", f.pore_x);
    write_dataset(fid, fluid, "pore_y", f.pore_y);
    write_dataset(fid, fluid, "pressure", f.pressure);
    write_dataset(fid, fluid, "liquid_fraction", f.liquid_fraction);
    write_dataset(fid, fluid, "vapour_fraction", vapour_fraction_of(f));
    write_dataset(fid, fluid, "velocity_x", f.velocity_x);
    write_dataset(fid, fluid, "velocity_y", f.velocity_y);
    write_dataset(fid, fluid, "velocity", interleave3(f.velocity_x, f.velocity_y));
    write_dataset(fid, fluid, "volume", f.volume);
    write_dataset(fid, fluid, "channel_pore_a", f.channel_pore_a);
    write_dataset(fid, fluid, "channel_pore_b", f.channel_pore_b);
    write_dataset(fid, fluid, "channel_aperture", f.channel_aperture);
    write_dataset(fid, fluid, "channel_type", f.channel_type);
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
  const auto& datasets = result_layout::force_network_datasets();
  write_dataset(g.get(), datasets, "particle_a", net.particle_a);
  write_dataset(g.get(), datasets, "particle_b", net.particle_b);
  write_dataset(g.get(), datasets, "normal_force", net.normal_force);
  write_dataset(g.get(), datasets, "shear_force", net.shear_force);
  write_dataset(g.get(), datasets, "bonded", net.bonded);
}

void Hdf5ResultWriter::finish(const Summary& summary) {
  State& s = *state_;
  if (!s.begun || s.finished) throw std::logic_error("Hdf5ResultWriter: finish outside a run");
  const nlohmann::json j = summary_to_json(summary);
  {
    hdf5::Lock lock;
    s.curve->close();
    s.breaks->close();
    const hid_t root = s.file.get();
    {
      Handle g = hdf5::create_group(root, "summary");
      for (const auto& [key, value] : j.items()) {
        if (key != "json") write_json_attribute(g.get(), key, value);
      }
      write_text(g.get(), result_layout::summary_datasets(), "json", j.dump());
    }
    {
      // The macro-crack (docs/MODEL.md "Crack pattern"): bond indices into /specimen's bonds.
      Handle g = hdf5::create_group(root, "crack");
      write_dataset(g.get(), result_layout::crack_datasets(), "macro_crack_bonds",
                    summary.macro_crack_bonds);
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
