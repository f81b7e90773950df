// Hdf5ResultWriter: the file appears under its name only at finish(), an unfinished run
// leaves nothing, the layout is the documented one (checked through the HDF5 API, h5py
// and h5dump), and the XDMF index references datasets that exist with the declared shape
// and type.
#include "jobs/results/hdf5_result_writer.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "jobs/results/hdf5_support.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/results/result_layout.hpp"
#include "jobs/synthetic_run.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;
using testing::SyntheticRun;

TEST(Hdf5ResultWriter, FileAppearsUnderItsNameOnlyAtFinish) {
  const auto dir = testing::fresh_test_folder();
  const fs::path path = dir / "run.h5";
  const SyntheticRun r = testing::make_synthetic_run(200, 300);
  Hdf5ResultWriter w(path.string());
  EXPECT_EQ(w.part_path(), path.string() + ".part");
  EXPECT_EQ(w.xdmf_path(), (dir / "run.xdmf").string());
  EXPECT_TRUE(fs::exists(w.part_path()));
  r.play(w);
  EXPECT_TRUE(fs::exists(w.part_path()));
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(w.xdmf_path()));
  w.finish(r.summary);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_TRUE(fs::exists(w.xdmf_path()));
  EXPECT_FALSE(fs::exists(w.part_path()));
  EXPECT_FALSE(fs::exists(w.xdmf_path() + ".part"));
  EXPECT_TRUE(ResultFile::open(path.string()).complete());
  EXPECT_THROW(w.curve_point(r.curve[0]), std::logic_error);
  EXPECT_THROW(w.finish(r.summary), std::logic_error);
}

TEST(Hdf5ResultWriter, UnfinishedRunLeavesNoFile) {
  const auto dir = testing::fresh_test_folder();
  const fs::path path = dir / "run.h5";
  const SyntheticRun r = testing::make_synthetic_run(200, 300);
  {
    Hdf5ResultWriter w(path.string());
    r.play(w);
  }
  EXPECT_TRUE(fs::is_empty(dir));

  // A run that fails part-way (here: a snapshot of the wrong size) is no different.
  {
    Hdf5ResultWriter w(path.string());
    w.begin(r.header);
    Snapshot bad = r.snapshots[0];
    bad.vx.pop_back();
    EXPECT_THROW(w.snapshot(bad), std::invalid_argument);
    Snapshot bad_pore = r.snapshots[1];
    bad_pore.fluid.pore_c[0] = 200;
    EXPECT_THROW(w.snapshot(bad_pore), std::invalid_argument);
    // vapour_fraction may be empty (no cavitation model), but not of another length.
    Snapshot bad_vapour = r.snapshots[1];
    bad_vapour.fluid.vapour_fraction.pop_back();
    EXPECT_THROW(w.snapshot(bad_vapour), std::invalid_argument);
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Hdf5ResultWriter, RejectsMisuse) {
  const auto dir = testing::fresh_test_folder();
  const SyntheticRun r = testing::make_synthetic_run(8, 10);
  Hdf5ResultWriter w((dir / "run.h5").string());
  EXPECT_THROW(w.curve_point(r.curve[0]), std::logic_error);
  EXPECT_THROW(w.finish(r.summary), std::logic_error);
  RunHeader h = r.header;
  h.bond_u0.pop_back();
  EXPECT_THROW(w.begin(h), std::invalid_argument);
  w.begin(r.header);
  EXPECT_THROW(w.begin(r.header), std::logic_error);
  EXPECT_THROW(Hdf5ResultWriter((dir / "no" / "such" / "folder.h5").string()), std::runtime_error);
}

TEST(Hdf5ResultWriter, RerunReplacesTheOldResultOnlyAtFinish) {
  const auto dir = testing::fresh_test_folder();
  const std::string path = (dir / "run.h5").string();
  SyntheticRun r = testing::make_synthetic_run(50, 60);
  {
    Hdf5ResultWriter w(path);
    r.play(w);
    w.finish(r.summary);
  }
  r.header.code_version = "second";
  r.summary.steps = 99;
  Hdf5ResultWriter w(path);
  r.play(w);
  EXPECT_EQ(ResultFile::open(path).code_version(), "0.1.0+test");
  w.finish(r.summary);
  const ResultFile f = ResultFile::open(path);
  EXPECT_EQ(f.code_version(), "second");
  EXPECT_EQ(f.summary()["steps"].get<int>(), 99);
}

// One shared file for the layout checks.
class Hdf5ResultLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new SyntheticRun(testing::make_synthetic_run());
    const fs::path dir = testing::fresh_suite_folder("Hdf5ResultLayout");
    path_ = new fs::path(dir / "run.h5");
    Hdf5ResultWriter w(path_->string());
    run_->play(w);
    w.finish(run_->summary);
  }
  static void TearDownTestSuite() {
    fs::remove_all(path_->parent_path());
    delete run_;
    delete path_;
  }
  static SyntheticRun* run_;
  static fs::path* path_;
};

SyntheticRun* Hdf5ResultLayout::run_ = nullptr;
fs::path* Hdf5ResultLayout::path_ = nullptr;

TEST_F(Hdf5ResultLayout, GroupsDatasetsAndAttributes) {
  hdf5::Lock lock;
  hdf5::Handle f(H5Fopen(path_->c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.valid());
  const hid_t id = f.get();
  EXPECT_EQ(hdf5::read_attribute_int(id, "complete"), 1);
  EXPECT_EQ(hdf5::read_attribute_string(id, "kind"), "tension");
  EXPECT_EQ(hdf5::read_attribute_string(id, "code_version"), "0.1.0+test");
  EXPECT_EQ(hdf5::read_attribute_string(id, "format"), "porodem-result");
  // Every parameter is a root attribute of its JSON type.
  EXPECT_EQ(hdf5::read_attribute_int(id, "seed"), 7);
  EXPECT_EQ(hdf5::read_attribute_double(id, "width_mm"), 50.0);
  EXPECT_EQ(hdf5::read_attribute_double(id, "saturation"), 0.3);
  EXPECT_EQ(hdf5::read_attribute_string(id, "boundary"), "sealed");
  EXPECT_EQ(nlohmann::json::parse(hdf5::read_string_dataset(id, "inputs/parameters_json")),
            run_->header.parameters);

  const size_t n = run_->header.x.size();
  const size_t m = run_->header.bond_a.size();
  for (const char* d : {"x", "y", "radius", "weak", "role", "vertex_index"})
    EXPECT_EQ(hdf5::dataset_shape(id, std::string("specimen/") + d).first, n) << d;
  for (const char* d : {"a", "b", "u0", "tensile_limit", "shear_limit"})
    EXPECT_EQ(hdf5::dataset_shape(id, std::string("specimen/bonds/") + d).first, m) << d;
  EXPECT_EQ(hdf5::read_attribute_double(hdf5::open_group(id, "specimen").get(), "thickness"),
            run_->header.thickness);

  for (const char* d : {"time", "strain", "stress", "broken_tension", "broken_shear",
                        "kinetic_energy", "mean_pressure", "mean_fluid_speed", "max_fluid_speed",
                        "liquid_mass", "gas_mass", "mean_liquid_fraction", "vapour_mass",
                        "vapour_fraction"})
    EXPECT_EQ(hdf5::dataset_shape(id, std::string("curve/") + d).first, run_->curve.size()) << d;
  {
    const auto vapour_mass = hdf5::read_array<double>(id, "curve/vapour_mass");
    const auto vapour_fraction = hdf5::read_array<double>(id, "curve/vapour_fraction");
    for (size_t i = 0; i < run_->curve.size(); ++i) {
      ASSERT_EQ(vapour_mass[i], run_->curve[i].vapour_mass) << i;
      ASSERT_EQ(vapour_fraction[i], run_->curve[i].vapour_fraction) << i;
    }
    hdf5::Handle d(H5Dopen2(id, "curve/vapour_mass", H5P_DEFAULT), H5Dclose);
    EXPECT_EQ(hdf5::read_attribute_string(d.get(), "unit"), "kg");
  }
  for (const char* d : {"time", "strain", "bond", "particle_a", "particle_b", "x", "y", "mode"})
    EXPECT_EQ(hdf5::dataset_shape(id, std::string("breaks/") + d).first, run_->breaks.size()) << d;
  const auto mode = hdf5::read_array<std::uint8_t>(id, "breaks/mode");
  EXPECT_EQ(mode[0], 2);  // break 0 is a shear break
  EXPECT_EQ(mode[1], 1);
}

TEST_F(Hdf5ResultLayout, SnapshotsForceNetworkAndSummary) {
  hdf5::Lock lock;
  hdf5::Handle f(H5Fopen(path_->c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.valid());
  const hid_t id = f.get();
  const size_t n = run_->header.x.size();
  const size_t m = run_->header.bond_a.size();
  const Snapshot& s = run_->snapshots[1];
  hdf5::Handle g = hdf5::open_group(id, "snapshots/001_peak");
  EXPECT_EQ(hdf5::read_attribute_string(g.get(), "label"), "peak");
  EXPECT_EQ(hdf5::read_attribute_double(g.get(), "time"), s.time);
  EXPECT_EQ(hdf5::read_attribute_double(g.get(), "strain"), s.strain);
  EXPECT_EQ(hdf5::read_attribute_double(g.get(), "stress"), s.stress);
  for (const char* d : {"x", "y", "ux", "uy", "rotation", "vx", "vy"})
    EXPECT_EQ(hdf5::dataset_shape(g.get(), d), std::make_pair(hsize_t(n), hsize_t(1))) << d;
  EXPECT_EQ(hdf5::dataset_shape(g.get(), "bond_intact").first, m);
  for (const char* d : {"xyz", "displacement", "velocity"})
    EXPECT_EQ(hdf5::dataset_shape(g.get(), d), std::make_pair(hsize_t(n), hsize_t(3))) << d;
  const auto xyz = hdf5::read_array<double>(g.get(), "xyz");
  const auto disp = hdf5::read_array<double>(g.get(), "displacement");
  const auto vel = hdf5::read_array<double>(g.get(), "velocity");
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(xyz[3 * i], s.x[i]);
    ASSERT_EQ(xyz[3 * i + 1], s.y[i]);
    ASSERT_EQ(xyz[3 * i + 2], 0.0);
    ASSERT_EQ(disp[3 * i + 1], s.uy[i]);
    ASSERT_EQ(vel[3 * i], s.vx[i]);
  }
  const size_t pores = s.fluid.pore_a.size();
  EXPECT_EQ(hdf5::dataset_shape(g.get(), "fluid/triangles"),
            std::make_pair(hsize_t(pores), hsize_t(3)));
  EXPECT_EQ(hdf5::dataset_shape(g.get(), "fluid/velocity"),
            std::make_pair(hsize_t(pores), hsize_t(3)));
  const auto tri = hdf5::read_array<std::int32_t>(g.get(), "fluid/triangles");
  EXPECT_EQ(tri[3 * 5 + 2], s.fluid.pore_c[5]);
  for (const char* d : {"pore_a", "pore_b", "pore_c", "pore_x", "pore_y", "pressure",
                        "liquid_fraction", "vapour_fraction", "velocity_x", "velocity_y", "volume"})
    EXPECT_EQ(hdf5::dataset_shape(g.get(), std::string("fluid/") + d).first, pores) << d;
  EXPECT_EQ(hdf5::read_array<double>(g.get(), "fluid/vapour_fraction"), s.fluid.vapour_fraction);
  // A wet snapshot without vapour data (a fluid model without cavitation) gets zeros.
  {
    const Snapshot& later = run_->snapshots[2];
    ASSERT_TRUE(later.fluid.vapour_fraction.empty());
    const std::string ds = "snapshots/002_strain_0.0050pct/fluid/vapour_fraction";
    EXPECT_EQ(hdf5::read_array<double>(id, ds),
              std::vector<double>(later.fluid.pore_a.size(), 0.0));
  }
  for (const char* d : {"channel_pore_a", "channel_pore_b", "channel_aperture", "channel_type"})
    EXPECT_EQ(hdf5::dataset_shape(g.get(), std::string("fluid/") + d).first,
              s.fluid.channel_pore_a.size())
        << d;
  EXPECT_FALSE(hdf5::exists(id, "snapshots/000_initial/fluid"));

  // Large arrays are chunked and compressed.
  {
    hdf5::Handle d(H5Dopen2(g.get(), "xyz", H5P_DEFAULT), H5Dclose);
    hdf5::Handle dcpl(H5Dget_create_plist(d.get()), H5Pclose);
    EXPECT_EQ(H5Pget_layout(dcpl.get()), H5D_CHUNKED);
    EXPECT_GE(H5Pget_nfilters(dcpl.get()), 2);
  }

  hdf5::Handle net = hdf5::open_group(id, "force_network");
  EXPECT_EQ(hdf5::read_attribute_double(net.get(), "strain"), run_->network.strain);
  EXPECT_EQ(hdf5::dataset_shape(net.get(), "normal_force").first,
            run_->network.normal_force.size());

  hdf5::Handle sum = hdf5::open_group(id, "summary");
  const nlohmann::json expected = summary_to_json(run_->summary);
  EXPECT_EQ(hdf5::read_attribute_double(sum.get(), "tensile_strength_mpa"),
            expected["tensile_strength_mpa"].get<double>());
  EXPECT_EQ(hdf5::read_attribute_int(sum.get(), "steps"), 123456);
  EXPECT_EQ(hdf5::read_attribute_string(sum.get(), "stop_reason"), "softened");
  EXPECT_EQ(hdf5::read_attribute_string(sum.get(), "note"), "synthetic");
  EXPECT_EQ(hdf5::read_attribute_string(sum.get(), "series"), "[1,2,3]");
  EXPECT_EQ(hdf5::read_attribute_double(sum.get(), "water_mass_drift_rel"),
            run_->summary.water_mass_drift_rel);
  EXPECT_EQ(hdf5::read_attribute_double(sum.get(), "cavitated_fraction_max"),
            run_->summary.cavitated_fraction_max);
  EXPECT_EQ(hdf5::read_attribute_double(sum.get(), "vapour_mass_max_rel"),
            run_->summary.vapour_mass_max_rel);
  EXPECT_EQ(hdf5::read_attribute_double(sum.get(), "liquid_mass_drift_rel"),
            run_->summary.water_mass_drift_rel);
  for (const auto& [key, value] : expected.items())
    EXPECT_TRUE(hdf5::has_attribute(sum.get(), key)) << key;
  EXPECT_EQ(nlohmann::json::parse(hdf5::read_string_dataset(id, "summary/json")), expected);
}

// What a dataset is, as the layout declares it or as the file holds it, in one comparable
// line: "float64 [x3] unit=m meaning=...".
std::string declared(const result_layout::Dataset& d) {
  static const char* const types[] = {"float64", "int64", "int32", "uint8", "text"};
  std::string s = types[static_cast<int>(d.type)];
  if (d.components > 1) s += " x" + std::to_string(d.components);
  if (d.unit[0] != '\0') s += std::string(" unit=") + d.unit;
  if (d.meaning != nullptr) s += std::string(" meaning=") + d.meaning;
  return s;
}

std::string stored(hid_t dataset) {
  hdf5::Handle type(H5Dget_type(dataset), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const size_t size = H5Tget_size(type.get());
  std::string s = cls == H5T_STRING ? "text"
                  : cls == H5T_FLOAT && size == 8 ? "float64"
                  : cls != H5T_INTEGER            ? "unknown"
                  : H5Tget_sign(type.get()) == H5T_SGN_NONE ? "uint" + std::to_string(8 * size)
                                                           : "int" + std::to_string(8 * size);
  hdf5::Handle space(H5Dget_space(dataset), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.get()) == 2) {
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    s += " x" + std::to_string(dims[1]);
  }
  for (const char* attribute : {"unit", "meaning"})
    if (hdf5::has_attribute(dataset, attribute))
      s += std::string(" ") + attribute + "=" + hdf5::read_attribute_string(dataset, attribute);
  return s;
}

// Every dataset under `path`, by its full path.
void collect(hid_t loc, const std::string& path, std::map<std::string, std::string>& out) {
  for (const std::string& name : hdf5::list_group(loc)) {
    hdf5::Handle object(H5Oopen(loc, name.c_str(), H5P_DEFAULT), H5Oclose);
    ASSERT_TRUE(object.valid()) << path << name;
    if (H5Iget_type(object.get()) == H5I_GROUP)
      collect(object.get(), path + name + "/", out);
    else
      out[path + name] = stored(object.get());
  }
}

template <class Table>
void expect_table(std::map<std::string, std::string>& out, const std::string& group,
                  const Table& table) {
  for (const auto& d : table) out[group + d.name] = declared(d);
}

// The writer writes exactly the layout's datasets, of its types, shapes and attributes:
// one the layout does not list, or one it lists that the writer leaves out, fails here.
TEST_F(Hdf5ResultLayout, DatasetsAreExactlyTheLayouts) {
  std::map<std::string, std::string> expected;
  expect_table(expected, "/inputs/", result_layout::input_datasets());
  expect_table(expected, "/specimen/", result_layout::specimen_datasets());
  expect_table(expected, "/specimen/bonds/", result_layout::specimen_bond_datasets());
  expect_table(expected, "/curve/", result_layout::curve_columns());
  expect_table(expected, "/breaks/", result_layout::break_columns());
  expect_table(expected, "/force_network/", result_layout::force_network_datasets());
  expect_table(expected, "/summary/", result_layout::summary_datasets());
  expect_table(expected, "/crack/", result_layout::crack_datasets());
  const char* const snapshots[] = {"000_initial", "001_peak", "002_strain_0.0050pct"};
  ASSERT_EQ(run_->snapshots.size(), std::size(snapshots));
  for (size_t k = 0; k < std::size(snapshots); ++k) {
    const std::string group = std::string("/snapshots/") + snapshots[k] + "/";
    expect_table(expected, group, result_layout::snapshot_datasets());
    if (!run_->snapshots[k].fluid.pore_a.empty())
      expect_table(expected, group + "fluid/", result_layout::fluid_datasets());
  }

  std::map<std::string, std::string> written;
  {
    hdf5::Lock lock;
    hdf5::Handle f(H5Fopen(path_->c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(f.valid());
    collect(f.get(), "/", written);
  }
  for (const auto& [path, what] : written) {
    const auto it = expected.find(path);
    if (it == expected.end())
      ADD_FAILURE() << path << " (" << what << ") is written but not in the layout";
    else
      EXPECT_EQ(what, it->second) << path;
  }
  for (const auto& [path, what] : expected)
    EXPECT_TRUE(written.contains(path)) << path << " (" << what << ") is in the layout, not written";
}

// A small well-formedness check: every opening tag is closed in order.
void expect_balanced_xml(const std::string& xml) {
  std::vector<std::string> open;
  size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const size_t end = xml.find('>', i);
    ASSERT_NE(end, std::string::npos);
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    const auto quotes = std::count(tag.begin(), tag.end(), '"');
    ASSERT_EQ(quotes % 2, 0) << tag;
    if (tag[0] == '/') {
      ASSERT_FALSE(open.empty()) << tag;
      ASSERT_EQ(open.back(), tag.substr(1));
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  EXPECT_TRUE(open.empty());
}

TEST_F(Hdf5ResultLayout, XdmfIsWellFormedAndReferencesExistingDatasets) {
  const fs::path xdmf = path_->parent_path() / "run.xdmf";
  const std::string text = testing::file_contents(xdmf);
  expect_balanced_xml(text);

  const std::regex item(
      "<DataItem Dimensions=\"([0-9 ]+)\" NumberType=\"(\\w+)\" Precision=\"(\\d)\" "
      "Format=\"HDF\">([^<:]*):([^<]*)</DataItem>");
  size_t items = 0;
  hdf5::Lock lock;
  hdf5::Handle f(H5Fopen(path_->c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.valid());
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator();
       ++it) {
    const std::smatch& mt = *it;
    ++items;
    EXPECT_EQ(mt[4].str(), "run.h5");
    const std::string ds = mt[5].str();
    ASSERT_TRUE(hdf5::exists(f.get(), ds)) << ds;
    std::istringstream dims(mt[1].str());
    hsize_t rows = 0, cols = 1;
    dims >> rows;
    if (!(dims >> cols)) cols = 1;
    EXPECT_EQ(hdf5::dataset_shape(f.get(), ds), std::make_pair(rows, cols)) << ds;
    hdf5::Handle d(H5Dopen2(f.get(), ds.c_str(), H5P_DEFAULT), H5Dclose);
    hdf5::Handle type(H5Dget_type(d.get()), H5Tclose);
    const std::string number = mt[2].str();
    EXPECT_EQ(H5Tget_class(type.get()), number == "Float" ? H5T_FLOAT : H5T_INTEGER) << ds;
    EXPECT_EQ(H5Tget_size(type.get()), std::stoul(mt[3].str())) << ds;
    if (number == "UChar") {
      EXPECT_EQ(H5Tget_sign(type.get()), H5T_SGN_NONE) << ds;
    }
  }
  // The pattern matched every DataItem there is.
  size_t declared = 0;
  for (size_t p = 0; (p = text.find("<DataItem", p)) != std::string::npos; ++p) ++declared;
  EXPECT_EQ(items, declared);
  // Particles: 3 snapshots x (topology, geometry, 6 attributes); pores: 2 wet x
  // (topology, geometry, pressure, liquid_fraction, vapour_fraction, velocity).
  EXPECT_EQ(items, 3u * 8u + 2u * 6u);
  EXPECT_NE(text.find("<Attribute Name=\"vapour_fraction\" AttributeType=\"Scalar\" "
                      "Center=\"Cell\">"),
            std::string::npos);

  // Both temporal collections, times in order.
  EXPECT_NE(text.find("<Grid Name=\"particles\" GridType=\"Collection\" "
                      "CollectionType=\"Temporal\">"),
            std::string::npos);
  EXPECT_NE(text.find("<Grid Name=\"pores\" GridType=\"Collection\" CollectionType=\"Temporal\">"),
            std::string::npos);
  const std::regex time("<Time Value=\"([^\"]+)\"/>");
  std::vector<double> times;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), time); it != std::sregex_iterator();
       ++it)
    times.push_back(std::stod((*it)[1].str()));
  ASSERT_EQ(times.size(), 5u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(times[k], run_->snapshots[k].time);
  EXPECT_EQ(times[3], run_->snapshots[1].time);
  EXPECT_EQ(times[4], run_->snapshots[2].time);
  EXPECT_NE(text.find("TopologyType=\"Polyvertex\""), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"Triangle\""), std::string::npos);
}

// The first interpreter that has h5py, or "" (python3 on PATH may be a separate install).
std::string python_with_h5py() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(py) + " -c \"import h5py\" >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

TEST_F(Hdf5ResultLayout, ReadableWithH5py) {
  const std::string py = python_with_h5py();
  if (py.empty()) GTEST_SKIP() << "no python3 with h5py";
  const fs::path script = path_->parent_path() / "check_h5py.py";
  std::ofstream(script) << R"PY(
import json, os, sys
import xml.etree.ElementTree as ET
import h5py
path, xdmf = sys.argv[1], sys.argv[2]
with h5py.File(path, "r") as f:
    assert f.attrs["complete"] == 1
    assert f.attrs["kind"] == "tension", f.attrs["kind"]
    assert f.attrs["seed"] == 7
    assert f.attrs["boundary"] == "sealed"
    assert json.loads(f["inputs/parameters_json"].asstr()[()])["width_mm"] == 50.0
    assert f["curve/stress"].shape == (9000,)
    assert f["curve/stress"].attrs["unit"] == "Pa"
    assert f["breaks/mode"].shape == (4500,)
    s = f["snapshots/001_peak"]
    assert s.attrs["label"] == "peak"
    assert s["xyz"].shape == (5000, 3)
    assert (s["xyz"][:, 0] == s["x"][:]).all()
    assert (s["displacement"][:, 1] == s["uy"][:]).all()
    assert s["fluid/triangles"].shape == (398, 3)
    assert s["fluid/vapour_fraction"].shape == (398,)
    assert f["curve/vapour_mass"].attrs["unit"] == "kg"
    assert f["summary"].attrs["cavitated_fraction_max"] == 0.075
    assert abs(f["summary"].attrs["tensile_strength_mpa"] - 2.7) < 1e-12
    assert json.loads(f["summary/json"].asstr()[()])["stop_reason"] == "softened"
    assert f["force_network/normal_force"].shape == (4999,)
    items = 0
    for item in ET.parse(xdmf).getroot().iter("DataItem"):
        name, dataset = item.text.strip().split(":", 1)
        assert name == os.path.basename(path), name
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        assert f[dataset].shape == dims, (dataset, f[dataset].shape, dims)
        items += 1
    assert items == 36, items
print("ok")
)PY";
  const std::string cmd = py + " " + script.string() + " " + path_->string() + " " +
                          (path_->parent_path() / "run.xdmf").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST_F(Hdf5ResultLayout, ReadableWithH5dump) {
  if (std::system("h5dump --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "no h5dump";
  const fs::path out = path_->parent_path() / "h5dump.txt";
  const std::string file = path_->string();
  const std::string cmd = "h5dump -A " + file + " > " + out.string() + " 2>&1 && " +
                          "h5dump -d /curve/stress -d /snapshots/001_peak/fluid/pressure " +
                          file + " >> " + out.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::file_contents(out);
  const std::string dump = testing::file_contents(out);
  EXPECT_NE(dump.find("ATTRIBUTE \"complete\""), std::string::npos);
  EXPECT_NE(dump.find("DATASET \"/curve/stress\""), std::string::npos);
  EXPECT_NE(dump.find("\"softened\""), std::string::npos);
  EXPECT_EQ(dump.find("error"), std::string::npos);
}

TEST(Hdf5ResultWriter, ConcurrentWritersAndReaders) {
  const auto dir = testing::fresh_test_folder();
  const SyntheticRun r = testing::make_synthetic_run(300, 500);
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      const std::string path = (dir / ("run" + std::to_string(t) + ".h5")).string();
      for (int k = 0; k < 3; ++k) {
        Hdf5ResultWriter w(path);
        r.play(w);
        w.finish(r.summary);
        const ResultFile f = ResultFile::open(path);
        if (f.curve()["count"].get<size_t>() == r.curve.size() &&
            f.snapshot("peak")["particles"]["count"].get<size_t>() == 300)
          ++ok[static_cast<size_t>(t)];
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok, std::vector<int>(4, 3));
}

}  // namespace
}  // namespace porodem
