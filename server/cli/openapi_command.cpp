// `porodem openapi`: the OpenAPI document the service serves, without starting it (for
// client generators, and the lint test).
#include <iostream>

#include "api/api.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"

namespace porodem::cli {

int openapi_command(const Args& args) {
  return guarded("openapi", [&]() -> int {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      std::cout << "usage: porodem openapi\n  prints the OpenAPI 3 document of the REST API "
                   "(what GET /api/v1/openapi.json serves)\n";
      return 0;
    }
    if (!args.empty()) throw UsageError("openapi takes no arguments, got \"" + args[0] + "\"");
    std::cout << api::openapi_document().dump(2) << "\n";
    return 0;
  });
}

}  // namespace porodem::cli
