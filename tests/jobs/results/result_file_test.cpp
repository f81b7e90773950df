// ResultFile reads back every field Hdf5ResultWriter wrote, and refuses missing,
// incomplete and foreign files and unknown snapshots with the right reason.
#include "jobs/results/result_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "jobs/results/hdf5_result_writer.hpp"
#include "jobs/results/hdf5_support.hpp"
#include "jobs/synthetic_run.hpp"

namespace porodem {
namespace {

using testing::SyntheticRun;
using Reason = ResultFileError::Reason;

// Rounding to 7 significant digits keeps a relative error under 5e-7 (and exact zeros).
void expect_close7(double expected, double actual) {
  EXPECT_NEAR(actual, expected, 5.01e-7 * std::fabs(expected)) << "expected " << expected;
}

template <typename T>
void expect_ints(const std::vector<T>& expected, const nlohmann::json& actual) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i)
    ASSERT_EQ(actual[i].get<std::int64_t>(), static_cast<std::int64_t>(expected[i])) << i;
}

void expect_rounded(const std::vector<double>& expected, const nlohmann::json& actual) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) expect_close7(expected[i], actual[i].get<double>());
}

void expect_exact(const std::vector<double>& expected, const nlohmann::json& actual) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(actual[i].get<double>(), expected[i]) << i;
}

Reason reason_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ResultFileError& e) {
    EXPECT_FALSE(std::string(e.what()).empty());
    return e.reason();
  }
  ADD_FAILURE() << "no ResultFileError";
  return Reason::invalid;
}

class ResultFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new SyntheticRun(testing::make_synthetic_run());
    const auto dir = testing::fresh_suite_folder("ResultFileTest");
    path_ = new std::string((dir / "run.h5").string());
    Hdf5ResultWriter w(*path_);
    run_->play(w);
    w.finish(run_->summary);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(std::filesystem::path(*path_).parent_path());
    delete run_;
    delete path_;
  }
  static const SyntheticRun& run() { return *run_; }
  static ResultFile file() { return ResultFile::open(*path_); }

  static SyntheticRun* run_;
  static std::string* path_;
};

SyntheticRun* ResultFileTest::run_ = nullptr;
std::string* ResultFileTest::path_ = nullptr;

TEST_F(ResultFileTest, IdentityAndSummary) {
  const ResultFile f = file();
  EXPECT_TRUE(f.complete());
  EXPECT_EQ(f.kind(), "tension");
  EXPECT_EQ(f.code_version(), "0.1.0+test");
  EXPECT_EQ(f.summary(), summary_to_json(run().summary));
  EXPECT_EQ(f.summary()["series"], nlohmann::json({1, 2, 3}));
  // The fluid and cavitation figures, under the names of `porodem run --json`.
  const Summary& s = run().summary;
  EXPECT_EQ(f.summary()["liquid_mass_drift_rel"].get<double>(), s.water_mass_drift_rel);
  EXPECT_EQ(f.summary()["gas_mass_drift_rel"].get<double>(), s.gas_mass_drift_rel);
  EXPECT_EQ(f.summary()["water_mass_drift_rel"].get<double>(), s.water_mass_drift_rel);
  EXPECT_EQ(f.summary()["cavitated_fraction_max"].get<double>(), s.cavitated_fraction_max);
  EXPECT_EQ(f.summary()["vapour_mass_max_rel"].get<double>(), s.vapour_mass_max_rel);
  EXPECT_EQ(f.parameters(), run().header.parameters);
}

TEST_F(ResultFileTest, CurveHasEveryColumnAtFullPrecision) {
  const nlohmann::json c = file().curve();
  const auto& pts = run().curve;
  ASSERT_EQ(c["count"].get<size_t>(), pts.size());
  ASSERT_EQ(c["columns"].size(), 20u);
  ASSERT_EQ(c["units"].size(), 20u);
  EXPECT_EQ(c["units"][2], "Pa");
  EXPECT_EQ(c["columns"][12], "vapour_mass");
  EXPECT_EQ(c["units"][12], "kg");
  EXPECT_EQ(c["columns"][13], "vapour_fraction");
  EXPECT_EQ(c["units"][13], "1");
  const auto& d = c["data"];
  for (size_t i = 0; i < pts.size(); ++i) {
    const CurvePoint& p = pts[i];
    ASSERT_EQ(d["time"][i].get<double>(), p.time);
    ASSERT_EQ(d["strain"][i].get<double>(), p.strain);
    ASSERT_EQ(d["stress"][i].get<double>(), p.stress);
    ASSERT_EQ(d["broken_tension"][i].get<std::int64_t>(), p.broken_tension);
    ASSERT_EQ(d["broken_shear"][i].get<std::int64_t>(), p.broken_shear);
    ASSERT_EQ(d["kinetic_energy"][i].get<double>(), p.kinetic_energy);
    ASSERT_EQ(d["mean_pressure"][i].get<double>(), p.mean_pressure);
    ASSERT_EQ(d["mean_fluid_speed"][i].get<double>(), p.mean_fluid_speed);
    ASSERT_EQ(d["max_fluid_speed"][i].get<double>(), p.max_fluid_speed);
    ASSERT_EQ(d["liquid_mass"][i].get<double>(), p.liquid_mass);
    ASSERT_EQ(d["gas_mass"][i].get<double>(), p.gas_mass);
    ASSERT_EQ(d["mean_liquid_fraction"][i].get<double>(), p.mean_liquid_fraction);
    ASSERT_EQ(d["vapour_mass"][i].get<double>(), p.vapour_mass);
    ASSERT_EQ(d["vapour_fraction"][i].get<double>(), p.vapour_fraction);
    ASSERT_EQ(d["gauge_strain"][i].get<double>(), p.gauge_strain);
    ASSERT_EQ(d["stress_bottom"][i].get<double>(), p.stress_bottom);
    ASSERT_EQ(d["lateral_strain"][i].get<double>(), p.lateral_strain);
    ASSERT_EQ(d["lateral_strain_ends"][i].get<double>(), p.lateral_strain_ends);
    ASSERT_EQ(d["volumetric_strain"][i].get<double>(), p.volumetric_strain);
    ASSERT_EQ(d["max_pressure"][i].get<double>(), p.max_pressure);
  }
}

TEST_F(ResultFileTest, CurveCsvRoundTrips) {
  const std::string csv = file().curve_csv();
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "time,strain,stress,broken_tension,broken_shear,kinetic_energy,mean_pressure,"
            "mean_fluid_speed,max_fluid_speed,liquid_mass,gas_mass,mean_liquid_fraction,"
            "vapour_mass,vapour_fraction,gauge_strain,stress_bottom,lateral_strain,"
            "lateral_strain_ends,volumetric_strain,max_pressure");
  size_t rows = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 20u);
    const CurvePoint& p = run().curve[rows];
    ASSERT_EQ(v[0], p.time);
    ASSERT_EQ(v[2], p.stress);
    ASSERT_EQ(v[3], static_cast<double>(p.broken_tension));
    ASSERT_EQ(v[9], p.liquid_mass);
    ASSERT_EQ(v[12], p.vapour_mass);
    ASSERT_EQ(v[13], p.vapour_fraction);
    ++rows;
  }
  EXPECT_EQ(rows, run().curve.size());
}

TEST_F(ResultFileTest, BreaksAllAndFilteredByStrain) {
  const ResultFile f = file();
  const nlohmann::json all = f.breaks();
  const auto& br = run().breaks;
  ASSERT_EQ(all["count"].get<size_t>(), br.size());
  EXPECT_TRUE(all["min_strain"].is_null());
  const auto& d = all["data"];
  for (size_t i = 0; i < br.size(); ++i) {
    expect_close7(br[i].time, d["time"][i].get<double>());
    expect_close7(br[i].strain, d["strain"][i].get<double>());
    ASSERT_EQ(d["bond"][i].get<int>(), br[i].bond);
    ASSERT_EQ(d["particle_a"][i].get<int>(), br[i].particle_a);
    ASSERT_EQ(d["particle_b"][i].get<int>(), br[i].particle_b);
    expect_close7(br[i].x, d["x"][i].get<double>());
    expect_close7(br[i].y, d["y"][i].get<double>());
    ASSERT_EQ(d["mode"][i].get<std::string>(),
              br[i].mode == BreakMode::shear ? "shear" : "tension");
  }

  // Breaks sit at strain 2e-8 * i: [1e-6, 2e-6] holds i = 50..100.
  const nlohmann::json some = f.breaks(1e-6, 2e-6);
  ASSERT_EQ(some["count"].get<int>(), 51);
  EXPECT_EQ(some["data"]["bond"].front().get<int>(), 50);
  EXPECT_EQ(some["data"]["bond"].back().get<int>(), 100);
  EXPECT_EQ(some["min_strain"].get<double>(), 1e-6);
  EXPECT_EQ(f.breaks(1.0, 2.0)["count"].get<int>(), 0);
}

// The writer's complete file of `r` at `path`.
void write_result_file(const std::string& path, const SyntheticRun& r) {
  Hdf5ResultWriter w(path);
  r.play(w);
  w.finish(r.summary);
}

// Changes the result file at `path` behind the writer's back (to what an older version
// wrote, or a broken file): edit(the open file).
template <class Edit>
void edit_hdf5_file(const std::string& path, Edit edit) {
  hdf5::Lock lock;
  hdf5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.valid());
  edit(f.get());
}

// Files written before the break columns' units were settled have no unit attribute on
// bond, particle_a, particle_b and mode: the reader answers them the same, units included.
TEST(ResultFileErrors, BreaksReadAlikeWithoutUnitAttributes) {
  const auto dir = testing::fresh_test_folder();
  const std::string path = (dir / "older.h5").string();
  const SyntheticRun r = testing::make_synthetic_run(40, 30);
  write_result_file(path, r);
  const nlohmann::json now = ResultFile::open(path).breaks();
  EXPECT_EQ(now["units"], nlohmann::json({"s", "1", "1", "1", "1", "m", "m", "tension|shear",
                                          "true|false"}));
  ASSERT_NO_FATAL_FAILURE(edit_hdf5_file(path, [](hid_t f) {
    for (const char* d : {"breaks/bond", "breaks/particle_a", "breaks/particle_b", "breaks/mode"})
      ASSERT_GE(H5Adelete_by_name(f, d, "unit", H5P_DEFAULT), 0) << d;
  }));
  EXPECT_EQ(ResultFile::open(path).breaks(), now);
}

TEST_F(ResultFileTest, SnapshotListInOrder) {
  const nlohmann::json list = file().snapshot_list();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0]["name"], "000_initial");
  EXPECT_EQ(list[1]["name"], "001_peak");
  EXPECT_EQ(list[2]["name"], "002_strain_0.0050pct");
  for (size_t i = 0; i < 3; ++i) {
    const Snapshot& s = run().snapshots[i];
    EXPECT_EQ(list[i]["label"], s.label);
    EXPECT_EQ(list[i]["time"].get<double>(), s.time);
    EXPECT_EQ(list[i]["strain"].get<double>(), s.strain);
    EXPECT_EQ(list[i]["stress"].get<double>(), s.stress);
    EXPECT_EQ(list[i]["particles"].get<size_t>(), s.x.size());
    EXPECT_EQ(list[i]["fluid"].get<bool>(), !s.fluid.pore_a.empty());
  }
}

TEST_F(ResultFileTest, SnapshotParticlesBondsAndFluid) {
  const ResultFile f = file();
  for (size_t k = 0; k < run().snapshots.size(); ++k) {
    const Snapshot& s = run().snapshots[k];
    const nlohmann::json j = f.snapshot(f.snapshot_list()[k]["name"].get<std::string>());
    EXPECT_EQ(j["label"], s.label);
    EXPECT_EQ(j["strain"].get<double>(), s.strain);
    const auto& p = j["particles"];
    EXPECT_EQ(p["count"].get<size_t>(), s.x.size());
    for (const auto& [column, name] : {std::pair{&Snapshot::x, "x"}, {&Snapshot::y, "y"}, {&Snapshot::ux, "ux"},
                                        {&Snapshot::uy, "uy"}, {&Snapshot::rotation, "rotation"},
                                        {&Snapshot::vx, "vx"}, {&Snapshot::vy, "vy"}})
      expect_rounded(s.*column, p[name]);
    expect_rounded(run().header.radius, p["radius"]);
    expect_ints(run().header.role, p["role"]);
    expect_ints(run().header.weak, p["weak"]);
    expect_ints(run().header.bond_a, j["bonds"]["a"]);
    expect_ints(run().header.bond_b, j["bonds"]["b"]);
    expect_ints(s.bond_intact, j["bonds"]["intact"]);
    ASSERT_EQ(j.contains("fluid"), !s.fluid.pore_a.empty());
    if (!j.contains("fluid")) continue;
    const auto& pores = j["fluid"]["pores"];
    const FluidSnapshot& fl = s.fluid;
    EXPECT_EQ(pores["count"].get<size_t>(), fl.pore_a.size());
    expect_ints(fl.pore_a, pores["a"]);
    expect_ints(fl.pore_b, pores["b"]);
    expect_ints(fl.pore_c, pores["c"]);
    for (const auto& [column, name] :
         {std::pair{&FluidSnapshot::pore_x, "x"}, {&FluidSnapshot::pore_y, "y"}, {&FluidSnapshot::pressure, "pressure"},
          {&FluidSnapshot::liquid_fraction, "liquid_fraction"}, {&FluidSnapshot::velocity_x, "velocity_x"},
          {&FluidSnapshot::velocity_y, "velocity_y"}, {&FluidSnapshot::volume, "volume"}})
      expect_rounded(fl.*column, pores[name]);
    // A fluid model without cavitation leaves vapour_fraction empty: read back as zeros.
    expect_rounded(fl.vapour_fraction.empty() ? std::vector<double>(fl.pore_a.size(), 0.0)
                                              : fl.vapour_fraction,
                   pores["vapour_fraction"]);
    const auto& ch = j["fluid"]["channels"];
    EXPECT_EQ(ch["count"].get<size_t>(), fl.channel_pore_a.size());
    expect_ints(fl.channel_pore_a, ch["pore_a"]);
    expect_ints(fl.channel_pore_b, ch["pore_b"]);
    expect_rounded(fl.channel_aperture, ch["aperture"]);
    expect_ints(fl.channel_type, ch["type"]);
  }
}

TEST_F(ResultFileTest, SnapshotByLabelAndCompactNumbers) {
  const ResultFile f = file();
  const nlohmann::json peak = f.snapshot("peak");
  EXPECT_EQ(peak["name"], "001_peak");
  // x[0] = 1.234567891e-7 + displacement 0 is stored at full precision and sent as 7 digits.
  EXPECT_EQ(peak["particles"]["x"][0].dump(), "1.234568e-07");
  // Whole snapshot: numbers carry at most 7 significant digits. nlohmann's printer
  // (Grisu2) is shortest-round-trip for all but about 1 value in 2000, which it writes with
  // up to 17 digits; allow 0.5 %.
  const std::string text = f.snapshot("000_initial").dump();
  size_t numbers = 0, long_numbers = 0, digits = 0;
  bool in_number = false, in_exponent = false;
  for (char c : text) {
    const bool part = (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' ||
                      c == '-' || c == '+';
    if (part && !in_number) {
      in_number = true;
      digits = 0;
      in_exponent = false;
    }
    if (!part && in_number) {
      in_number = false;
      ++numbers;
      if (digits > 7) ++long_numbers;
    }
    if (c == 'e' || c == 'E') in_exponent = true;
    if (c >= '1' && c <= '9' && !in_exponent) ++digits;
    if (c == '0' && !in_exponent && digits > 0) ++digits;
  }
  EXPECT_GT(numbers, 60000u);
  EXPECT_LT(static_cast<double>(long_numbers), 0.005 * static_cast<double>(numbers));
}

TEST_F(ResultFileTest, ForceNetworkAndSpecimen) {
  const ResultFile f = file();
  const nlohmann::json n = f.force_network();
  const ForceNetwork& e = run().network;
  EXPECT_EQ(n["time"].get<double>(), e.time);
  EXPECT_EQ(n["strain"].get<double>(), e.strain);
  EXPECT_EQ(n["count"].get<size_t>(), e.particle_a.size());
  expect_ints(e.particle_a, n["particle_a"]);
  expect_ints(e.particle_b, n["particle_b"]);
  expect_rounded(e.normal_force, n["normal_force"]);
  expect_rounded(e.shear_force, n["shear_force"]);
  expect_ints(e.bonded, n["bonded"]);

  const nlohmann::json s = f.specimen();
  const RunHeader& h = run().header;
  EXPECT_EQ(s["width"].get<double>(), h.width);
  EXPECT_EQ(s["height"].get<double>(), h.height);
  EXPECT_EQ(s["thickness"].get<double>(), h.thickness);
  EXPECT_EQ(s["dt"].get<double>(), h.dt);
  EXPECT_EQ(s["dt_fluid"].get<double>(), h.dt_fluid);
  expect_exact(h.x, s["particles"]["x"]);
  expect_exact(h.y, s["particles"]["y"]);
  expect_exact(h.radius, s["particles"]["radius"]);
  expect_ints(h.weak, s["particles"]["weak"]);
  expect_ints(h.role, s["particles"]["role"]);
  expect_ints(h.bond_a, s["bonds"]["a"]);
  expect_ints(h.bond_b, s["bonds"]["b"]);
  expect_exact(h.bond_u0, s["bonds"]["u0"]);
  expect_exact(h.bond_tensile_limit, s["bonds"]["tensile_limit"]);
  expect_exact(h.bond_shear_limit, s["bonds"]["shear_limit"]);
}

TEST_F(ResultFileTest, UnknownSnapshotIsNotFound) {
  const ResultFile f = file();
  EXPECT_EQ(reason_of([&] { f.snapshot("999_nothing"); }), Reason::not_found);
  EXPECT_EQ(reason_of([&] { f.snapshot(""); }), Reason::not_found);
  // Names that would walk out of /snapshots.
  EXPECT_EQ(reason_of([&] { f.snapshot("../summary"); }), Reason::not_found);
  EXPECT_EQ(reason_of([&] { f.snapshot("000_initial/fluid"); }), Reason::not_found);
  EXPECT_EQ(reason_of([&] { f.snapshot(".."); }), Reason::not_found);
}

// A new HDF5 file at `path` whose root `write_root` fills (not through the writer).
template <class WriteRoot>
void write_hdf5_file(const std::filesystem::path& path, WriteRoot write_root) {
  hdf5::Lock lock;
  hdf5::Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.valid());
  write_root(f.get());
}

TEST(ResultFileErrors, MissingForeignAndIncompleteFiles) {
  const auto dir = testing::fresh_test_folder();
  EXPECT_EQ(reason_of([&] { ResultFile::open((dir / "absent.h5").string()); }), Reason::missing);
  EXPECT_EQ(reason_of([&] { ResultFile::open(dir.string()); }), Reason::missing);

  const auto text = dir / "text.h5";
  std::ofstream(text) << "not hdf5\n";
  EXPECT_EQ(reason_of([&] { ResultFile::open(text.string()); }), Reason::invalid);

  // HDF5, but no PoroDEM format tag.
  const auto foreign = dir / "foreign.h5";
  ASSERT_NO_FATAL_FAILURE(write_hdf5_file(foreign, [](hid_t) {}));
  EXPECT_EQ(reason_of([&] { ResultFile::open(foreign.string()); }), Reason::invalid);

  // What a killed run's .part holds, renamed by hand: the format tag and complete = 0.
  const auto killed = dir / "killed.h5";
  ASSERT_NO_FATAL_FAILURE(write_hdf5_file(killed, [](hid_t f) {
    hdf5::write_attribute(f, "format", std::string("porodem-result"));
    hdf5::write_attribute(f, "format_version", std::int64_t{1});
    hdf5::write_attribute(f, "complete", std::int64_t{0});
  }));
  EXPECT_EQ(reason_of([&] { ResultFile::open(killed.string()); }), Reason::incomplete);
}

TEST(ResultFileErrors, DryRunWithoutForceNetwork) {
  const auto dir = testing::fresh_test_folder();
  const std::string path = (dir / "dry.h5").string();
  SyntheticRun r = testing::make_synthetic_run(8, 10);
  {
    Hdf5ResultWriter w(path);
    w.begin(r.header);
    for (const auto& p : r.curve) w.curve_point(p);
    w.snapshot(r.snapshots[0]);
    w.finish(r.summary);
  }
  const ResultFile f = ResultFile::open(path);
  EXPECT_EQ(reason_of([&] { f.force_network(); }), Reason::not_found);
  EXPECT_EQ(f.breaks()["count"].get<int>(), 0);
  EXPECT_EQ(f.curve()["count"].get<int>(), 10);
  EXPECT_FALSE(f.snapshot("initial").contains("fluid"));
}

// A file written before the cavitation model has no vapour columns and no per-pore
// vapour_fraction: the reader answers zeros, as a run without vapour writes.
TEST(ResultFileErrors, FileWithoutVapourDataReadsZeros) {
  const auto dir = testing::fresh_test_folder();
  const std::string path = (dir / "older.h5").string();
  const SyntheticRun r = testing::make_synthetic_run(40, 30);
  write_result_file(path, r);
  ASSERT_NO_FATAL_FAILURE(edit_hdf5_file(path, [](hid_t f) {
    for (const char* d : {"curve/vapour_mass", "curve/vapour_fraction", "snapshots/001_peak/fluid/vapour_fraction"})
      ASSERT_GE(H5Ldelete(f, d, H5P_DEFAULT), 0) << d;
  }));
  {
    const ResultFile f = ResultFile::open(path);
    const nlohmann::json c = f.curve();
    ASSERT_EQ(c["count"].get<size_t>(), r.curve.size());
    EXPECT_EQ(c["columns"].size(), 20u);
    const nlohmann::json zeros(std::vector<double>(r.curve.size(), 0.0));
    EXPECT_EQ(c["data"]["vapour_mass"], zeros);
    EXPECT_EQ(c["data"]["vapour_fraction"], zeros);
    EXPECT_EQ(c["data"]["liquid_mass"][5].get<double>(), r.curve[5].liquid_mass);
    std::istringstream csv(f.curve_csv());
    std::string line, last;
    std::getline(csv, line);
    EXPECT_NE(line.find(",vapour_mass,vapour_fraction"), std::string::npos);
    size_t rows = 0;
    for (; std::getline(csv, line); ++rows) last = line;
    EXPECT_EQ(rows, r.curve.size());
    ASSERT_GT(last.size(), 4u);
    EXPECT_EQ(last.substr(last.size() - 4), ",0,0");
    const nlohmann::json peak = f.snapshot("peak");
    const auto& pores = peak["fluid"]["pores"];
    EXPECT_EQ(pores["vapour_fraction"],
              nlohmann::json(std::vector<double>(pores["count"].get<size_t>(), 0.0)));
  }
  // Any other missing column is still a broken file.
  ASSERT_NO_FATAL_FAILURE(
      edit_hdf5_file(path, [](hid_t f) { ASSERT_GE(H5Ldelete(f, "curve/gas_mass", H5P_DEFAULT), 0); }));
  EXPECT_EQ(reason_of([&] { ResultFile::open(path).curve(); }), Reason::invalid);
}

}  // namespace
}  // namespace porodem
