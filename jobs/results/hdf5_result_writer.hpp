// The result file of a run: a ResultSink that writes HDF5 (layout in docs/RESULTS.md) and,
// at finish(), an XDMF file beside it so ParaView opens the snapshots as a time series.
//
// Atomic: everything goes to `path + ".part"`; only finish() closes that file, syncs it to
// disk and renames it to `path`. A run that is killed, throws or is cancelled leaves no file
// under the final name (the destructor removes the .part when finish() was never reached).
// Memory stays bounded: snapshots go to disk as they arrive, the curve and the bond breaks
// through buffers of a few thousand rows into extendible datasets.
//
// Thread-safe against other writers and ResultFile readers in the process (hdf5::Lock);
// one writer is driven by one thread.
#pragma once

#include <memory>
#include <string>

#include "solver/result_sink.hpp"

namespace porodem {

class Hdf5ResultWriter final : public ResultSink {
 public:
  // Creates `path + ".part"` now (throws std::runtime_error when it cannot).
  explicit Hdf5ResultWriter(std::string path);
  ~Hdf5ResultWriter() override;
  Hdf5ResultWriter(const Hdf5ResultWriter&) = delete;
  Hdf5ResultWriter& operator=(const Hdf5ResultWriter&) = delete;

  void begin(const RunHeader& header) override;
  void curve_point(const CurvePoint& point) override;
  void bond_break(const BondBreak& event) override;
  void snapshot(const Snapshot& snap) override;
  void force_network(const ForceNetwork& network) override;
  void finish(const Summary& summary) override;

  const std::string& path() const { return path_; }
  const std::string& part_path() const { return part_path_; }
  // `<path without .h5>.xdmf`, written by finish().
  const std::string& xdmf_path() const { return xdmf_path_; }

 private:
  struct State;
  std::string path_, part_path_, xdmf_path_;
  std::unique_ptr<State> state_;
};

// The XDMF file name belonging to an HDF5 result path ("run.h5" -> "run.xdmf").
std::string xdmf_path_for(const std::string& h5_path);

}  // namespace porodem
