// porodem: one executable for every use: local runs, the service, and its REST client.
#include <iostream>
#include <map>
#include <string>

#include "cli/commands.hpp"
#include "simulation.hpp"

namespace {

const char* kUsage = R"(usage: porodem COMMAND [FLAGS]

Local runs:
  run           uniaxial tension test (dry or wet) -> HDF5 result + XDMF
  specimen      generate a specimen and write it as CSV (x,y,r,weak,role)
  permeability  Darcy permeability of a rigid specimen
  eos           Peng-Robinson density and compressibility of water, gas or water vapour

Service:
  serve         start the HTTP service (REST API, browser front end, worker pool)
  backup        copy the job database of a data folder, also while the service runs

Client of a running service (--server URL, default http://127.0.0.1:8080):
  submit        submit one job
  study         submit a parameter study (--wait prints its summary table)
  calibrate     calibrate free parameters to target figures (--wait prints the iterations)
  reproduce     run the paper's cases and write the reproduction report (--quick: a smoke check)
  status        show a job, study or calibration
  cancel        cancel a job, study or calibration
  continue      take a finished job (that kept its final state) to a larger strain
  fetch         download a job's curve (CSV) or result (HDF5)

  openapi       print the OpenAPI 3 document of the REST API
  fields        print the parameter field table as Markdown (docs/MODEL.md section 1)

`porodem COMMAND --help` lists the command's flags and every parameter field.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace porodem::cli;
  const std::map<std::string, int (*)(const Args&)> commands = {
      {"run", run_command},           {"specimen", specimen_command},
      {"permeability", permeability_command}, {"eos", eos_command},
      {"serve", serve_command},       {"backup", backup_command},
      {"submit", submit_command},
      {"study", study_command},       {"calibrate", calibrate_command},
      {"reproduce", reproduce_command},
      {"status", status_command},
      {"cancel", cancel_command},     {"continue", continue_command},
      {"fetch", fetch_command},
      {"openapi", openapi_command},     {"fields", fields_command},
  };
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  if (std::string(argv[1]) == "--version") {
    std::cout << porodem::code_version() << "\n";
    return 0;
  }
  auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::cerr << "porodem: unknown command \"" << argv[1] << "\"\n" << kUsage;
    return 2;
  }
  return it->second(Args(argv + 2, argv + argc));
}
