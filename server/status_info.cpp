#include "server/status_info.h"

namespace demcal::server {

nlohmann::json status_info(const JobRecord& job) {
    using nlohmann::json;
    const std::string self = "/jobs/" + job.id;
    json j = {{"jobID", job.id},
              {"processID", job.process_id},
              {"type", "process"},
              {"status", std::string(to_string(job.status))},
              {"message", job.message},
              {"created", job.created},
              {"updated", job.updated},
              {"progress", job.progress},
              {"dem:attempt", job.attempt}};
    if (job.started) j["started"] = *job.started;
    if (job.finished) j["finished"] = *job.finished;
    json links = json::array();
    links.push_back({{"href", self}, {"rel", "self"}, {"type", "application/json"}, {"title", "this job"}});
    links.push_back({{"href", self + "/inputs"}, {"rel", "dem:inputs"}, {"type", "application/json"},
                     {"title", "the inputs as submitted"}});
    // A dismissed composite keeps its finished children's rows (a partial result, "cancelled").
    const bool kept = job.status == JobStatus::dismissed && job.composite && job.has_partial;
    if (job.status == JobStatus::successful || job.status == JobStatus::failed || kept) {
        links.push_back({{"href", self + "/results"},
                         {"rel", "http://www.opengis.net/def/rel/ogc/1.0/results"},
                         {"type", "application/json"},
                         {"title", "results"}});
    }
    if (job.has_partial && !is_final(job.status)) {
        links.push_back({{"href", self + "/results?partial=true"},
                         {"rel", "dem:partial-results"},
                         {"type", "application/json"},
                         {"title", "results so far"}});
    }
    if (job.parent_id) {
        links.push_back({{"href", "/jobs/" + *job.parent_id}, {"rel", "up"}, {"type", "application/json"},
                         {"title", "parent job"}});
        j["dem:parent"] = *job.parent_id;
        j["dem:childIndex"] = job.child_index;
    }
    if (job.composite) {
        links.push_back({{"href", "/jobs?parent=" + job.id}, {"rel", "dem:children"},
                         {"type", "application/json"}, {"title", "child jobs"}});
        j["dem:children"] = {{"total", job.children_total}, {"done", job.children_done}};
    }
    j["links"] = std::move(links);
    return j;
}

}  // namespace demcal::server
