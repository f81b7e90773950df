#include "jobs/results/result_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <string_view>
#include <utility>
#include <variant>

#include "jobs/results/hdf5_support.hpp"
#include "jobs/results/result_layout.hpp"

namespace porodem {

namespace {

using hdf5::Handle;
using Reason = ResultFileError::Reason;

// Rounds to 7 significant digits so that JSON prints at most 7 digits: an integer divided
// (or multiplied) by an exact power of ten is the double nearest that decimal, which
// nlohmann's shortest round-trip printer writes back as exactly those digits.
double round7(double v) {
  static const double p10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (v == 0.0 || !std::isfinite(v)) return v;
  const int k = 6 - static_cast<int>(std::floor(std::log10(std::fabs(v))));
  if (k > 22 || k < -22) return static_cast<double>(static_cast<float>(v));
  return k >= 0 ? std::nearbyint(v * p10[k]) / p10[k] : std::nearbyint(v / p10[-k]) * p10[-k];
}

nlohmann::json compact(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  a.get_ref<nlohmann::json::array_t&>().reserve(v.size());
  for (double x : v) a.push_back(round7(x));
  return a;
}

nlohmann::json exact(const std::vector<double>& v) { return nlohmann::json(v); }

template <typename T>
nlohmann::json ints(const std::vector<T>& v) {
  nlohmann::json a = nlohmann::json::array();
  a.get_ref<nlohmann::json::array_t&>().reserve(v.size());
  for (T x : v) a.push_back(static_cast<std::int64_t>(x));
  return a;
}

using result_layout::Dataset;
using result_layout::Type;

// A curve column; one the file predates (Dataset::may_be_absent) reads as `rows` zeros.
template <typename T>
std::vector<T> curve_column(hid_t f, const Dataset& c, size_t rows) {
  const std::string ds = std::string("curve/") + c.name;
  if (c.may_be_absent && !hdf5::exists(f, ds)) return std::vector<T>(rows, T{0});
  return hdf5::read_array<T>(f, ds);
}

enum class Digits { full, float7 };

// `table`'s dataset `name` in `group` as a JSON array of the layout's type: integers stay
// integers, floats keep full precision or are rounded (compact). A dataset the file
// predates (Dataset::may_be_absent) reads as `rows` zeros.
nlohmann::json column_json(hid_t group, const std::vector<Dataset>& table, std::string_view name,
                           Digits digits, size_t rows = 0) {
  const Dataset& d = result_layout::find(table, name);
  const bool absent = d.may_be_absent && !hdf5::exists(group, d.name);
  if (d.type == Type::float64) {
    const auto v = absent ? std::vector<double>(rows, 0.0) : hdf5::read_array<double>(group, d.name);
    return digits == Digits::full ? exact(v) : compact(v);
  }
  return ints(absent ? std::vector<std::int64_t>(rows, 0)
                     : hdf5::read_array<std::int64_t>(group, d.name));
}

// The JSON keys of a group's answer and the datasets they come from, where they differ.
using Renames = std::initializer_list<std::pair<const char*, const char*>>;

void add_columns(nlohmann::json& out, hid_t group, const std::vector<Dataset>& table,
                 Renames keys, Digits digits) {
  for (const auto& [key, name] : keys) out[key] = column_json(group, table, name, digits);
}

// The same, each under the dataset's own name.
void add_columns(nlohmann::json& out, hid_t group, const std::vector<Dataset>& table,
                 std::initializer_list<const char*> names, Digits digits, size_t rows = 0) {
  for (const char* name : names) out[name] = column_json(group, table, name, digits, rows);
}

// Turns HDF5 failures inside the reader into ResultFileError(invalid).
template <typename F>
auto guarded(const std::string& path, F&& f) {
  try {
    hdf5::Lock lock;
    return f();
  } catch (const ResultFileError&) {
    throw;
  } catch (const hdf5::Error& e) {
    throw ResultFileError(Reason::invalid, "result file " + path + " is unreadable: " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw ResultFileError(Reason::invalid,
                          "result file " + path + " holds malformed JSON: " + e.what());
  }
}

}  // namespace

struct ResultFile::Impl {
  std::string path;
  Handle file;
  bool complete = false;
  ~Impl() {
    hdf5::Lock lock;
    file.reset();
  }
};

ResultFile::ResultFile(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

ResultFile ResultFile::open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ResultFileError(Reason::missing, "no result file at " + path);
  return guarded(path, [&] {
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw ResultFileError(Reason::invalid, path + " is not an HDF5 file");
    auto impl = std::make_shared<Impl>();
    impl->path = path;
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) throw hdf5::Error("opening " + path);
    impl->file = Handle(f, H5Fclose);
    if (!hdf5::has_attribute(f, "format") ||
        hdf5::read_attribute_string(f, "format") != result_layout::kFormat)
      throw ResultFileError(Reason::invalid, path + " is not a PoroDEM result file");
    if (hdf5::read_attribute_int(f, "format_version") > result_layout::kFormatVersion)
      throw ResultFileError(Reason::invalid, path + " was written by a newer PoroDEM (format " +
                                                 std::to_string(hdf5::read_attribute_int(
                                                     f, "format_version")) +
                                                 ")");
    impl->complete = hdf5::has_attribute(f, "complete") &&
                     hdf5::read_attribute_int(f, "complete") == 1;
    if (!impl->complete)
      throw ResultFileError(Reason::incomplete,
                            "result file " + path + " is incomplete (its run never finished)");
    return ResultFile(std::move(impl));
  });
}

bool ResultFile::complete() const { return impl_->complete; }

const std::string& ResultFile::path() const { return impl_->path; }

std::string ResultFile::kind() const {
  return guarded(impl_->path,
                 [&] { return hdf5::read_attribute_string(impl_->file.get(), "kind"); });
}

std::string ResultFile::code_version() const {
  return guarded(impl_->path,
                 [&] { return hdf5::read_attribute_string(impl_->file.get(), "code_version"); });
}

nlohmann::json ResultFile::summary() const {
  return guarded(impl_->path, [&] {
    return nlohmann::json::parse(hdf5::read_string_dataset(impl_->file.get(), "summary/json"));
  });
}

nlohmann::json ResultFile::parameters() const {
  return guarded(impl_->path, [&] {
    return nlohmann::json::parse(
        hdf5::read_string_dataset(impl_->file.get(), "inputs/parameters_json"));
  });
}

nlohmann::json ResultFile::curve() const {
  return guarded(impl_->path, [&] {
    const hid_t f = impl_->file.get();
    nlohmann::json j = {{"columns", nlohmann::json::array()},
                        {"units", nlohmann::json::array()},
                        {"data", nlohmann::json::object()}};
    // Every file has /curve/time; its length is the row count.
    const size_t count = hdf5::dataset_shape(f, "curve/time").first;
    for (const auto& c : result_layout::curve_columns()) {
      j["columns"].push_back(c.name);
      j["units"].push_back(c.unit);
      if (c.type == Type::int64)
        j["data"][c.name] = ints(curve_column<std::int64_t>(f, c, count));
      else
        j["data"][c.name] = exact(curve_column<double>(f, c, count));
    }
    j["count"] = count;
    return j;
  });
}

std::string ResultFile::curve_csv() const {
  return guarded(impl_->path, [&] {
    const hid_t f = impl_->file.get();
    const auto& columns = result_layout::curve_columns();
    const size_t count = hdf5::dataset_shape(f, "curve/time").first;
    std::vector<std::vector<double>> data;
    std::string out;
    for (size_t i = 0; i < columns.size(); ++i) {
      if (i > 0) out += ',';
      out += columns[i].name;
      data.push_back(curve_column<double>(f, columns[i], count));
    }
    out += '\n';
    const size_t rows = data.front().size();
    char buf[32];
    for (size_t r = 0; r < rows; ++r) {
      for (size_t i = 0; i < columns.size(); ++i) {
        if (i > 0) out += ',';
        std::snprintf(buf, sizeof buf, "%.17g", r < data[i].size() ? data[i][r] : 0.0);
        out += buf;
      }
      out += '\n';
    }
    return out;
  });
}

nlohmann::json ResultFile::breaks(double min_strain, double max_strain) const {
  return guarded(impl_->path, [&] {
    const hid_t f = impl_->file.get();
    const auto strain = hdf5::read_array<double>(f, "breaks/strain");
    const auto bond = hdf5::read_array<std::int32_t>(f, "breaks/bond");
    const size_t n = strain.size();
    std::vector<size_t> rows;  // the breaks kept, in the order they happened
    for (size_t i = 0; i < n; ++i)
      if (strain[i] >= min_strain && strain[i] <= max_strain) rows.push_back(i);
    nlohmann::json j = {{"count", rows.size()},
                        {"columns", nlohmann::json::array()},
                        {"units", nlohmann::json::array()},
                        {"data", nlohmann::json::object()}};
    // JSON has no infinity: an open bound is reported as null.
    j["min_strain"] = std::isfinite(min_strain) ? nlohmann::json(min_strain) : nullptr;
    j["max_strain"] = std::isfinite(max_strain) ? nlohmann::json(max_strain) : nullptr;
    for (const auto& c : result_layout::break_columns()) {
      const std::string ds = std::string("breaks/") + c.name;
      if (hdf5::dataset_shape(f, ds).first != n)
        throw ResultFileError(Reason::invalid, "result file " + impl_->path +
                                                   ": /breaks columns differ in length");
      j["columns"].push_back(c.name);
      nlohmann::json values = nlohmann::json::array();
      if (std::holds_alternative<BreakMode BondBreak::*>(c.field)) {
        // The mode's code as its word; the unit names the words.
        j["units"].push_back("tension|shear");
        const auto mode = hdf5::read_array<std::uint8_t>(f, ds);
        for (size_t i : rows)
          values.push_back(mode[i] == static_cast<std::uint8_t>(BreakMode::shear) ? "shear"
                                                                                    : "tension");
      } else if (c.type == Type::float64) {
        j["units"].push_back(c.unit);
        const auto v = hdf5::read_array<double>(f, ds);
        for (size_t i : rows) values.push_back(round7(v[i]));
      } else {
        j["units"].push_back(c.unit);
        const auto v = hdf5::read_array<std::int64_t>(f, ds);
        for (size_t i : rows) values.push_back(v[i]);
      }
      j["data"][c.name] = std::move(values);
    }
    // The macro-crack's bonds (written at the end of a run; absent in older files).
    if (hdf5::exists(f, "crack/macro_crack_bonds")) {
      auto crack = hdf5::read_array<std::int32_t>(f, "crack/macro_crack_bonds");
      std::sort(crack.begin(), crack.end());
      nlohmann::json in_crack = nlohmann::json::array();
      for (size_t i : rows) in_crack.push_back(std::binary_search(crack.begin(), crack.end(), bond[i]));
      j["columns"].push_back("macro_crack");
      j["units"].push_back("true|false");
      j["data"]["macro_crack"] = std::move(in_crack);
      j["macro_crack_bonds"] = crack.size();
    }
    return j;
  });
}

nlohmann::json ResultFile::snapshot_list() const {
  return guarded(impl_->path, [&] {
    const hid_t f = impl_->file.get();
    Handle group = hdf5::open_group(f, "snapshots");
    nlohmann::json list = nlohmann::json::array();
    for (const std::string& name : hdf5::list_group(group.get())) {
      Handle g = hdf5::open_group(group.get(), name);
      list.push_back({{"name", name},
                      {"label", hdf5::read_attribute_string(g.get(), "label")},
                      {"time", hdf5::read_attribute_double(g.get(), "time")},
                      {"strain", hdf5::read_attribute_double(g.get(), "strain")},
                      {"stress", hdf5::read_attribute_double(g.get(), "stress")},
                      {"particles", hdf5::dataset_shape(g.get(), "x").first},
                      {"fluid", hdf5::exists(g.get(), "fluid")}});
    }
    return list;
  });
}

nlohmann::json ResultFile::snapshot(const std::string& wanted) const {
  return guarded(impl_->path, [&] {
    const hid_t f = impl_->file.get();
    Handle group = hdf5::open_group(f, "snapshots");
    std::string name;
    // A name with '/' or a dot-path would reach outside /snapshots.
    const bool plain = !wanted.empty() && wanted.find('/') == std::string::npos &&
                       wanted != "." && wanted != "..";
    if (plain) {
      const auto names = hdf5::list_group(group.get());
      for (const std::string& n : names)
        if (n == wanted) name = n;
      if (name.empty()) {
        for (const std::string& n : names) {
          Handle g = hdf5::open_group(group.get(), n);
          if (hdf5::read_attribute_string(g.get(), "label") == wanted) {
            name = n;
            break;
          }
        }
      }
    }
    if (name.empty())
      throw ResultFileError(Reason::not_found, "no snapshot '" + wanted + "' in " + impl_->path);

    Handle g = hdf5::open_group(group.get(), name);
    const hid_t s = g.get();
    nlohmann::json j = {{"name", name},
                        {"label", hdf5::read_attribute_string(s, "label")},
                        {"time", hdf5::read_attribute_double(s, "time")},
                        {"strain", hdf5::read_attribute_double(s, "strain")},
                        {"stress", hdf5::read_attribute_double(s, "stress")}};
    const size_t particles = hdf5::dataset_shape(s, "x").first;
    nlohmann::json p = {{"count", particles}};
    add_columns(p, s, result_layout::snapshot_datasets(),
                {"x", "y", "ux", "uy", "rotation", "vx", "vy"}, Digits::float7);
    Handle spec = hdf5::open_group(f, "specimen");
    add_columns(p, spec.get(), result_layout::specimen_datasets(), {"radius", "role", "weak"},
                Digits::float7);
    j["particles"] = std::move(p);

    Handle bonds = hdf5::open_group(spec.get(), "bonds");
    nlohmann::json b = {{"count", hdf5::dataset_shape(bonds.get(), "a").first}};
    add_columns(b, bonds.get(), result_layout::specimen_bond_datasets(), {"a", "b"},
                Digits::float7);
    add_columns(b, s, result_layout::snapshot_datasets(), {{"intact", "bond_intact"}},
                Digits::float7);
    j["bonds"] = std::move(b);

    if (hdf5::exists(s, "fluid")) {
      Handle fg = hdf5::open_group(s, "fluid");
      const hid_t fl = fg.get();
      const auto& fluid = result_layout::fluid_datasets();
      const size_t count = hdf5::dataset_shape(fl, "pore_a").first;
      nlohmann::json pores = {{"count", count}};
      add_columns(pores, fl, fluid,
                  {{"a", "pore_a"}, {"b", "pore_b"}, {"c", "pore_c"}, {"x", "pore_x"},
                   {"y", "pore_y"}},
                  Digits::float7);
      add_columns(pores, fl, fluid,
                  {"pressure", "liquid_fraction", "vapour_fraction", "velocity_x", "velocity_y",
                   "volume"},
                  Digits::float7, count);
      nlohmann::json channels = {{"count", hdf5::dataset_shape(fl, "channel_pore_a").first}};
      add_columns(channels, fl, fluid,
                  {{"pore_a", "channel_pore_a"}, {"pore_b", "channel_pore_b"},
                   {"aperture", "channel_aperture"}, {"type", "channel_type"}},
                  Digits::float7);
      j["fluid"] = {{"pores", std::move(pores)}, {"channels", std::move(channels)}};
    }
    return j;
  });
}

nlohmann::json ResultFile::force_network() const {
  return guarded(impl_->path, [&] {
    const hid_t f = impl_->file.get();
    if (!hdf5::exists(f, "force_network"))
      throw ResultFileError(Reason::not_found, "no force network in " + impl_->path);
    Handle g = hdf5::open_group(f, "force_network");
    const hid_t n = g.get();
    nlohmann::json j = {{"time", hdf5::read_attribute_double(n, "time")},
                        {"strain", hdf5::read_attribute_double(n, "strain")},
                        {"count", hdf5::dataset_shape(n, "particle_a").first}};
    add_columns(j, n, result_layout::force_network_datasets(),
                {"particle_a", "particle_b", "normal_force", "shear_force", "bonded"},
                Digits::float7);
    return j;
  });
}

nlohmann::json ResultFile::specimen() const {
  return guarded(impl_->path, [&] {
    Handle g = hdf5::open_group(impl_->file.get(), "specimen");
    const hid_t s = g.get();
    nlohmann::json particles = {{"count", hdf5::dataset_shape(s, "x").first}};
    add_columns(particles, s, result_layout::specimen_datasets(),
                {"x", "y", "radius", "weak", "role"}, Digits::full);
    Handle b = hdf5::open_group(s, "bonds");
    nlohmann::json bonds = {{"count", hdf5::dataset_shape(b.get(), "a").first}};
    add_columns(bonds, b.get(), result_layout::specimen_bond_datasets(),
                {"a", "b", "u0", "tensile_limit", "shear_limit"}, Digits::full);
    return nlohmann::json{{"width", hdf5::read_attribute_double(s, "width")},
                          {"height", hdf5::read_attribute_double(s, "height")},
                          {"thickness", hdf5::read_attribute_double(s, "thickness")},
                          {"dt", hdf5::read_attribute_double(s, "dt")},
                          {"dt_fluid", hdf5::read_attribute_double(s, "dt_fluid")},
                          {"particles", std::move(particles)},
                          {"bonds", std::move(bonds)}};
  });
}

}  // namespace porodem
