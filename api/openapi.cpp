// The OpenAPI 3 document served at /api/v1/openapi.json: its schemas
// (openapi_schemas.cpp) and paths (openapi_paths.cpp) with their code samples, tags, info and
// servers, and the security of writes as the service checks it.
#include "api/api.hpp"
#include "api/code_samples.hpp"
#include "api/openapi_sections.hpp"
#include "solver/simulation.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;

// A service started without a token checks none on writes, and a validating proxy in front
// of it must not demand one. OpenAPI 3 says "optional" with the empty requirement {} among
// the alternatives; bearer stays beside it, rather than no security at all ([] as on reads),
// because such a service accepts a token and ignores it: a client generated from this
// document can still send one, and goes on working once the service is given a token. No
// 401 either: that service never answers it.
void declare_token_optional(json& paths) {
  for (auto& [path, item] : paths.items())
    for (auto& [method, op] : item.items())
      if (method != "get") {
        op["security"] = json::array({json::object(), {{"bearer", json::array()}}});
        op["responses"].erase("401");
      }
}

}  // namespace

json openapi_document(bool token_required) {
  const json schemas = openapi_schemas();
  json paths = openapi_paths();
  add_code_samples(paths);
  if (!token_required) declare_token_optional(paths);

  const json tags = json::array(
      {{{"name", "jobs"}, {"description", "single tension or permeability tests"}},
       {{"name", "results"}, {"description", "what a succeeded job computed: curve, breaks, snapshots, files"}},
       {{"name", "studies"}, {"description", "parameter studies: a base set and sweep axes"}},
       {{"name", "calibrations"}, {"description", "micro-parameters iterated until E, f_t, ... match targets"}},
       {{"name", "reproductions"}, {"description", "the paper's cases run as studies, beside the paper's figures"}},
       {{"name", "service"}, {"description", "events, parameters, this document, health and metrics"}}});
  return {{"openapi", "3.0.3"},
          {"info", {{"title", "PoroDEM job service"},
                    {"version", code_version()},
                    {"license", {{"name", "MIT"}, {"url", "https://opensource.org/licenses/MIT"}}},
                    {"description", std::string("Tension and permeability tests of wet concrete (DEM/CFD). ") +
                                        (token_required
                                             ? "Mutating requests (POST, DELETE) need the bearer "
                                               "token the service was started with."
                                             : "This service was started without a token: "
                                               "mutating requests need none.")}}},
          // Relative: the service that served this document (it listens wherever it was told).
          {"servers", json::array({{{"url", "/"}, {"description", "the service that served this document"}}})},
          {"tags", tags},
          {"paths", paths},
          {"components", {{"schemas", schemas},
                          {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace porodem::api
