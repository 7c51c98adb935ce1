// GET /jobs, GET /jobs/{id}, DELETE /jobs/{id}, GET /jobs/{id}/results.

#include <spdlog/spdlog.h>

#include <limits>

#include "io/failure_class.h"
#include "server/handlers.h"
#include "server/ids.h"
#include "server/router.h"
#include "server/status_info.h"

namespace demcal::server {

namespace {

using nlohmann::json;

using Query = std::map<std::string, std::string>;

// ?status=a,b,c -> statuses; unknown names become errors.
void parse_status_filter(const Query& query, ListQuery& q, std::vector<FieldProblem>& errors) {
    auto it = query.find("status");
    if (it == query.end()) return;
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

std::optional<long long> query_int(const Query& query, const char* key, long long lo, long long hi,
                                   std::vector<FieldProblem>& errors) {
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
}

std::string list_link(const Query& query, const ListQuery& q, std::optional<std::int64_t> cursor) {
    std::string href = "/jobs?limit=" + std::to_string(q.limit);
    if (auto it = query.find("status"); it != query.end()) href += "&status=" + percent_encode(it->second);
    if (q.process_id) href += "&processID=" + percent_encode(*q.process_id);
    if (q.parent_id) href += "&parent=" + percent_encode(*q.parent_id);
    if (cursor) href += "&cursor=" + std::to_string(*cursor);
    return href;
}

std::optional<JobRecord> find_job(const Services& s, const std::string& id) {
    return looks_like_job_id(id) ? s.store.get(id) : std::nullopt;
}

}  // namespace

Response handle_job_list(const Services& s, const Call& c) {
    const Query& query = c.target.query;
    ListQuery q;
    q.limit = s.config.default_list_limit;
    std::vector<FieldProblem> errors;
    parse_status_filter(query, q, errors);
    if (auto it = query.find("processID"); it != query.end()) q.process_id = it->second;
    if (auto it = query.find("parent"); it != query.end()) q.parent_id = it->second;
    if (auto v = query_int(query, "limit", 1, s.config.max_list_limit, errors)) q.limit = static_cast<int>(*v);
    if (auto v = query_int(query, "cursor", 1, std::numeric_limits<long long>::max(), errors)) q.before_seq = *v;
    if (!errors.empty()) {
        std::string detail = errors.front().message;  // before errors is moved from
        return problem(c, http::status::bad_request, problem_type::demcal("bad-query"), "Bad query parameter",
                       std::move(detail), std::move(errors));
    }
    ListPage page = s.store.list(q);
    json jobs = json::array();
    for (const auto& j : page.jobs) jobs.push_back(status_info(j));
    json links = json::array();
    links.push_back({{"href", list_link(query, q, q.before_seq)}, {"rel", "self"}, {"type", "application/json"}});
    if (page.next_cursor)
        links.push_back(
            {{"href", list_link(query, q, page.next_cursor)}, {"rel", "next"}, {"type", "application/json"}});
    return json_response(c, http::status::ok, {{"jobs", jobs}, {"numberReturned", jobs.size()}, {"links", links}});
}

Response handle_job_status(const Services& s, const Call& c) {
    const std::string& id = c.params[0];
    auto rec = find_job(s, id);
    if (!rec) return no_such_job(c, id);
    return json_response(c, http::status::ok, status_info(*rec));
}

Response handle_job_dismiss(const Services& s, const Call& c) {
    const std::string& id = c.params[0];
    if (!looks_like_job_id(id)) return no_such_job(c, id);
    DismissOutcome out = s.store.dismiss(id);
    switch (out.kind) {
        case DismissOutcome::Kind::not_found: return no_such_job(c, id);
        case DismissOutcome::Kind::conflict:
            return problem(c, http::status::conflict, problem_type::demcal("conflict"), "Child of a running job",
                           "job " + id + " belongs to running job " + out.record->parent_id.value_or("") +
                               "; dismiss the parent instead");
        case DismissOutcome::Kind::removed: spdlog::info("job {} removed", id); break;
        case DismissOutcome::Kind::dismissed:
            spdlog::info("job {} dismissed ({} running process(es) to stop)", id, out.running_ids.size());
            if (!out.running_ids.empty()) s.control.cancel(out.running_ids);
            break;
    }
    return json_response(c, http::status::ok, status_info(*out.record));
}

// The inputs as submitted, at every state (a failed or running job's too).
Response handle_job_inputs(const Services& s, const Call& c) {
    const std::string& id = c.params[0];
    auto rec = find_job(s, id);
    if (!rec) return no_such_job(c, id);
    json inputs = json::parse(rec->inputs, nullptr, false);
    return json_response(c, http::status::ok,
                         {{"jobID", id}, {"processID", rec->process_id}, {"inputs", inputs.is_discarded() ? json() : inputs}});
}

namespace {

// The partial result of a dismissed composite: its rows so far, marked as cut short.
Response cancelled_partial(const Call& c, const std::string& text) {
    json body = json::parse(text, nullptr, false);
    if (!body.is_object()) return raw_json_response(c, text);
    body["status"] = "cancelled";
    body["partial"] = true;
    Response res = json_response(c, http::status::ok, body);
    res.set("Demcal-Partial", "true");
    return res;
}

}  // namespace

Response handle_job_results(const Services& s, const Call& c) {
    const std::string& id = c.params[0];
    auto rec = find_job(s, id);
    if (!rec) return no_such_job(c, id);
    const auto partial_it = c.target.query.find("partial");
    const bool want_partial = partial_it != c.target.query.end() && partial_it->second == "true";
    switch (rec->status) {
        case JobStatus::successful: {
            auto text = s.store.result(id);
            if (!text) return not_found(c);
            return raw_json_response(c, *text);
        }
        case JobStatus::failed: {
            const bool input = io::failure_class_of(rec->message) == io::FailureClass::invalid_input;
            return problem(c, input ? http::status::unprocessable_entity : http::status::internal_server_error,
                           problem_type::demcal("job-failed"), "Job failed", rec->message);
        }
        case JobStatus::dismissed:
            // A dismissed sweep or calibration keeps what its finished children measured.
            if (rec->composite) {
                if (auto text = s.store.result(id, true)) return cancelled_partial(c, *text);
            }
            return problem(c, http::status::gone, problem_type::demcal("job-dismissed"), "Job dismissed",
                           "job " + id + " was dismissed before it finished");
        case JobStatus::accepted:
        case JobStatus::running:
            if (want_partial) {
                if (auto text = s.store.result(id, true)) {
                    Response res = raw_json_response(c, *text);
                    res.set("Demcal-Partial", "true");
                    return res;
                }
            }
            return problem(c, http::status::not_found, problem_type::result_not_ready(), "Result not ready",
                           "job " + id + " is " + std::string(to_string(rec->status)) +
                               (rec->composite ? "; partial results: ?partial=true" : ""));
    }
    return not_found(c);
}

}  // namespace demcal::server
