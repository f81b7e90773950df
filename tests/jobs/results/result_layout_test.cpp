// The XDMF index: one grid per instant, in time order, pore grids only for wet snapshots,
// and names that cannot break the XML.
#include "jobs/results/result_layout.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace porodem {
namespace {

std::vector<std::string> grid_names(const std::string& xml) {
  const std::regex grid("<Grid Name=\"([^\"]+)\" GridType=\"Uniform\">");
  std::vector<std::string> names;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), grid); it != std::sregex_iterator();
       ++it)
    names.push_back((*it)[1].str());
  return names;
}

TEST(XdmfDocument, StepsInTimeOrderWithoutRepeatedInstants) {
  // As the tension test writes them: strain steps, then pre-peak and peak, then final at
  // the instant of the last strain step.
  const std::vector<result_layout::XdmfStep> steps = {
      {"000_initial", 0.0, 0},        {"001_strain_0.0050pct", 2.0, 0},
      {"002_strain_0.0100pct", 4.0, 0}, {"003_pre_peak", 1.0, 0},
      {"004_peak", 1.5, 0},           {"005_final", 4.0, 0}};
  const std::string xml = result_layout::xdmf_document("r.h5", 10, steps);
  EXPECT_EQ(grid_names(xml),
            (std::vector<std::string>{"000_initial", "003_pre_peak", "004_peak",
                                      "001_strain_0.0050pct", "002_strain_0.0100pct"}));
  EXPECT_EQ(xml.find("\"pores\""), std::string::npos);
  EXPECT_NE(xml.find("r.h5:/snapshots/004_peak/xyz"), std::string::npos);
  EXPECT_NE(xml.find("Dimensions=\"10 3\""), std::string::npos);
}

TEST(XdmfDocument, PoreGridsOnlyForWetSnapshots) {
  const std::vector<result_layout::XdmfStep> steps = {{"000_initial", 0.0, 0},
                                                       {"001_peak", 1.0, 7}};
  const std::string xml = result_layout::xdmf_document("a&b.h5", 4, steps);
  EXPECT_EQ(grid_names(xml),
            (std::vector<std::string>{"000_initial", "001_peak", "001_peak_pores"}));
  EXPECT_NE(xml.find("a&amp;b.h5:/snapshots/001_peak/fluid/triangles"), std::string::npos);
  EXPECT_NE(xml.find("<Topology TopologyType=\"Triangle\" NumberOfElements=\"7\">"),
            std::string::npos);
  EXPECT_EQ(xml.find("a&b"), std::string::npos);
  for (const char* a : {"pressure", "liquid_fraction", "vapour_fraction"})
    EXPECT_NE(xml.find(std::string("a&amp;b.h5:/snapshots/001_peak/fluid/") + a), std::string::npos)
        << a;
}

TEST(ResultLayout, ReservedRootAttributesAndColumns) {
  EXPECT_TRUE(result_layout::is_reserved_root_attribute("complete"));
  EXPECT_TRUE(result_layout::is_reserved_root_attribute("kind"));
  EXPECT_FALSE(result_layout::is_reserved_root_attribute("seed"));
  EXPECT_EQ(result_layout::curve_columns().size(), 20u);
  // The vapour columns came after format 1 was fixed, the gauge strain and the bottom stress
  // after them (issue 19, appended), the lateral gauges, the area strain and the highest pore
  // pressure after those (issue 22, appended); older files lack them.
  for (const auto& c : result_layout::curve_columns()) {
    const std::string name = c.name;
    EXPECT_EQ(c.may_be_absent, name == "vapour_mass" || name == "vapour_fraction" ||
                                   name == "gauge_strain" || name == "stress_bottom" ||
                                   name == "lateral_strain" || name == "lateral_strain_ends" ||
                                   name == "volumetric_strain" || name == "max_pressure")
        << name;
  }
  EXPECT_STREQ(result_layout::curve_columns()[14].name, "gauge_strain");
  EXPECT_STREQ(result_layout::curve_columns()[15].name, "stress_bottom");
  EXPECT_STREQ(result_layout::curve_columns()[16].name, "lateral_strain");
  EXPECT_STREQ(result_layout::curve_columns()[19].name, "max_pressure");
  EXPECT_EQ(result_layout::break_columns().size(), 8u);
}

}  // namespace
}  // namespace porodem
