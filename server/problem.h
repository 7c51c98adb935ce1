#pragma once
// RFC 9457 problem details (application/problem+json), with the field-level extension
// errors: [{pointer, message}]. OGC API - Processes exception types are used where the standard
// defines one (no-such-job, no-such-process, result-not-ready); the others are demcal's own URNs.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "server/http_types.h"

namespace demcal::server {

struct FieldProblem {
    std::string pointer;  // JSON pointer into the request body ("" = the whole body)
    std::string message;
};

struct Problem {
    http::status status = http::status::internal_server_error;
    std::string type;      // URI
    std::string title;     // short, fixed per type
    std::string detail;    // this occurrence, human readable
    std::string instance;  // the request target or the job's URL
    std::vector<FieldProblem> errors;

    nlohmann::json to_json() const;
};

namespace problem_type {
inline constexpr const char* ogc = "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/";
std::string no_such_job();
std::string no_such_process();
std::string result_not_ready();
std::string demcal(const std::string& slug);  // "urn:demcal:problem:<slug>"
}  // namespace problem_type

// A complete response for a problem (Content-Type application/problem+json).
Response make_problem_response(const Problem& p, unsigned version, bool keep_alive);

}  // namespace demcal::server
