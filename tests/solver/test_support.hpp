// Shared helpers of the solver tests: the reference-value file and an in-memory ResultSink.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "result_sink.hpp"

namespace porodem::test {

inline const nlohmann::json& reference() {
  static const nlohmann::json j = [] {
    std::ifstream in(std::string(PORODEM_TEST_DATA) + "/solver/dem_verification.json");
    return nlohmann::json::parse(in);
  }();
  return j;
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
