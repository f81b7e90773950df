#include "result_layout.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "jobs/text_utilities.hpp"

namespace porodem::result_layout {

bool is_reserved_root_attribute(std::string_view name) {
  return name == "format" || name == "format_version" || name == "code_version" ||
         name == "kind" || name == "complete";
}

const std::vector<Column>& curve_columns() {
  static const std::vector<Column> columns = {
      {"time", "s"},           {"strain", "1"},           {"stress", "Pa"},
      {"broken_tension", "1"}, {"broken_shear", "1"},     {"kinetic_energy", "J"},
      {"mean_pressure", "Pa"}, {"mean_fluid_speed", "m/s"}, {"max_fluid_speed", "m/s"},
      {"liquid_mass", "kg"},   {"gas_mass", "kg"},        {"mean_liquid_fraction", "1"},
      {"vapour_mass", "kg", true}, {"vapour_fraction", "1", true},
      // Appended, so that the columns scripts read by position keep their place.
      {"gauge_strain", "1", true}, {"stress_bottom", "Pa", true},
      // Issue 22 (compression): lateral gauges, area strain, highest pore pressure.
      {"lateral_strain", "1", true}, {"lateral_strain_ends", "1", true},
      {"volumetric_strain", "1", true}, {"max_pressure", "Pa", true},
  };
  return columns;
}

const std::vector<Column>& break_columns() {
  static const std::vector<Column> columns = {
      {"time", "s"},       {"strain", "1"},     {"bond", "1"}, {"particle_a", "1"},
      {"particle_b", "1"}, {"x", "m"},          {"y", "m"},    {"mode", "1"},
  };
  return columns;
}

namespace {

std::string time_value(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

// One HDF5-backed DataItem. `type` is "Float", "Int" or "UChar".
void data_item(std::ostream& out, const std::string& indent, const std::string& dims,
               const char* type, int precision, const std::string& file,
               const std::string& dataset) {
  out << indent << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type
      << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << markup_escape(file) << ':'
      << markup_escape(dataset) << "</DataItem>\n";
}

void attribute(std::ostream& out, const char* name, const char* kind, const char* center,
               const std::string& dims, const char* type, int precision,
               const std::string& file, const std::string& dataset) {
  out << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << kind
      << "\" Center=\"" << center << "\">\n";
  data_item(out, "          ", dims, type, precision, file, dataset);
  out << "        </Attribute>\n";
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
  const std::string n3 = n + " 3";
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
    data_item(out, "          ", n, "Int", 4, h5_name, "/specimen/vertex_index");
    out << "        </Topology>\n"
        << "        <Geometry GeometryType=\"XYZ\">\n";
    data_item(out, "          ", n3, "Float", 8, h5_name, g + "/xyz");
    out << "        </Geometry>\n";
    attribute(out, "radius", "Scalar", "Node", n, "Float", 8, h5_name, "/specimen/radius");
    attribute(out, "role", "Scalar", "Node", n, "UChar", 1, h5_name, "/specimen/role");
    attribute(out, "weak", "Scalar", "Node", n, "UChar", 1, h5_name, "/specimen/weak");
    attribute(out, "displacement", "Vector", "Node", n3, "Float", 8, h5_name,
              g + "/displacement");
    attribute(out, "rotation", "Scalar", "Node", n, "Float", 8, h5_name, g + "/rotation");
    attribute(out, "velocity", "Vector", "Node", n3, "Float", 8, h5_name, g + "/velocity");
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
      const std::string m = std::to_string(s.pores);
      out << "      <Grid Name=\"" << markup_escape(s.name) << "_pores\" GridType=\"Uniform\">\n"
          << "        <Time Value=\"" << time_value(s.time) << "\"/>\n"
          << "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << m << "\">\n";
      data_item(out, "          ", m + " 3", "Int", 4, h5_name, g + "/fluid/triangles");
      out << "        </Topology>\n"
          << "        <Geometry GeometryType=\"XYZ\">\n";
      data_item(out, "          ", n3, "Float", 8, h5_name, g + "/xyz");
      out << "        </Geometry>\n";
      attribute(out, "pressure", "Scalar", "Cell", m, "Float", 8, h5_name,
                g + "/fluid/pressure");
      attribute(out, "liquid_fraction", "Scalar", "Cell", m, "Float", 8, h5_name,
                g + "/fluid/liquid_fraction");
      attribute(out, "vapour_fraction", "Scalar", "Cell", m, "Float", 8, h5_name,
                g + "/fluid/vapour_fraction");
      attribute(out, "velocity", "Vector", "Cell", m + " 3", "Float", 8, h5_name,
                g + "/fluid/velocity");
      out << "      </Grid>\n";
    }
    out << "    </Grid>\n";
  }
  out << "  </Domain>\n"
         "</Xdmf>\n";
  return out.str();
}

}  // namespace porodem::result_layout
