// `porodem run`: the tension test from the command line, result as HDF5 (+ XDMF beside it).
// `porodem specimen`: generate a specimen and export it as CSV (x,y,r,weak,role).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "jobs/execution/checkpoint_file.hpp"
#include "jobs/execution/checkpointed_run.hpp"
#include "jobs/results/hdf5_result_writer.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "specimen/initial_state.hpp"
#include "specimen/specimen_csv.hpp"

namespace porodem::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) { g_interrupted.store(true); }

const char* kRunUsage = R"(usage: porodem run [--params FILE.json] [--FIELD VALUE ...] --out FILE.h5
                   [--specimen FILE.csv] [--json] [--checkpoint FILE [--checkpoint-interval S]]
                   [--resume CHECKPOINT] [--keep-final-state FILE]

Uniaxial tension test, dry or wet (saturation > 0 couples the pore fluid). Writes FILE.h5
(atomically: FILE.h5.part until complete) and FILE.xdmf beside it for ParaView. A progress
line goes to stderr.
  --out FILE.h5        result file (required)
  --specimen FILE.csv  run this packing (header x,y,r,weak,role, metres) instead of
                       generating one; width_mm/height_mm give its box
  --json               print the summary as one JSON object on stdout
  --params FILE.json   parameter fields as a JSON object; --FIELD flags override it
  --checkpoint FILE    write the run's whole state to FILE every --checkpoint-interval S
                       of wall time (default 60; 0: only when interrupted) and on SIGINT,
                       SIGTERM or SIGUSR1; when FILE holds a valid checkpoint of these inputs
                       the run continues it (bit-identical to an uninterrupted run). FILE is
                       deleted once the result is complete. An interrupted run with a
                       checkpoint exits with 75
  --resume CHECKPOINT  continue from this checkpoint or kept final state (an error when it
                       was written by another build or for other inputs); a final state
                       continues to a larger max_strain_percent. Checkpoints then go to
                       --checkpoint, else to CHECKPOINT itself (a final state: FILE.h5.checkpoint)
  --keep-final-state FILE  keep the state at the run's end in FILE, for a later --resume

Parameter fields:)";

const char* kSpecimenUsage = R"(usage: porodem specimen [--params FILE.json] [--FIELD VALUE ...] --out FILE.csv [--json]

Generate the specimen of the given parameters and write it as CSV (header x,y,r,weak,role;
metres; weak 0/1; role 0 free, 1 bottom row, 2 top row, 3 fixed). Prints the particle and
bond counts, the achieved void fraction and the coordination number.
  --out FILE.csv       output file (required)
  --json               print the report as one JSON object on stdout

Parameter fields (the specimen group is used):)";

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

double seconds_flag(const std::string& text, const char* flag) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= 0 && v <= 86400))
    throw UsageError(std::string(flag) + " must be a number of seconds in [0, 86400], got \"" + text + "\"");
  return v;
}

void print_progress(const Progress& p) {
  std::cerr << '\r'
            << format("strain %.5f %%  stress %.3f MPa  %.0f steps/s  ETA %.0f s   ", p.strain * 100,
                      p.stress * 1e-6, p.steps_per_s, p.eta_s)
            << std::flush;
}

}  // namespace

int run_command(const Args& args) {
  return guarded("run", [&] {
    const ParsedFlags f = parse_flags(args, {"out", "specimen", "checkpoint", "checkpoint-interval", "resume", "keep-final-state"}, {"json"});
    if (f.help) {
      std::cout << kRunUsage << parameter_help();
      return 0;
    }
    const auto out = f.option("out");
    if (!out || out->empty()) throw UsageError("--out FILE.h5 is required (see --help)");
    std::optional<Specimen> given;
    if (const auto csv = f.option("specimen")) {
      std::ifstream in(*csv);
      if (!in) throw UsageError("cannot read --specimen file \"" + *csv + "\"");
      try {
        given = read_specimen_csv(in, f.params.width_mm * 1e-3, f.params.height_mm * 1e-3);
      } catch (const SpecimenFormatError& e) {
        throw UsageError(std::string(e.what()) + " (in " + *csv + ")");
      }
    }
    // Check every parameter before anything is created on disk.
    (void)to_model(f.params);
    CheckpointPlan plan;
    if (const auto c = f.option("checkpoint")) plan.checkpoint = *c;
    plan.interval_s = f.option("checkpoint-interval")
                          ? seconds_flag(*f.option("checkpoint-interval"), "--checkpoint-interval")
                          : 60.0;
    if (f.option("checkpoint-interval") && plan.checkpoint.empty() && !f.option("resume"))
      throw UsageError("--checkpoint-interval needs --checkpoint FILE");
    if (const auto r = f.option("resume")) {
      const CheckpointRead read = read_checkpoint_file(*r, f.params);
      if (!read.checkpoint)
        throw UsageError("cannot resume \"" + *r + "\": " + (read.refused.empty() ? "no such file" : read.refused));
      plan.continue_from = *r;
      if (plan.checkpoint.empty()) plan.checkpoint = read.checkpoint->final ? checkpoint_path_of(*out) : std::filesystem::path(*r);
    }
    if (const auto k = f.option("keep-final-state")) plan.final_state = *k;
    Hdf5ResultWriter sink(*out);
    RunControl control;
    control.cancel = &g_interrupted;
    control.report = print_progress;
    // Slurm signals a task near its time limit or preempted (sbatch --signal); all three stop
    // the run after a checkpoint.
    auto previous_int = std::signal(SIGINT, on_interrupt);
    auto previous_term = std::signal(SIGTERM, on_interrupt);
    auto previous_usr1 = std::signal(SIGUSR1, on_interrupt);
    auto restore_signals = [&] {
      std::signal(SIGINT, previous_int);
      std::signal(SIGTERM, previous_term);
      std::signal(SIGUSR1, previous_usr1);
    };
    Summary s;
    CheckpointedRun run;
    try {
      run = run_checkpointed(f.params, given ? &*given : nullptr, sink, control, plan,
                             [](const std::string& line) { std::cerr << "\nporodem run: " << line << "\n"; });
      s = run.summary;
    } catch (const RunCancelled&) {
      restore_signals();
      if (!plan.checkpoint.empty() && std::filesystem::exists(plan.checkpoint)) {
        std::cerr << "\nporodem run: interrupted; the state is in " << plan.checkpoint.string()
                  << " (run the same command again, or --resume it, to continue)\n";
        return 75;
      }
      std::cerr << "\nporodem run: interrupted, no result written\n";
      return 130;
    }
    restore_signals();
    // What the checkpoints cost, one JSON line on stderr (bench/checkpoint.sh reads it); the
    // summary stays the run's physics, equal to an uninterrupted run's.
    if (!plan.checkpoint.empty() || !plan.final_state.empty())
      std::cerr << "\rporodem run: checkpoints "
                << nlohmann::json({{"written", run.checkpoints_written},
                                   {"write_failures", run.checkpoint_write_failures},
                                   {"last_state_bytes", run.last_checkpoint_bytes},
                                   {"encode_s", run.checkpoint_encode_s},
                                   {"write_s", run.checkpoint_write_s}}).dump()
                << "\n";
    if (run.resumed_from_step >= 0)
      std::cerr << "\rporodem run: continued from step " << run.resumed_from_step << " (" << run.resumed_from << ")\n";
    std::cerr << "\r" << std::string(78, ' ') << "\r";
    if (f.has("json")) {
      nlohmann::json j = summary_to_json(s);
      if (run.resumed_from_step >= 0) j["resumed_from_step"] = run.resumed_from_step;
      if (!run.refused.empty()) j["checkpoint_refused"] = run.refused;

      std::cout << j.dump() << std::endl;
    } else {
      const bool compression = s.test == "compression";
      std::cout << format(compression ? "f_c %.3f MPa at strain %.5f %%, E %.2f GPa, broken at peak %.3f %%\n"
                                      : "f_t %.3f MPa at strain %.5f %%, E %.2f GPa, broken at peak %.3f %%\n",
                          (compression ? s.compressive_strength : s.tensile_strength) * 1e-6, s.strain_at_peak * 100,
                          s.elastic_modulus * 1e-9, s.broken_fraction_at_peak * 100)
                << s.particles << " particles, " << s.bonds << " bonds, " << s.steps
                << " steps of " << s.dt << " s in " << format("%.1f", s.wall_time)
                << " s, stopped: " << s.stop_reason << "\n"
                << "result: " << sink.path() << " (ParaView: " << sink.xdmf_path() << ")\n";
    }
    return 0;
  });
}

int specimen_command(const Args& args) {
  return guarded("specimen", [&] {
    const ParsedFlags f = parse_flags(args, {"out"}, {"json"});
    if (f.help) {
      std::cout << kSpecimenUsage << parameter_help();
      return 0;
    }
    const auto out = f.option("out");
    if (!out || out->empty()) throw UsageError("--out FILE.csv is required (see --help)");
    const ModelParameters m = to_model(f.params);
    SpecimenReport report;
    Specimen s = generate_specimen(m.specimen, &report);
    // The specimen as a run would load it: with a residual state, relaxed and with its bonds.
    const double dt = specimen_time_step(s, m);
    const InitialStateReport initial = bond_specimen(s, m.initial_state, m.contact, dt, m.loading.threads);
    {
      const std::string part = *out + ".part";
      std::ofstream file(part, std::ios::trunc);
      if (!file) throw std::runtime_error("cannot write \"" + *out + "\"");
      write_specimen_csv(file, s);
      file.close();
      if (!file) throw std::runtime_error("cannot write \"" + *out + "\"");
      if (std::rename(part.c_str(), out->c_str()) != 0)
        throw std::runtime_error("cannot rename \"" + part + "\" to \"" + *out + "\"");
    }
    const nlohmann::json j = {{"particles", report.particles},
                              {"bonds", report.bonds},
                              {"void_fraction", report.void_fraction},
                              {"coordination_number", report.coordination_number},
                              {"radius_scale", report.radius_scale},
                              {"notch_particles_left", report.notch_particles_left},
                              {"notch_particles_right", report.notch_particles_right},
                              {"initial_state", f.params.initial_state},
                              {"bonding_scale", initial.bonding_scale},
                              {"initial_relaxation_steps", initial.relaxation_steps},
                              {"initial_broken_bonds", initial.broken_bonds},
                              {"out", *out}};
    if (f.has("json")) {
      std::cout << j.dump() << std::endl;
    } else {
      std::cout << report.particles << " particles, " << report.bonds << " bonds, void fraction "
                << format("%.4f", report.void_fraction) << " (target " << format("%.4f", m.specimen.porosity)
                << "), coordination number " << format("%.3f", report.coordination_number)
                << ", radius factor " << format("%.4f", report.radius_scale) << ", notches "
                << report.notch_particles_left << " + " << report.notch_particles_right
                << " particles\n"
                << "written: " << *out << "\n";
    }
    return 0;
  });
}

}  // namespace porodem::cli
