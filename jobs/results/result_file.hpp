// Reading a result file written by Hdf5ResultWriter, for the REST API and the CLI. Every
// answer is JSON in SI units with the file's own names (layout: docs/RESULTS.md). Arrays
// are column arrays ({"x": [...], "y": [...]}), not rows of objects: a browser plots them
// directly and they are a fraction of the size. Snapshot, force-network and break floats
// are rounded to 7 significant digits (float precision) to keep the responses small; the
// curve, the summary and the parameters keep full double precision.
//
// Thread-safe (hdf5::Lock); a ResultFile is cheap to copy and shares the open file.
#pragma once

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace porodem {

class ResultFileError : public std::runtime_error {
 public:
  enum class Reason {
    missing,     // no file at the path
    incomplete,  // a PoroDEM result whose run never reached finish()
    not_found,   // no such snapshot, or no force network in this run
    invalid,     // not HDF5, not a PoroDEM result, newer format, or unreadable
  };
  ResultFileError(Reason reason, const std::string& message)
      : std::runtime_error(message), reason_(reason) {}
  Reason reason() const { return reason_; }

 private:
  Reason reason_;
};

class ResultFile {
 public:
  // Opens a complete result file read-only. Throws ResultFileError: `missing` when nothing
  // is at `path`, `incomplete` when its root attribute complete is not 1, `invalid` when it
  // is not a PoroDEM result HDF5 file or cannot be read.
  static ResultFile open(const std::string& path);

  bool complete() const;
  std::string kind() const;
  std::string code_version() const;
  const std::string& path() const;

  // summary_to_json() of the run, as stored.
  nlohmann::json summary() const;
  // The run's parameters (to_json(Parameters)), as stored.
  nlohmann::json parameters() const;
  // {"columns": [names], "units": [units], "count": n, "data": {name: [n values]}}, the
  // columns of result_layout::curve_columns(); a file written before the vapour columns
  // (vapour_mass, vapour_fraction) existed answers them as zeros.
  nlohmann::json curve() const;
  // The curve as CSV: a header line of the column names, then one line per row, full
  // precision ("%.17g"); SI units as in curve()["units"].
  std::string curve_csv() const;
  // Bond breaks with min_strain <= strain <= max_strain (strain as a fraction, as in the
  // file), in the order they happened:
  // {"count", "min_strain", "max_strain", "columns", "units", "data": {time, strain, bond,
  //  particle_a, particle_b, x, y, mode}} with mode "tension" or "shear".
  nlohmann::json breaks(double min_strain = -std::numeric_limits<double>::infinity(),
                        double max_strain = std::numeric_limits<double>::infinity()) const;
  // [{"name", "label", "time", "strain", "stress", "particles", "fluid": bool}] in order.
  nlohmann::json snapshot_list() const;
  // One snapshot by its name ("003_peak") or, failing that, its label ("peak"):
  // {"name", "label", "time", "strain", "stress",
  //  "particles": {"count", "x", "y", "ux", "uy", "rotation", "vx", "vy", "radius", "role",
  //                "weak"},
  //  "bonds": {"count", "a", "b", "intact"},
  //  "fluid": {"pores": {"count", "a", "b", "c", "x", "y", "pressure", "liquid_fraction",
  //                      "vapour_fraction", "velocity_x", "velocity_y", "volume"},
  //            "channels": {"count", "pore_a", "pore_b", "aperture", "type"}}  (wet runs only)}
  // vapour_fraction is zeros in a file written before the cavitation model.
  // Throws ResultFileError(not_found) for an unknown snapshot.
  nlohmann::json snapshot(const std::string& name) const;
  // {"time", "strain", "count", "particle_a", "particle_b", "normal_force", "shear_force",
  //  "bonded"}. Throws ResultFileError(not_found) when the run recorded none.
  nlohmann::json force_network() const;
  // {"width", "height", "thickness", "dt", "dt_fluid",
  //  "particles": {"count", "x", "y", "radius", "weak", "role"},
  //  "bonds": {"count", "a", "b", "u0", "tensile_limit", "shear_limit"}}, full precision.
  nlohmann::json specimen() const;

 private:
  struct Impl;
  explicit ResultFile(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace porodem
