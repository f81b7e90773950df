// The two halves of the OpenAPI document that openapi_document() (api/api.hpp) puts
// together: the components' schemas and the paths. Internal to api/.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace porodem::api {

// {"$ref": "#/components/schemas/<name>"}
nlohmann::json ref(const std::string& name);
// A schema that says only "an object".
nlohmann::json any_object();

nlohmann::json openapi_schemas();
nlohmann::json openapi_paths();

}  // namespace porodem::api
