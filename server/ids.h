#pragma once
// Job identifiers and wall-clock timestamps: the two values the store mints itself.

#include <string>
#include <string_view>

namespace demcal::server {

// A random UUID (version 4), lower-case, 36 characters.
std::string new_job_id();

// True when s has the shape of a UUID (8-4-4-4-12 hex digits); used to 404 early on junk ids.
bool looks_like_job_id(std::string_view s);

// Now as RFC 3339 UTC with milliseconds, e.g. "2025-03-01T12:00:00.123Z".
std::string now_rfc3339();

}  // namespace demcal::server
