#include "server/router.h"

#include <spdlog/spdlog.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "io/job.h"
#include "io/scene_registry.h"
#include "server/ids.h"
#include "server/problem.h"
#include "server/sqlite.h"
#include "server/status_info.h"
#include "server/target.h"

namespace demcal::server {

namespace {

using nlohmann::json;

std::string rel_ogc(const char* name) { return std::string("http://www.opengis.net/def/rel/ogc/1.0/") + name; }

// Everything a handler needs about the request it serves.
struct Call {
    const Request& req;
    const Target& target;
    std::string path;  // the raw target without the query, for problem "instance"
};

Response json_response(const Call& c, http::status status, const json& body,
                       const char* content_type = "application/json") {
    Response res{status, c.req.version()};
    res.set(http::field::content_type, content_type);
    res.keep_alive(c.req.keep_alive());
    res.body() = body.dump(-1, ' ', false, json::error_handler_t::replace);
    res.prepare_payload();
    return res;
}

Response problem(const Call& c, http::status status, std::string type, std::string title, std::string detail,
                 std::vector<FieldProblem> errors = {}) {
    Problem p;
    p.status = status;
    p.type = std::move(type);
    p.title = std::move(title);
    p.detail = std::move(detail);
    p.instance = c.path;
    p.errors = std::move(errors);
    return make_problem_response(p, c.req.version(), c.req.keep_alive());
}

Response not_found(const Call& c) {
    return problem(c, http::status::not_found, problem_type::demcal("not-found"), "Not found",
                   "no resource at " + c.path);
}

Response no_such_job(const Call& c, std::string_view id) {
    return problem(c, http::status::not_found, problem_type::no_such_job(), "No such job",
                   "job " + std::string(id) + " does not exist");
}

Response method_not_allowed(const Call& c, const char* allow) {
    Response res = problem(c, http::status::method_not_allowed, problem_type::demcal("method-not-allowed"),
                           "Method not allowed",
                           std::string(c.req.method_string()) + " is not allowed here (allowed: " + allow + ")");
    res.set(http::field::allow, allow);
    return res;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
    unsigned char diff = a.size() == b.size() ? 0 : 1;
    const std::size_t n = std::max(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
        const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
        diff = static_cast<unsigned char>(diff | (x ^ y));
    }
    return diff == 0;
}

bool is_json_content_type(std::string_view ct) {
    const auto semi = ct.find(';');
    std::string_view media = ct.substr(0, semi);
    while (!media.empty() && media.back() == ' ') media.remove_suffix(1);
    std::string lower(media);
    for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return lower == "application/json";
}

json process_summary(const io::SceneInfo& s) {
    const std::string self = "/processes/" + s.id;
    return {{"id", s.id},
            {"title", s.title},
            {"description", s.description},
            {"version", "1.0.0"},
            {"jobControlOptions", {"async-execute", "dismiss"}},
            {"outputTransmission", {"value"}},
            {"dem:composite", s.composite},
            {"links",
             {{{"href", self}, {"rel", "self"}, {"type", "application/json"}, {"title", "process description"}},
              {{"href", self + "/execution"}, {"rel", rel_ogc("execute")}, {"type", "application/json"},
               {"title", "execute"}}}}};
}

json schema_of(const json& v) {
    json s = json::object();
    if (v.is_null()) {
        s["nullable"] = true;
        s["description"] = "optional; no default (the scene derives it)";
        return s;
    }
    switch (v.type()) {
        case json::value_t::boolean: s["type"] = "boolean"; break;
        case json::value_t::number_integer:
        case json::value_t::number_unsigned: s["type"] = "integer"; break;
        case json::value_t::number_float: s["type"] = "number"; break;
        case json::value_t::string: s["type"] = "string"; break;
        case json::value_t::array: s["type"] = "array"; break;
        case json::value_t::object: s["type"] = "object"; break;
        default: break;
    }
    if (!v.is_null()) s["default"] = v;
    return s;
}

Response landing(const Call& c) {
    json body = {
        {"title", "demcal job server"},
        {"description", "DEM calibration runs (genesis, UCS, wave, sweep, calibrate) as OGC API - Processes jobs"},
        {"links",
         {{{"href", "/"}, {"rel", "self"}, {"type", "application/json"}, {"title", "this document"}},
          {{"href", "/api"}, {"rel", "service-desc"}, {"type", "application/vnd.oai.openapi;version=3.0"},
           {"title", "the API definition"}},
          {{"href", "/conformance"}, {"rel", rel_ogc("conformance")}, {"type", "application/json"},
           {"title", "conformance classes"}},
          {{"href", "/processes"}, {"rel", rel_ogc("processes")}, {"type", "application/json"},
           {"title", "processes"}},
          {{"href", "/jobs"}, {"rel", rel_ogc("job-list")}, {"type", "application/json"}, {"title", "jobs"}}}}};
    return json_response(c, http::status::ok, body);
}

Response conformance(const Call& c) {
    const std::string base = "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/";
    json list = json::array();
    for (const char* cls : {"core", "ogc-process-description", "json", "oas30", "job-list", "dismiss"})
        list.push_back(base + cls);
    return json_response(c, http::status::ok, {{"conformsTo", list}});
}

}  // namespace

Router::Router(RouterConfig config, JobStore& store, JobControl& control)
    : config_(std::move(config)), store_(store), control_(control) {}

Response Router::handle(const Request& req) const {
    try {
        return route(req);
    } catch (const StoreError& e) {
        Problem p;
        p.instance = std::string(req.target());
        if (e.busy()) {
            p.status = http::status::service_unavailable;
            p.type = problem_type::demcal("busy");
            p.title = "Service busy";
            p.detail = "the job store is busy; retry shortly";
            Response res = make_problem_response(p, req.version(), req.keep_alive());
            res.set(http::field::retry_after, "1");
            return res;
        }
        spdlog::error("store error on {} {}: {}", std::string(req.method_string()), std::string(req.target()),
                      e.what());
        p.type = problem_type::demcal("internal");
        p.title = "Internal error";
        p.detail = "the job store failed; see the server log";
        return make_problem_response(p, req.version(), req.keep_alive());
    } catch (const std::exception& e) {
        spdlog::error("unhandled error on {} {}: {}", std::string(req.method_string()), std::string(req.target()),
                      e.what());
        Problem p;
        p.type = problem_type::demcal("internal");
        p.title = "Internal error";
        p.detail = "unexpected server error; see the server log";
        p.instance = std::string(req.target());
        return make_problem_response(p, req.version(), req.keep_alive());
    }
}

Response Router::route(const Request& req) const {
    const std::string_view raw_target(req.target().data(), req.target().size());
    const auto target = parse_target(raw_target);
    Problem bad;
    if (!target) {
        bad.status = http::status::bad_request;
        bad.type = problem_type::demcal("bad-target");
        bad.title = "Bad request target";
        bad.detail = "the request target is not a valid origin-form path";
        return make_problem_response(bad, req.version(), req.keep_alive());
    }
    const Call c{req, *target, std::string(raw_target.substr(0, raw_target.find('?')))};
    const auto& seg = target->segments;
    const auto method = req.method();
    const bool get = method == http::verb::get;

    if (seg.size() == 1 && seg[0] == "healthz") {
        if (!get) return method_not_allowed(c, "GET");
        return json_response(c, http::status::ok, {{"status", "ok"}});
    }

    if (!config_.token.empty()) {
        const auto auth = req[http::field::authorization];
        const std::string_view prefix = "Bearer ";
        const std::string_view value(auth.data(), auth.size());
        const bool ok = value.size() > prefix.size() && value.substr(0, prefix.size()) == prefix &&
                        constant_time_equal(value.substr(prefix.size()), config_.token);
        if (!ok) {
            Response res = problem(c, http::status::unauthorized, problem_type::demcal("unauthorized"),
                                   "Unauthorized",
                                   value.empty() ? "this server requires a bearer token (Authorization: Bearer ...)"
                                                 : "the bearer token is not valid");
            res.set(http::field::www_authenticate,
                    value.empty() ? "Bearer realm=\"demcal\"" : "Bearer realm=\"demcal\", error=\"invalid_token\"");
            return res;
        }
    }

    if (seg.empty()) return get ? landing(c) : method_not_allowed(c, "GET");
    if (seg[0] == "conformance" && seg.size() == 1) return get ? conformance(c) : method_not_allowed(c, "GET");
    if (seg[0] == "api" && seg.size() == 1) {
        if (!get) return method_not_allowed(c, "GET");
        Response res{http::status::ok, req.version()};
        res.set(http::field::content_type, "application/vnd.oai.openapi;version=3.0");
        res.keep_alive(req.keep_alive());
        res.body() = config_.openapi_yaml;
        res.prepare_payload();
        return res;
    }

    if (seg[0] == "processes") {
        if (seg.size() == 1) {
            if (!get) return method_not_allowed(c, "GET");
            json list = json::array();
            for (const auto& s : io::scene_kinds()) list.push_back(process_summary(s));
            return json_response(c, http::status::ok,
                                 {{"processes", list},
                                  {"links", {{{"href", "/processes"}, {"rel", "self"}, {"type", "application/json"}}}}});
        }
        const io::SceneInfo* scene = io::find_scene(seg[1]);
        if (seg.size() > 3 || (seg.size() == 3 && seg[2] != "execution")) return not_found(c);
        if (!scene)
            return problem(c, http::status::not_found, problem_type::no_such_process(), "No such process",
                           "process " + seg[1] + " does not exist (see /processes)");
        if (seg.size() == 2) {
            if (!get) return method_not_allowed(c, "GET");
            json d = process_summary(*scene);
            json inputs = json::object();
            try {
                json defaults = io::resolved_params(scene->id, json::object());
                if (defaults.is_object())
                    for (const auto& [k, v] : defaults.items()) inputs[k] = {{"title", k}, {"schema", schema_of(v)}};
            } catch (const std::exception&) {
                // A scene without usable defaults (e.g. custom needs its disks) lists no inputs.
            }
            d["inputs"] = inputs;
            d["outputs"] = {{"result",
                             {{"title", "result document"},
                              {"description", "the same JSON document demcal-run prints for this scene"},
                              {"schema", {{"type", "object"}}}}}};
            d["dem:limits"] = {{"maxBodyBytes", config_.max_body},
                               {"maxCost", config_.max_cost},
                               {"costUnit", "particle-steps"},
                               {"maxJsonDepth", config_.max_json_depth}};
            d["dem:executeRequest"] =
                "POST /processes/" + scene->id + "/execution with {\"inputs\": {<scene params>}}";
            return json_response(c, http::status::ok, d);
        }
        // POST /processes/{id}/execution
        if (method != http::verb::post) return method_not_allowed(c, "POST");
        const auto ct = req[http::field::content_type];
        if (!is_json_content_type(std::string_view(ct.data(), ct.size())))
            return problem(c, http::status::unsupported_media_type, problem_type::demcal("unsupported-media-type"),
                           "Unsupported media type", "the execute request must be Content-Type: application/json");
        if (req.body().size() > config_.max_body)
            return problem(c, http::status::payload_too_large, problem_type::demcal("too-large"),
                           "Request body too large",
                           "the body exceeds " + std::to_string(config_.max_body) + " bytes");
        json body;
        try {
            body = io::parse_json_capped(req.body(), config_.max_json_depth);
        } catch (const InputError& e) {
            return problem(c, http::status::bad_request, problem_type::demcal("malformed-json"), "Malformed JSON",
                           e.message(), {{e.field() == "/" ? "" : e.field(), e.message()}});
        }
        auto invalid = [&](std::vector<FieldProblem> errors) {
            std::string detail = std::to_string(errors.size()) + (errors.size() == 1 ? " input is" : " inputs are") +
                                 " invalid: " + errors.front().pointer + ": " + errors.front().message;
            return problem(c, http::status::unprocessable_entity, problem_type::demcal("invalid-inputs"),
                           "Invalid execute request", detail, std::move(errors));
        };
        if (!body.is_object()) return invalid({{"", "the execute request must be a JSON object {\"inputs\": {...}}"}});
        std::vector<FieldProblem> envelope_errors;
        for (const auto& [k, v] : body.items()) {
            if (k == "inputs") continue;
            if (k == "outputs") continue;  // accepted and ignored: every output is returned by value
            if (k == "response") {
                if (v != "document") envelope_errors.push_back({"/response", "only \"document\" is supported"});
                continue;
            }
            if (k == "subscriber") {
                envelope_errors.push_back({"/subscriber", "callbacks are not supported; poll /jobs/{jobId}"});
                continue;
            }
            envelope_errors.push_back({"/" + k, "unknown key (an execute request has \"inputs\")"});
        }
        if (!envelope_errors.empty()) return invalid(std::move(envelope_errors));
        json inputs = body.contains("inputs") ? body["inputs"] : json::object();
        if (!inputs.is_object()) return invalid({{"/inputs", "must be a JSON object of the scene's parameters"}});

        std::vector<FieldProblem> errors;
        for (const auto& e : io::validate(scene->id, inputs)) errors.push_back({"/inputs" + e.pointer, e.message});
        if (!errors.empty()) return invalid(std::move(errors));
        double cost = 0.0;
        try {
            cost = io::estimate_cost(scene->id, inputs);
        } catch (const InputError& e) {
            return invalid({{"/inputs" + (e.field() == "/" ? std::string() : e.field()), e.message()}});
        }
        if (!std::isfinite(cost) || cost > config_.max_cost) {
            std::ostringstream msg;
            msg << "job size " << cost << " particle-steps exceeds this server's cap of " << config_.max_cost
                << " (reduce particles or steps, or use a lower fidelity)";
            return invalid({{"/inputs", msg.str()}});
        }
        NewJob job;
        job.process_id = scene->id;
        job.inputs = inputs.dump();
        job.composite = scene->composite;
        job.cost = cost;
        const std::string id = store_.insert(job);
        spdlog::info("job {} accepted: {} (cost {:.3g})", id, scene->id, cost);
        control_.notify_work();
        auto rec = store_.get(id);
        if (!rec) return no_such_job(c, id);
        Response res = json_response(c, http::status::created, status_info(*rec));
        res.set(http::field::location, "/jobs/" + id);
        const auto prefer = req["Prefer"];
        if (std::string_view(prefer.data(), prefer.size()).find("respond-async") != std::string_view::npos)
            res.set("Preference-Applied", "respond-async");
        return res;
    }

    if (seg[0] == "jobs") {
        if (seg.size() == 1) {
            if (!get) return method_not_allowed(c, "GET");
            ListQuery q;
            q.limit = config_.default_list_limit;
            std::vector<FieldProblem> errors;
            const auto& query = target->query;
            if (auto it = query.find("status"); it != query.end()) {
                std::string_view rest = it->second;
                while (!rest.empty()) {
                    const auto comma = rest.find(',');
                    std::string_view one = rest.substr(0, comma);
                    if (auto st = parse_status(one))
                        q.statuses.push_back(*st);
                    else
                        errors.push_back({"", "status: unknown value \"" + std::string(one) +
                                                  "\" (accepted, running, successful, failed, dismissed)"});
                    if (comma == std::string_view::npos) break;
                    rest = rest.substr(comma + 1);
                }
            }
            if (auto it = query.find("processID"); it != query.end()) q.process_id = it->second;
            if (auto it = query.find("parent"); it != query.end()) q.parent_id = it->second;
            auto parse_int = [&](const char* key, long long lo, long long hi) -> std::optional<long long> {
                auto it = query.find(key);
                if (it == query.end()) return std::nullopt;
                try {
                    std::size_t used = 0;
                    const long long v = std::stoll(it->second, &used);
                    if (used == it->second.size() && v >= lo && v <= hi) return v;
                } catch (const std::exception&) {
                }
                errors.push_back({"", std::string(key) + ": must be an integer in [" + std::to_string(lo) + ", " +
                                          std::to_string(hi) + "]"});
                return std::nullopt;
            };
            if (auto v = parse_int("limit", 1, config_.max_list_limit)) q.limit = static_cast<int>(*v);
            if (auto v = parse_int("cursor", 1, std::numeric_limits<long long>::max())) q.before_seq = *v;
            if (!errors.empty()) {
                std::string detail = errors.front().message;  // before errors is moved from
                return problem(c, http::status::bad_request, problem_type::demcal("bad-query"), "Bad query parameter",
                               std::move(detail), std::move(errors));
            }
            ListPage page = store_.list(q);
            json jobs = json::array();
            for (const auto& j : page.jobs) jobs.push_back(status_info(j));
            auto link_for = [&](std::optional<std::int64_t> cursor) {
                std::string href = "/jobs?limit=" + std::to_string(q.limit);
                if (auto it = query.find("status"); it != query.end()) href += "&status=" + percent_encode(it->second);
                if (q.process_id) href += "&processID=" + percent_encode(*q.process_id);
                if (q.parent_id) href += "&parent=" + percent_encode(*q.parent_id);
                if (cursor) href += "&cursor=" + std::to_string(*cursor);
                return href;
            };
            json links = json::array();
            links.push_back({{"href", link_for(q.before_seq)}, {"rel", "self"}, {"type", "application/json"}});
            if (page.next_cursor)
                links.push_back({{"href", link_for(page.next_cursor)}, {"rel", "next"}, {"type", "application/json"}});
            return json_response(c, http::status::ok,
                                 {{"jobs", jobs}, {"numberReturned", jobs.size()}, {"links", links}});
        }
        const std::string& id = seg[1];
        if (seg.size() > 3 || (seg.size() == 3 && seg[2] != "results")) return not_found(c);
        if (seg.size() == 2) {
            if (get) {
                auto rec = looks_like_job_id(id) ? store_.get(id) : std::nullopt;
                if (!rec) return no_such_job(c, id);
                return json_response(c, http::status::ok, status_info(*rec));
            }
            if (method == http::verb::delete_) {
                if (!looks_like_job_id(id)) return no_such_job(c, id);
                DismissOutcome out = store_.dismiss(id);
                switch (out.kind) {
                    case DismissOutcome::Kind::not_found: return no_such_job(c, id);
                    case DismissOutcome::Kind::conflict:
                        return problem(c, http::status::conflict, problem_type::demcal("conflict"),
                                       "Child of a running job",
                                       "job " + id + " belongs to running job " + out.record->parent_id.value_or("") +
                                           "; dismiss the parent instead");
                    case DismissOutcome::Kind::removed:
                        spdlog::info("job {} removed", id);
                        break;
                    case DismissOutcome::Kind::dismissed:
                        spdlog::info("job {} dismissed ({} running process(es) to stop)", id, out.running_ids.size());
                        if (!out.running_ids.empty()) control_.cancel(out.running_ids);
                        break;
                }
                return json_response(c, http::status::ok, status_info(*out.record));
            }
            return method_not_allowed(c, "GET, DELETE");
        }
        // /jobs/{id}/results
        if (!get) return method_not_allowed(c, "GET");
        auto rec = looks_like_job_id(id) ? store_.get(id) : std::nullopt;
        if (!rec) return no_such_job(c, id);
        const auto partial_it = target->query.find("partial");
        const bool want_partial = partial_it != target->query.end() && partial_it->second == "true";
        auto raw = [&](const std::string& text, bool partial) {
            Response res{http::status::ok, req.version()};
            res.set(http::field::content_type, "application/json");
            if (partial) res.set("Demcal-Partial", "true");
            res.keep_alive(req.keep_alive());
            res.body() = text;
            res.prepare_payload();
            return res;
        };
        switch (rec->status) {
            case JobStatus::successful: {
                auto text = store_.result(id);
                if (!text) return not_found(c);
                return raw(*text, false);
            }
            case JobStatus::failed: {
                const bool input = rec->message.rfind("invalid input", 0) == 0;
                return problem(c, input ? http::status::unprocessable_entity : http::status::internal_server_error,
                               problem_type::demcal("job-failed"), "Job failed", rec->message);
            }
            case JobStatus::dismissed:
                return problem(c, http::status::gone, problem_type::demcal("job-dismissed"), "Job dismissed",
                               "job " + id + " was dismissed before it finished");
            case JobStatus::accepted:
            case JobStatus::running:
                if (want_partial) {
                    if (auto text = store_.result(id, true)) return raw(*text, true);
                }
                return problem(c, http::status::not_found, problem_type::result_not_ready(), "Result not ready",
                               "job " + id + " is " + std::string(to_string(rec->status)) +
                                   (rec->composite ? "; partial results: ?partial=true" : ""));
        }
    }
    return not_found(c);
}

}  // namespace demcal::server
