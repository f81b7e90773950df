// The curl and Python-client example of every operation of the OpenAPI document, as
// `x-codeSamples` (which the reference page at /api/docs shows). One table, here; the
// Python client's test runs every safe one (the reads, and the submissions) against a
// real service, so that they cannot rot (tests/clients/python/test_code_samples.py).
#pragma once

#include <nlohmann/json.hpp>

namespace porodem::api {

// The address the examples use; the test puts its own service's address in its place.
inline constexpr const char* kSampleServer = "http://127.0.0.1:8080";

// Adds `x-codeSamples` to every operation of `paths` (an OpenAPI paths object). Throws
// std::logic_error for an operation without an example, so that a new route needs one.
void add_code_samples(nlohmann::json& paths);

}  // namespace porodem::api
