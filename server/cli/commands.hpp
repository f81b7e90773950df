// The `porodem` subcommands. Each takes the arguments after its name and returns the
// process exit status (0 ok, 1 run failed, 2 bad usage or bad value).
#pragma once

#include <string>
#include <vector>

namespace porodem::cli {

using Args = std::vector<std::string>;

int run_command(const Args& args);           // run_command.cpp: the tension test
int specimen_command(const Args& args);      // run_command.cpp: generate / export a specimen
int permeability_command(const Args& args);  // fluid_commands.cpp
int eos_command(const Args& args);           // fluid_commands.cpp
int serve_command(const Args& args);         // serve_command.cpp: the HTTP service
int backup_command(const Args& args);        // backup_command.cpp: online copy of the job database
int submit_command(const Args& args);        // client_job_commands.cpp: REST client
int study_command(const Args& args);
int calibrate_command(const Args& args);     // client_paper_commands.cpp
int reproduce_command(const Args& args);     // the paper's cases, then DIR/report.html
int status_command(const Args& args);
int cancel_command(const Args& args);
int continue_command(const Args& args);      // a finished job to a later end (its final state)
int fetch_command(const Args& args);
int openapi_command(const Args& args);      // openapi_command.cpp: the OpenAPI document
int fields_command(const Args& args);       // fields_command.cpp: the field table as Markdown

}  // namespace porodem::cli
