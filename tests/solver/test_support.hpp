// Shared helpers of the solver tests: the test data files (the reference values among them),
// the small specimens most tests run, and an in-memory ResultSink.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "parameter_error.hpp"
#include "parameters.hpp"
#include "result_sink.hpp"

namespace porodem::test {

// A JSON file of tests/data, e.g. "solver/cavitation_off_reference.json".
inline nlohmann::json data_file(const std::string& relative_path) {
  std::ifstream in(std::string(PORODEM_TEST_DATA) + "/" + relative_path);
  return nlohmann::json::parse(in);
}

// The reference values (tests/data/solver/dem_verification.json), read once.
inline const nlohmann::json& reference() {
  static const nlohmann::json j = data_file("solver/dem_verification.json");
  return j;
}

// The specimen of the reference's tension runs (its size and strain rate) on `seed`.
inline Parameters reference_specimen(std::int64_t seed) {
  const auto& ref = reference()["tension"];
  Parameters p;
  p.width_mm = p.height_mm = ref["width_mm"].get<double>();
  p.strain_rate_per_s = ref["strain_rate_per_s"].get<double>();
  p.seed = seed;
  return p;
}

// `p` as a square specimen `side_mm` wide, notched `notch_depth_mm` deep: the depth notch,
// not the notch of particles (set_field does this for JSON and flags).
inline Parameters square_specimen(double side_mm, double notch_depth_mm, Parameters p = {}) {
  p.width_mm = side_mm;
  p.height_mm = side_mm;
  p.notch_depth_mm = notch_depth_mm;
  p.notch_particles = 0;
  return p;
}

// `refused` must throw a ParameterError naming `field` (and, when given, saying `words`).
template <class F>
void expect_parameter_error(F&& refused, const std::string& field, const std::string& words = "") {
  try {
    refused();
    ADD_FAILURE() << "accepted: no ParameterError naming " << field;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), field);
    if (!words.empty()) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
}

struct MemorySink final : ResultSink {
  RunHeader header;
  std::vector<CurvePoint> curve;
  std::vector<BondBreak> breaks;
  std::vector<Snapshot> snapshots;
  std::vector<ForceNetwork> networks;
  Summary summary;
  bool begun = false, finished = false;

  void begin(const RunHeader& h) override {
    header = h;
    begun = true;
  }
  void curve_point(const CurvePoint& p) override { curve.push_back(p); }
  void bond_break(const BondBreak& e) override { breaks.push_back(e); }
  void snapshot(const Snapshot& s) override { snapshots.push_back(s); }
  void force_network(const ForceNetwork& n) override { networks.push_back(n); }
  void finish(const Summary& s) override {
    summary = s;
    finished = true;
  }
  const Snapshot* find(const std::string& label) const {
    for (const auto& s : snapshots)
      if (s.label == label) return &s;
    return nullptr;
  }
};

}  // namespace porodem::test
