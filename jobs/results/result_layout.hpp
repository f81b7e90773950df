// The one home of the result file's datasets: for each its name, unit, stored type, shape
// and meaning, which the writer (hdf5_result_writer) creates and labels from, the reader
// (result_file) reads by, the XDMF index refers to, and the API's curve schema lists; plus
// the format tag and version. The prose of the layout is docs/RESULTS.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "solver/result_sink.hpp"

namespace porodem::result_layout {

inline constexpr const char* kFormat = "porodem-result";
// Bumped when a reader of the previous version would misread a file.
inline constexpr std::int64_t kFormatVersion = 1;

// Root attributes of the file itself; a parameter of the same name stays in the JSON only.
bool is_reserved_root_attribute(std::string_view name);

// How a dataset's elements are stored; `text` is a scalar UTF-8 string (a JSON document).
enum class Type { float64, int64, int32, uint8, text };

struct Dataset {
  const char* name;
  // The `unit` attribute. "1": dimensionless, a count or an index. "": no attribute, for a
  // dataset that holds no quantity (indices, flags and codes outside /curve and /breaks,
  // as files have always been written; see the tables in result_layout.cpp).
  const char* unit;
  Type type;
  const char* description;
  // 3: rows of (x, y, 0), the 2-D vector as XDMF wants it.
  std::size_t components = 1;
  // Added to format 1 later: a file written before has none, and the reader answers zeros,
  // as a run without it would have written.
  bool may_be_absent = false;
  // Shown by the XDMF index as an attribute of its grid (point data of the particles, cell
  // data of the pores).
  bool xdmf = false;
  // The `meaning` attribute: what the dataset's codes stand for.
  const char* meaning = nullptr;
};

// The stored element type of a record's field: a BreakMode is stored as its code.
template <class T>
struct Stored {
  using type = T;
};
template <class T>
  requires std::is_enum_v<T>
struct Stored<T> {
  using type = std::underlying_type_t<T>;
};
template <class T>
using stored_t = typename Stored<T>::type;

template <class T>
constexpr Type type_of() {
  using S = stored_t<T>;
  if constexpr (std::is_same_v<S, double>) return Type::float64;
  else if constexpr (std::is_same_v<S, std::int64_t>) return Type::int64;
  else if constexpr (std::is_same_v<S, std::int32_t>) return Type::int32;
  else if constexpr (std::is_same_v<S, std::uint8_t>) return Type::uint8;
  else static_assert(sizeof(T) == 0, "no stored type for this field");
}

// A column of a streamed table (/curve, /breaks): one element per record, taken from the
// record's field, so that the column, its type and the field it is filled from are
// declared once. Made by column() below, which derives `type` from the field.
template <class Record>
struct Column : Dataset {
  std::variant<double Record::*, std::int64_t Record::*, std::int32_t Record::*,
               BreakMode Record::*>
      field;
};

template <class Record, class T>
Column<Record> column(const char* name, const char* unit, T Record::*field,
                      const char* description, bool may_be_absent = false,
                      const char* meaning = nullptr) {
  return {{name, unit, type_of<T>(), description, 1, may_be_absent, false, meaning}, field};
}

// /curve, one row per CurvePoint, in the order of the CSV and of the API's columns.
const std::vector<Column<CurvePoint>>& curve_columns();
// /breaks, one row per BondBreak, in BondBreak's order.
const std::vector<Column<BondBreak>>& break_columns();

// The datasets written whole, group by group.
const std::vector<Dataset>& input_datasets();          // /inputs
const std::vector<Dataset>& specimen_datasets();       // /specimen
const std::vector<Dataset>& specimen_bond_datasets();  // /specimen/bonds
const std::vector<Dataset>& snapshot_datasets();       // /snapshots/<s>
const std::vector<Dataset>& fluid_datasets();          // /snapshots/<s>/fluid, wet runs
const std::vector<Dataset>& force_network_datasets();  // /force_network
const std::vector<Dataset>& summary_datasets();        // /summary
const std::vector<Dataset>& crack_datasets();          // /crack

// `name` in `table`; throws std::logic_error when the table has none, so that neither the
// writer nor the reader can use a dataset the layout does not list.
const Dataset& find(const std::vector<Dataset>& table, std::string_view name);

// One snapshot as the XDMF index sees it.
struct XdmfStep {
  std::string name;  // group under /snapshots
  double time;       // [s]
  std::size_t pores; // triangles in fluid/; 0 when dry
};

// The XDMF 3 document: a temporal collection "particles" (Polyvertex over
// /specimen/vertex_index, geometry xyz, as point attributes the specimen and snapshot
// datasets marked `xdmf`) and, when any snapshot holds pore fluid, a temporal collection
// "pores" (fluid/triangles over that snapshot's xyz, as cell attributes the fluid datasets
// marked `xdmf`). `h5_name` is the HDF5 file's name relative to the XDMF file (they sit in
// the same folder). Steps are put in time order and a step at the same time as an earlier
// one is left out (the same state, written twice).
std::string xdmf_document(const std::string& h5_name, std::size_t particles,
                          const std::vector<XdmfStep>& steps);

}  // namespace porodem::result_layout
