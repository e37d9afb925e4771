#pragma once
// GET /openapi.json: an OpenAPI 3.1 document of every endpoint of `nctd serve`, its request and reply bodies
// (hand-written with nlohmann::json in openapi.cpp; tests/service/test_service_v2.cpp checks real replies
// against it). It is also the server's table of paths and methods: a known path asked with another method
// is answered 405 with the Allow header allowed_methods() gives.
#include <nlohmann/json.hpp>
#include <string>

namespace nctd::service {

const nlohmann::json& openapi_document();

// The methods the document gives a request path (a template's "{id}" matches one path segment), as an Allow
// header lists them ("GET, HEAD, DELETE"; HEAD wherever GET is); "" for a path it does not have.
std::string allowed_methods(const std::string& path);

}  // namespace nctd::service
