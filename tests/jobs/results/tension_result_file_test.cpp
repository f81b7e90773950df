// The real solver through the real writer: a tiny dry tension test writes a complete file
// that ResultFile reads back consistently, and a cancelled run leaves no file.
#include <gtest/gtest.h>

#include <atomic>

#include "jobs/results/hdf5_result_writer.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/synthetic_run.hpp"
#include "solver/simulation.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

Parameters tiny_specimen() {
  Parameters p = test::square_specimen(8, 1);
  p.max_strain_percent = 0.03;
  p.snapshot_interval_strain_percent = 0.01;
  return p;
}

TEST(TensionResultFile, TinyDryRunRoundTrips) {
  const auto dir = testing::fresh_test_folder();
  const std::string path = (dir / "tension.h5").string();
  const Parameters p = tiny_specimen();
  Summary s;
  {
    Hdf5ResultWriter w(path);
    s = run_tension_test(p, nullptr, w, RunControl{});
  }
  const ResultFile f = ResultFile::open(path);
  EXPECT_EQ(f.kind(), "tension");
  EXPECT_EQ(f.code_version(), code_version());
  EXPECT_EQ(f.summary(), summary_to_json(s));
  // A dry run: no water, no vapour.
  EXPECT_EQ(f.summary()["cavitated_fraction_max"].get<double>(), 0.0);
  EXPECT_EQ(f.summary()["vapour_mass_max_rel"].get<double>(), 0.0);
  EXPECT_EQ(f.parameters(), to_json(p));

  const nlohmann::json spec = f.specimen();
  EXPECT_EQ(spec["particles"]["count"].get<std::int64_t>(), s.particles);
  EXPECT_EQ(spec["bonds"]["count"].get<std::int64_t>(), s.bonds);
  const nlohmann::json curve = f.curve();
  EXPECT_GT(curve["count"].get<int>(), 10);

  const nlohmann::json list = f.snapshot_list();
  std::vector<std::string> labels;
  for (const auto& e : list) labels.push_back(e["label"].get<std::string>());
  for (const char* wanted : {"initial", "peak", "final"})
    EXPECT_NE(std::find(labels.begin(), labels.end(), wanted), labels.end()) << wanted;
  const nlohmann::json peak = f.snapshot("peak");
  EXPECT_EQ(peak["particles"]["count"].get<std::int64_t>(), s.particles);
  EXPECT_EQ(peak["bonds"]["intact"].size(), static_cast<size_t>(s.bonds));
  EXPECT_NEAR(peak["stress"].get<double>(), s.tensile_strength,
              0.011 * std::fabs(s.tensile_strength));
  EXPECT_GT(f.force_network()["count"].get<int>(), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "tension.xdmf"));
}

TEST(TensionResultFile, CancelledRunLeavesNoFile) {
  const auto dir = testing::fresh_test_folder();
  std::atomic<bool> cancel{false};
  RunControl control;
  control.cancel = &cancel;
  control.report_interval_s = 0.0;
  control.report = [&](const Progress& pr) {
    if (pr.steps > 0) cancel = true;
  };
  {
    Hdf5ResultWriter w((dir / "tension.h5").string());
    EXPECT_THROW(run_tension_test(tiny_specimen(), nullptr, w, control), RunCancelled);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace porodem
