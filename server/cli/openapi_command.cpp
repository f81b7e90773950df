// `porodem openapi`: the OpenAPI document the service serves, without starting it (for
// client generators, and the lint test). By default, as it always printed, that of a service
// started with --token: the form every service reachable from the network serves (off
// loopback a token is required). --no-token: that of one started without, where POST and
// DELETE declare the token optional.
#include <iostream>

#include "api/api.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"

namespace porodem::cli {

int openapi_command(const Args& args) {
  return guarded("openapi", [&]() -> int {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      std::cout << "usage: porodem openapi [--no-token]\n  prints the OpenAPI 3 document of the "
                   "REST API (what GET /api/v1/openapi.json serves)\n  of a service started with "
                   "--token: POST and DELETE need the bearer token\n  --no-token  of a service "
                   "started without one: the token is optional\n";
      return 0;
    }
    bool token_required = true;
    for (const auto& a : args) {
      if (a != "--no-token")
        throw UsageError("unknown argument \"" + a + "\" (see porodem openapi --help)");
      token_required = false;
    }
    std::cout << api::openapi_document(token_required).dump(2) << "\n";
    return 0;
  });
}

}  // namespace porodem::cli
