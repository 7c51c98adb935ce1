#pragma once
// The OpenAPI document (openapi.yaml at the repository root), embedded at build time and served
// at GET /api.

#include <string_view>

namespace demcal::server {

std::string_view openapi_document();

}  // namespace demcal::server
