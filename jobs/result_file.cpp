#include <algorithm>
#include "result_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string_view>

#include "hdf5_support.hpp"
#include "result_layout.hpp"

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

// A curve column; one the file predates (Column::may_be_absent) reads as `rows` zeros.
template <typename T>
std::vector<T> curve_column(hid_t f, const result_layout::Column& c, size_t rows) {
  const std::string ds = std::string("curve/") + c.name;
  if (c.may_be_absent && !hdf5::exists(f, ds)) return std::vector<T>(rows, T{0});
  return hdf5::read_array<T>(f, ds);
}

// A per-pore array; one the file predates (vapour_fraction before the cavitation model)
// reads as zeros: no pore held vapour.
std::vector<double> pore_column(hid_t fluid, const char* name, size_t pores) {
  if (std::string_view(name) == "vapour_fraction" && !hdf5::exists(fluid, name))
    return std::vector<double>(pores, 0.0);
  return hdf5::read_array<double>(fluid, name);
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
      if (std::string_view(c.name).starts_with("broken_"))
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
    const auto time = hdf5::read_array<double>(f, "breaks/time");
    const auto strain = hdf5::read_array<double>(f, "breaks/strain");
    const auto bond = hdf5::read_array<std::int32_t>(f, "breaks/bond");
    const auto pa = hdf5::read_array<std::int32_t>(f, "breaks/particle_a");
    const auto pb = hdf5::read_array<std::int32_t>(f, "breaks/particle_b");
    const auto x = hdf5::read_array<double>(f, "breaks/x");
    const auto y = hdf5::read_array<double>(f, "breaks/y");
    const auto mode = hdf5::read_array<std::uint8_t>(f, "breaks/mode");
    const size_t n = time.size();
    if (strain.size() != n || bond.size() != n || pa.size() != n || pb.size() != n ||
        x.size() != n || y.size() != n || mode.size() != n)
      throw ResultFileError(Reason::invalid, "result file " + impl_->path +
                                                 ": /breaks columns differ in length");
    // The macro-crack's bonds (written at the end of a run; absent in older files).
    const bool have_crack = hdf5::exists(f, "crack/macro_crack_bonds");
    std::vector<std::int32_t> crack;
    if (have_crack) crack = hdf5::read_array<std::int32_t>(f, "crack/macro_crack_bonds");
    std::sort(crack.begin(), crack.end());
    std::vector<double> t_out, s_out, x_out, y_out;
    std::vector<std::int32_t> bond_out, a_out, b_out;
    nlohmann::json mode_out = nlohmann::json::array();
    nlohmann::json crack_out = nlohmann::json::array();
    for (size_t i = 0; i < n; ++i) {
      if (!(strain[i] >= min_strain && strain[i] <= max_strain)) continue;
      t_out.push_back(time[i]);
      s_out.push_back(strain[i]);
      bond_out.push_back(bond[i]);
      a_out.push_back(pa[i]);
      b_out.push_back(pb[i]);
      x_out.push_back(x[i]);
      y_out.push_back(y[i]);
      mode_out.push_back(mode[i] == static_cast<std::uint8_t>(2) ? "shear" : "tension");
      if (have_crack) crack_out.push_back(std::binary_search(crack.begin(), crack.end(), bond[i]));
    }
    nlohmann::json j = {{"count", t_out.size()},
                        {"columns", nlohmann::json::array()},
                        {"units", nlohmann::json::array()}};
    // JSON has no infinity: an open bound is reported as null.
    j["min_strain"] = std::isfinite(min_strain) ? nlohmann::json(min_strain) : nullptr;
    j["max_strain"] = std::isfinite(max_strain) ? nlohmann::json(max_strain) : nullptr;
    for (const auto& c : result_layout::break_columns()) {
      j["columns"].push_back(c.name);
      j["units"].push_back(std::string_view(c.name) == "mode" ? "tension|shear" : c.unit);
    }
    j["data"] = {{"time", compact(t_out)}, {"strain", compact(s_out)},
                 {"bond", ints(bond_out)},  {"particle_a", ints(a_out)},
                 {"particle_b", ints(b_out)}, {"x", compact(x_out)},
                 {"y", compact(y_out)},     {"mode", std::move(mode_out)}};
    if (have_crack) {
      j["columns"].push_back("macro_crack");
      j["units"].push_back("true|false");
      j["data"]["macro_crack"] = std::move(crack_out);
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
    const auto x = hdf5::read_array<double>(s, "x");
    nlohmann::json p = {{"count", x.size()}, {"x", compact(x)}};
    for (const char* c : {"y", "ux", "uy", "rotation", "vx", "vy"})
      p[c] = compact(hdf5::read_array<double>(s, c));
    p["radius"] = compact(hdf5::read_array<double>(f, "specimen/radius"));
    p["role"] = ints(hdf5::read_array<std::uint8_t>(f, "specimen/role"));
    p["weak"] = ints(hdf5::read_array<std::uint8_t>(f, "specimen/weak"));
    j["particles"] = std::move(p);

    const auto a = hdf5::read_array<std::int32_t>(f, "specimen/bonds/a");
    j["bonds"] = {{"count", a.size()},
                  {"a", ints(a)},
                  {"b", ints(hdf5::read_array<std::int32_t>(f, "specimen/bonds/b"))},
                  {"intact", ints(hdf5::read_array<std::uint8_t>(s, "bond_intact"))}};

    if (hdf5::exists(s, "fluid")) {
      Handle fg = hdf5::open_group(s, "fluid");
      const hid_t fl = fg.get();
      const auto pa = hdf5::read_array<std::int32_t>(fl, "pore_a");
      nlohmann::json pores = {{"count", pa.size()},
                              {"a", ints(pa)},
                              {"b", ints(hdf5::read_array<std::int32_t>(fl, "pore_b"))},
                              {"c", ints(hdf5::read_array<std::int32_t>(fl, "pore_c"))}};
      for (const char* c : {"pressure", "liquid_fraction", "vapour_fraction", "velocity_x",
                            "velocity_y", "volume"})
        pores[c] = compact(pore_column(fl, c, pa.size()));
      pores["x"] = compact(hdf5::read_array<double>(fl, "pore_x"));
      pores["y"] = compact(hdf5::read_array<double>(fl, "pore_y"));
      const auto ca = hdf5::read_array<std::int32_t>(fl, "channel_pore_a");
      nlohmann::json channels = {
          {"count", ca.size()},
          {"pore_a", ints(ca)},
          {"pore_b", ints(hdf5::read_array<std::int32_t>(fl, "channel_pore_b"))},
          {"aperture", compact(hdf5::read_array<double>(fl, "channel_aperture"))},
          {"type", ints(hdf5::read_array<std::uint8_t>(fl, "channel_type"))}};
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
    const auto a = hdf5::read_array<std::int32_t>(n, "particle_a");
    return nlohmann::json{
        {"time", hdf5::read_attribute_double(n, "time")},
        {"strain", hdf5::read_attribute_double(n, "strain")},
        {"count", a.size()},
        {"particle_a", ints(a)},
        {"particle_b", ints(hdf5::read_array<std::int32_t>(n, "particle_b"))},
        {"normal_force", compact(hdf5::read_array<double>(n, "normal_force"))},
        {"shear_force", compact(hdf5::read_array<double>(n, "shear_force"))},
        {"bonded", ints(hdf5::read_array<std::uint8_t>(n, "bonded"))}};
  });
}

nlohmann::json ResultFile::specimen() const {
  return guarded(impl_->path, [&] {
    Handle g = hdf5::open_group(impl_->file.get(), "specimen");
    const hid_t s = g.get();
    const auto x = hdf5::read_array<double>(s, "x");
    const auto a = hdf5::read_array<std::int32_t>(s, "bonds/a");
    return nlohmann::json{
        {"width", hdf5::read_attribute_double(s, "width")},
        {"height", hdf5::read_attribute_double(s, "height")},
        {"thickness", hdf5::read_attribute_double(s, "thickness")},
        {"dt", hdf5::read_attribute_double(s, "dt")},
        {"dt_fluid", hdf5::read_attribute_double(s, "dt_fluid")},
        {"particles",
         {{"count", x.size()},
          {"x", exact(x)},
          {"y", exact(hdf5::read_array<double>(s, "y"))},
          {"radius", exact(hdf5::read_array<double>(s, "radius"))},
          {"weak", ints(hdf5::read_array<std::uint8_t>(s, "weak"))},
          {"role", ints(hdf5::read_array<std::uint8_t>(s, "role"))}}},
        {"bonds",
         {{"count", a.size()},
          {"a", ints(a)},
          {"b", ints(hdf5::read_array<std::int32_t>(s, "bonds/b"))},
          {"u0", exact(hdf5::read_array<double>(s, "bonds/u0"))},
          {"tensile_limit", exact(hdf5::read_array<double>(s, "bonds/tensile_limit"))},
          {"shear_limit", exact(hdf5::read_array<double>(s, "bonds/shear_limit"))}}}};
  });
}

}  // namespace porodem
