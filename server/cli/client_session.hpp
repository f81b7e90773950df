// What the REST client commands share (client_job_commands.cpp, client_paper_commands.cpp):
// their flags, the client for --server / --token, the service's refusals as a user reads
// them, and table printing.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "http/http_client.hpp"

namespace porodem::cli {

// The --server and --token flags of every client command, for their help texts.
extern const char* const kClientFlags;

struct ClientArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::set<std::string> switches;
  bool help = false;
};

// Splits the arguments into positional ones, --name value options and --name switches;
// throws UsageError for an unknown flag or a missing value.
ClientArgs parse_client_args(const Args& args, const std::set<std::string>& options,
                             const std::set<std::string>& switches);

// Prints a client command's usage: `synopsis` (its usage line and arguments), the --server
// and --token flags, then `own_flags`. Returns the exit status: 0 for --help, else 2 (a wrong
// call).
int client_usage(const ClientArgs& a, const char* synopsis, const char* own_flags = "");

// The client for --server URL (env PORODEM_SERVER, default http://127.0.0.1:8080) and
// --token T (env PORODEM_TOKEN).
server::HttpClient client_for(const std::map<std::string, std::string>& options);

// A refusal from the service, as the user should read it; exit status 1 (2 for a 400).
int report_error(const char* command, const server::ClientResponse& r);

// The JSON object in the file `path` (a request body); throws UsageError when it cannot be
// read or holds anything else.
nlohmann::json read_json_object(const std::string& path);

// A positive id from the command line; throws UsageError naming `what`.
std::int64_t parse_id(const std::string& text, const char* what);

// Whether a job or study status is final.
bool finished(const std::string& status);

// Follows the events of /api/v1/<noun>s/<id> (/api/v1/events?<noun>=<id>), each handed to
// `on_event` until it returns false, then reads the resource and returns it once it has
// finished; when the stream breaks (a restarting server) or ends before, follows it again, a
// little later each time. Throws when the resource is gone (404). `quiet`: no newline on
// stderr at the end (the caller printed no progress line).
nlohmann::json follow_until_finished(
    const server::HttpClient& client, const std::string& noun, std::int64_t id, bool quiet,
    const std::function<bool(const std::string& type, const std::string& data)>& on_event);

// A number with `digits` decimals, "-" when not a number.
std::string fixed(const nlohmann::json& v, int digits);
// A JSON value as a table cell.
std::string cell(const nlohmann::json& v);
// Columns right-aligned to their widest cell.
void print_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

// A calibration as `porodem status --calibration` and `porodem calibrate` print it.
void print_calibration(const nlohmann::json& calibration);

}  // namespace porodem::cli
