#include "jobs/results/result_layout.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "jobs/text_utilities.hpp"

namespace porodem::result_layout {

bool is_reserved_root_attribute(std::string_view name) {
  return name == "format" || name == "format_version" || name == "code_version" ||
         name == "kind" || name == "complete";
}

const std::vector<Column<CurvePoint>>& curve_columns() {
  using P = CurvePoint;
  static const std::vector<Column<P>> columns = {
      column("time", "s", &P::time, "time since the start of loading"),
      column("strain", "1", &P::strain, "eps_y, the top row's displacement over H0"),
      column("stress", "Pa", &P::stress, "sigma_y from the top row's force"),
      column("broken_tension", "1", &P::broken_tension, "bonds broken in tension so far"),
      column("broken_shear", "1", &P::broken_shear, "bonds broken in shear so far"),
      column("kinetic_energy", "J", &P::kinetic_energy, "of the particles"),
      column("mean_pressure", "Pa", &P::mean_pressure, "volume-weighted pore pressure"),
      column("mean_fluid_speed", "m/s", &P::mean_fluid_speed, "mean channel speed"),
      column("max_fluid_speed", "m/s", &P::max_fluid_speed, "highest channel speed"),
      column("liquid_mass", "kg", &P::liquid_mass, "liquid water"),
      column("gas_mass", "kg", &P::gas_mass, "air"),
      column("mean_liquid_fraction", "1", &P::mean_liquid_fraction, "volume-weighted"),
      column("vapour_mass", "kg", &P::vapour_mass, "water vapour from cavitation", true),
      column("vapour_fraction", "1", &P::vapour_fraction,
             "share of the pore volume holding vapour", true),
      // Appended, so that the columns scripts read by position keep their place.
      column("gauge_strain", "1", &P::gauge_strain, "the virtual extensometer's strain", true),
      column("stress_bottom", "Pa", &P::stress_bottom, "sigma_y from the bottom row's force",
             true),
      // Issue 22 (compression): lateral gauges, area strain, highest pore pressure.
      column("lateral_strain", "1", &P::lateral_strain,
             "width change over the gauged middle, expansion positive", true),
      column("lateral_strain_ends", "1", &P::lateral_strain_ends,
             "width change at the end rows, expansion positive", true),
      column("volumetric_strain", "1", &P::volumetric_strain,
             "area strain of the gauged middle, dilation positive", true),
      column("max_pressure", "Pa", &P::max_pressure, "highest cell pressure", true),
  };
  return columns;
}

const std::vector<Column<BondBreak>>& break_columns() {
  using B = BondBreak;
  static const std::vector<Column<B>> columns = {
      column("time", "s", &B::time, "when the bond broke"),
      column("strain", "1", &B::strain, "eps_y when the bond broke"),
      column("bond", "1", &B::bond, "index into /specimen/bonds"),
      column("particle_a", "1", &B::particle_a, "the bond's first particle"),
      column("particle_b", "1", &B::particle_b, "the bond's second particle"),
      column("x", "m", &B::x, "contact point"),
      column("y", "m", &B::y, "contact point"),
      column("mode", "1", &B::mode, "how the bond broke", false, "1 tension, 2 shear"),
  };
  return columns;
}

// The whole-array tables below keep the units files have always had: indices, flags and
// codes carry none.

const std::vector<Dataset>& input_datasets() {
  static const std::vector<Dataset> datasets = {
      {"parameters_json", "", Type::text, "the parameters as JSON (to_json(Parameters))"},
  };
  return datasets;
}

const std::vector<Dataset>& specimen_datasets() {
  static const std::vector<Dataset> datasets = {
      {"x", "m", Type::float64, "particle centres at t = 0"},
      {"y", "m", Type::float64, "particle centres at t = 0"},
      {.name = "radius", .unit = "m", .type = Type::float64, .description = "particle radii",
       .xdmf = true},
      {.name = "role", .unit = "", .type = Type::uint8,
       .description = "0 free, 1 bottom row, 2 top row, 3 fixed", .xdmf = true},
      {.name = "weak", .unit = "", .type = Type::uint8, .description = "1: a weak particle",
       .xdmf = true},
      {"vertex_index", "", Type::int32, "0..N-1: the XDMF point cells"},
  };
  return datasets;
}

const std::vector<Dataset>& specimen_bond_datasets() {
  static const std::vector<Dataset> datasets = {
      {"a", "", Type::int32, "the bond's first particle, a < b"},
      {"b", "", Type::int32, "the bond's second particle"},
      {"u0", "m", Type::float64, "reference overlap U0"},
      {"tensile_limit", "N", Type::float64, "T Rs^2"},
      {"shear_limit", "N", Type::float64, "C Rs^2"},
  };
  return datasets;
}

// Each vector beside its components, in the order the XDMF index shows them.
const std::vector<Dataset>& snapshot_datasets() {
  static const std::vector<Dataset> datasets = {
      {"x", "m", Type::float64, "particle positions"},
      {"y", "m", Type::float64, "particle positions"},
      {.name = "xyz", .unit = "m", .type = Type::float64, .description = "(x, y, 0)",
       .components = 3},
      {"ux", "m", Type::float64, "displacement since t = 0"},
      {"uy", "m", Type::float64, "displacement since t = 0"},
      {.name = "displacement", .unit = "m", .type = Type::float64, .description = "(ux, uy, 0)",
       .components = 3, .xdmf = true},
      {.name = "rotation", .unit = "rad", .type = Type::float64,
       .description = "rotation since t = 0", .xdmf = true},
      {"vx", "m/s", Type::float64, "particle velocity"},
      {"vy", "m/s", Type::float64, "particle velocity"},
      {.name = "velocity", .unit = "m/s", .type = Type::float64, .description = "(vx, vy, 0)",
       .components = 3, .xdmf = true},
      {"bond_intact", "", Type::uint8, "per specimen bond: 1 intact, 0 broken"},
  };
  return datasets;
}

const std::vector<Dataset>& fluid_datasets() {
  static const std::vector<Dataset> datasets = {
      {"pore_a", "", Type::int32, "the pore's first particle"},
      {"pore_b", "", Type::int32, "the pore's second particle"},
      {"pore_c", "", Type::int32, "the pore's third particle"},
      {.name = "triangles", .unit = "", .type = Type::int32,
       .description = "(pore_a, pore_b, pore_c), the XDMF cells", .components = 3},
      {"pore_x", "m", Type::float64, "pore centroid"},
      {"pore_y", "m", Type::float64, "pore centroid"},
      {.name = "pressure", .unit = "Pa", .type = Type::float64, .description = "pore pressure",
       .xdmf = true},
      {.name = "liquid_fraction", .unit = "1", .type = Type::float64,
       .description = "share of the pore volume holding liquid", .xdmf = true},
      // Written as zeros when the fluid model reports none (no cavitation model).
      {.name = "vapour_fraction", .unit = "1", .type = Type::float64,
       .description = "share of the pore volume holding vapour", .may_be_absent = true,
       .xdmf = true},
      {"velocity_x", "m/s", Type::float64, "pore fluid velocity"},
      {"velocity_y", "m/s", Type::float64, "pore fluid velocity"},
      {.name = "velocity", .unit = "m/s", .type = Type::float64,
       .description = "(velocity_x, velocity_y, 0)", .components = 3, .xdmf = true},
      {"volume", "m3", Type::float64, "void area x unit depth"},
      {"channel_pore_a", "", Type::int32, "the channel's first pore"},
      {"channel_pore_b", "", Type::int32, "the channel's second pore"},
      {"channel_aperture", "m", Type::float64, "channel aperture"},
      {"channel_type", "", Type::uint8, "1 S2S, 2 T2T, 3 opened (broken bond)"},
  };
  return datasets;
}

const std::vector<Dataset>& force_network_datasets() {
  static const std::vector<Dataset> datasets = {
      {"particle_a", "", Type::int32, "the interaction's first particle"},
      {"particle_b", "", Type::int32, "the interaction's second particle"},
      {"normal_force", "N", Type::float64, "compression positive"},
      {"shear_force", "N", Type::float64, "shear force"},
      {"bonded", "", Type::uint8, "1: an intact bond"},
  };
  return datasets;
}

const std::vector<Dataset>& summary_datasets() {
  static const std::vector<Dataset> datasets = {
      {"json", "", Type::text, "the summary as stored JSON (summary_to_json())"},
  };
  return datasets;
}

const std::vector<Dataset>& crack_datasets() {
  static const std::vector<Dataset> datasets = {
      {"macro_crack_bonds", "", Type::int32,
       "the macro-crack's bonds, indices into /specimen/bonds, ascending"},
  };
  return datasets;
}

const Dataset& find(const std::vector<Dataset>& table, std::string_view name) {
  for (const Dataset& d : table)
    if (name == d.name) return d;
  throw std::logic_error("result_layout: no dataset " + std::string(name));
}

namespace {

std::string time_value(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

// One HDF5-backed DataItem over `rows` rows of `d`, which sits at `path` in the file.
void data_item(std::ostream& out, const std::string& indent, std::size_t rows, const Dataset& d,
               const std::string& file, const std::string& path) {
  const char* number = nullptr;
  int precision = 0;
  switch (d.type) {
    case Type::float64: number = "Float", precision = 8; break;
    case Type::int64: number = "Int", precision = 8; break;
    case Type::int32: number = "Int", precision = 4; break;
    case Type::uint8: number = "UChar", precision = 1; break;
    case Type::text: throw std::logic_error("XDMF cannot refer to the text dataset " + path);
  }
  out << indent << "<DataItem Dimensions=\"" << rows;
  if (d.components > 1) out << ' ' << d.components;
  out << "\" NumberType=\"" << number << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
      << markup_escape(file) << ':' << markup_escape(path) << "</DataItem>\n";
}

// The `xdmf` datasets of `table` under `group`, as attributes centred on `center`.
void attributes(std::ostream& out, const std::vector<Dataset>& table, const std::string& group,
                const char* center, std::size_t rows, const std::string& file) {
  for (const Dataset& d : table) {
    if (!d.xdmf) continue;
    out << "        <Attribute Name=\"" << d.name << "\" AttributeType=\""
        << (d.components > 1 ? "Vector" : "Scalar") << "\" Center=\"" << center << "\">\n";
    data_item(out, "          ", rows, d, file, group + '/' + d.name);
    out << "        </Attribute>\n";
  }
}

}  // namespace

std::string xdmf_document(const std::string& h5_name, std::size_t particles,
                          const std::vector<XdmfStep>& written) {
  // The solver writes the peak snapshots after the fixed strain steps, and "final" may be
  // the instant of the last strain step: ParaView wants one grid per time, in order.
  std::vector<XdmfStep> steps = written;
  std::stable_sort(steps.begin(), steps.end(),
                   [](const XdmfStep& a, const XdmfStep& b) { return a.time < b.time; });
  steps.erase(std::unique(steps.begin(), steps.end(),
                          [](const XdmfStep& a, const XdmfStep& b) { return a.time == b.time; }),
              steps.end());
  std::ostringstream out;
  const std::string n = std::to_string(particles);
  out << "<?xml version=\"1.0\" ?>\n"
         "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
         "  <Domain>\n"
         "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfStep& s : steps) {
    const std::string g = "/snapshots/" + s.name;
    out << "      <Grid Name=\"" << markup_escape(s.name) << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << time_value(s.time) << "\"/>\n"
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\">\n";
    data_item(out, "          ", particles, find(specimen_datasets(), "vertex_index"), h5_name,
              "/specimen/vertex_index");
    out << "        </Topology>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
    data_item(out, "          ", particles, find(snapshot_datasets(), "xyz"), h5_name, g + "/xyz");
    out << "        </Geometry>\n";
    attributes(out, specimen_datasets(), "/specimen", "Node", particles, h5_name);
    attributes(out, snapshot_datasets(), g, "Node", particles, h5_name);
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n";

  bool wet = false;
  for (const XdmfStep& s : steps) wet = wet || s.pores > 0;
  if (wet) {
    out << "    <Grid Name=\"pores\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const XdmfStep& s : steps) {
      if (s.pores == 0) continue;
      const std::string g = "/snapshots/" + s.name;
      out << "      <Grid Name=\"" << markup_escape(s.name) << "_pores\" GridType=\"Uniform\">\n"
          << "        <Time Value=\"" << time_value(s.time) << "\"/>\n"
          << "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << s.pores
          << "\">\n";
      data_item(out, "          ", s.pores, find(fluid_datasets(), "triangles"), h5_name,
                g + "/fluid/triangles");
      out << "        </Topology>\n"
          << "        <Geometry GeometryType=\"XYZ\">\n";
      data_item(out, "          ", particles, find(snapshot_datasets(), "xyz"), h5_name, g + "/xyz");
      out << "        </Geometry>\n";
      attributes(out, fluid_datasets(), g + "/fluid", "Cell", s.pores, h5_name);
      out << "      </Grid>\n";
    }
    out << "    </Grid>\n";
  }
  out << "  </Domain>\n"
         "</Xdmf>\n";
  return out.str();
}

}  // namespace porodem::result_layout
