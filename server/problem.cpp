#include "server/problem.h"

namespace demcal::server {

namespace problem_type {
std::string no_such_job() { return std::string(ogc) + "no-such-job"; }
std::string no_such_process() { return std::string(ogc) + "no-such-process"; }
std::string result_not_ready() { return std::string(ogc) + "result-not-ready"; }
std::string demcal(const std::string& slug) { return "urn:demcal:problem:" + slug; }
}  // namespace problem_type

nlohmann::json Problem::to_json() const {
    nlohmann::json j = {{"type", type.empty() ? "about:blank" : type},
                        {"title", title},
                        {"status", static_cast<int>(status)},
                        {"detail", detail}};
    if (!instance.empty()) j["instance"] = instance;
    if (!errors.empty()) {
        j["errors"] = nlohmann::json::array();
        for (const auto& e : errors) j["errors"].push_back({{"pointer", e.pointer}, {"message", e.message}});
    }
    return j;
}

Response make_problem_response(const Problem& p, unsigned version, bool keep_alive) {
    Response res{p.status, version};
    res.set(http::field::content_type, "application/problem+json");
    res.keep_alive(keep_alive);
    // error_handler_t::replace: a detail quoting invalid UTF-8 from a request must not throw.
    res.body() = p.to_json().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    res.prepare_payload();
    return res;
}

}  // namespace demcal::server
