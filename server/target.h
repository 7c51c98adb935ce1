#pragma once
// Request-target parsing: path segments and a percent-decoded query string. Hand-written because
// Boost 1.74 has no Boost.URL; small enough to test exhaustively (tests/server/test_target.cpp).

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace demcal::server {

struct Target {
    std::vector<std::string> segments;          // "/jobs/abc/results" -> {"jobs","abc","results"}
    std::map<std::string, std::string> query;   // last value wins for repeated keys
};

// Decodes %XX and (in queries) '+'. nullopt for a malformed escape.
std::optional<std::string> percent_decode(std::string_view s, bool plus_is_space);
std::string percent_encode(std::string_view s);

// nullopt when the target is not origin-form ("/...") or has a malformed escape.
std::optional<Target> parse_target(std::string_view target);

}  // namespace demcal::server
