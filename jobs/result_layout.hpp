// What the writer (hdf5_result_writer) and the reader (result_file) agree on about the
// result file: its format tag and version, the curve and break tables with their units,
// and the XDMF index written beside the HDF5 file. The full layout is in docs/RESULTS.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace porodem::result_layout {

inline constexpr const char* kFormat = "porodem-result";
// Bumped when a reader of the previous version would misread a file.
inline constexpr std::int64_t kFormatVersion = 1;

// Root attributes of the file itself; a parameter of the same name stays in the JSON only.
bool is_reserved_root_attribute(std::string_view name);

struct Column {
  const char* name;
  const char* unit;  // "1": dimensionless or a count
  // Added to format 1 later (the cavitation model's vapour columns): a file written before
  // has none, and the reader reads it as zeros, as a run without vapour would have written.
  bool may_be_absent = false;
};
// /curve, in CurvePoint's order.
const std::vector<Column>& curve_columns();
// /breaks, in BondBreak's order.
const std::vector<Column>& break_columns();

// One snapshot as the XDMF index sees it.
struct XdmfStep {
  std::string name;  // group under /snapshots
  double time;       // [s]
  std::size_t pores; // triangles in fluid/; 0 when dry
};

// The XDMF 3 document: a temporal collection "particles" (Polyvertex, point attributes
// radius, role, weak, displacement, rotation, velocity) and, when any snapshot holds pore
// fluid, a temporal collection "pores" (triangles over that snapshot's particle positions,
// cell attributes pressure, liquid_fraction, vapour_fraction, velocity). `h5_name` is the
// HDF5 file's name relative to the XDMF file (they sit in the same folder). Steps are put in
// time order and a step at the same time as an earlier one is left out (the same state,
// written twice).
std::string xdmf_document(const std::string& h5_name, std::size_t particles,
                          const std::vector<XdmfStep>& steps);

}  // namespace porodem::result_layout
