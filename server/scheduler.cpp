#include "server/scheduler.h"

#include <spdlog/spdlog.h>

#include "core/error.h"
#include "io/job.h"
#include "io/provenance.h"
#include "io/scene_registry.h"

namespace demcal::server {

using nlohmann::json;

std::shared_ptr<const json> Scheduler::child_result(const std::string& child_id) {
    if (auto it = cache_.find(child_id); it != cache_.end()) return it->second;
    auto text = store_.result(child_id);
    if (!text) return nullptr;
    auto parsed = std::make_shared<const json>(json::parse(*text));
    cache_.emplace(child_id, parsed);
    return parsed;
}

void Scheduler::fail(const std::string& parent_id, const std::string& message) {
    spdlog::warn("job {} failed: {}", parent_id, message);
    auto running = store_.composite_failure(parent_id, message);
    if (!running.empty()) control_.cancel(running);
}

void Scheduler::resume_all() {
    for (const auto& id : store_.running_composites()) {
        spdlog::info("job {}: resuming composite after restart", id);
        advance(id);
    }
}

void Scheduler::advance(const std::string& parent_id) {
    std::lock_guard lock(mutex_);
    auto parent = store_.get(parent_id);
    const auto kids = store_.children(parent_id);
    if (!parent || parent->status != JobStatus::running || !parent->composite) {
        for (const auto& k : kids) cache_.erase(k.id);  // a dismissed parent: drop what was cached
        return;
    }

    auto forget_children = [&] {
        for (const auto& k : kids) cache_.erase(k.id);
    };
    for (const auto& k : kids) {
        if (k.status == JobStatus::failed) {
            forget_children();
            return fail(parent_id, "child " + std::to_string(k.child_index) + " (" + k.id + ") failed: " + k.message);
        }
        if (k.status == JobStatus::dismissed) {
            forget_children();
            return fail(parent_id, "child " + std::to_string(k.child_index) + " (" + k.id + ") was dismissed");
        }
    }
    std::size_t outstanding = 0;
    for (const auto& k : kids) outstanding += is_final(k.status) ? 0 : 1;

    std::vector<json> results;
    for (const auto& k : kids) {
        if (k.status != JobStatus::successful) break;
        auto r = child_result(k.id);
        if (!r) break;
        results.push_back(*r);
    }

    const int done = static_cast<int>(kids.size() - outstanding);
    const int total = static_cast<int>(kids.size());
    auto progress_of = [](int d, int t) { return t > 0 ? std::min(99, d * 100 / t) : 0; };
    const bool mid_batch = outstanding > 0 || results.size() < kids.size();

    io::Plan plan;
    json params;
    try {
        params = json::parse(parent->inputs);
        plan = io::plan(parent->process_id, params, results);
    } catch (const std::exception& e) {
        if (mid_batch) {
            // Only a refresh of the partial result: a plan() that answers only at batch
            // boundaries may refuse a prefix; the batch's end decides.
            spdlog::debug("job {}: no partial result for {} of {} children: {}", parent_id, results.size(),
                          kids.size(), e.what());
            store_.composite_step(parent_id, {}, std::nullopt, progress_of(done, total),
                                  "children " + std::to_string(done) + "/" + std::to_string(total) + " done");
            return;
        }
        forget_children();
        return fail(parent_id, std::string("planning failed: ") + e.what());
    }
    // The child jobs in plan order: row k of a sweep (entry k of a calibration's history) is
    // child k, so a client can show which job measured which row.
    json child_jobs = json::array();
    for (const auto& k : kids) child_jobs.push_back(k.id);
    if (plan.partial.is_object()) plan.partial["child_jobs"] = child_jobs;
    auto partial = plan.partial.is_null() ? std::optional<std::string>() : std::optional<std::string>(plan.partial.dump());

    if (mid_batch) {
        store_.composite_step(parent_id, {}, partial, progress_of(done, total),
                              "children " + std::to_string(done) + "/" + std::to_string(total) + " done");
        return;
    }
    if (plan.result) {
        forget_children();
        // The same provenance a demcal-run result carries, so a sweep run on the server can be
        // reproduced from its result alone; its cost is spread over children on the pool, so
        // it states the children and the start instead of threads and one wall time.
        json result = *plan.result;
        result["child_jobs"] = std::move(child_jobs);
        io::add_unusual_warnings(parent->process_id, params, result);
        json prov = io::provenance(parent->process_id, io::resolved_params(parent->process_id, params), 0, 0.0);
        prov.erase("threads");
        prov.erase("wall_time_s");
        prov["children"] = total;
        prov["started"] = parent->started ? json(*parent->started) : json();
        prov["finished"] = io::utc_now();
        prov["job_id"] = parent_id;
        result["provenance"] = std::move(prov);
        if (store_.composite_success(parent_id, result.dump()))
            spdlog::info("job {} successful ({} children)", parent_id, total);
        return;
    }
    if (plan.next.empty()) {
        forget_children();
        return fail(parent_id, "planning failed: the plan named neither children nor a result");
    }
    std::vector<NewJob> next;
    for (std::size_t i = 0; i < plan.next.size(); ++i) {
        const json& n = plan.next[i];
        try {
            io::Job job = io::job_from_json(n);
            const io::SceneInfo* info = io::find_scene(job.scene);
            if (info->composite) throw InputError("/scene", "a composite cannot be the child of a composite");
            auto errors = io::validate(job.scene, job.params);
            if (!errors.empty()) throw InputError(errors.front().pointer, errors.front().message);
            NewJob child;
            child.process_id = job.scene;
            child.inputs = job.params.dump();
            child.cost = io::estimate_cost(job.scene, job.params);
            child.parent_id = parent_id;
            child.child_index = total + static_cast<int>(i);
            next.push_back(std::move(child));
        } catch (const std::exception& e) {
            forget_children();
            return fail(parent_id, "planning failed: child " + std::to_string(total + static_cast<int>(i)) +
                                       " is not a valid job: " + e.what());
        }
    }
    const int new_total = total + static_cast<int>(next.size());
    if (store_.composite_step(parent_id, next, partial, progress_of(done, new_total),
                              "children " + std::to_string(done) + "/" + std::to_string(new_total) + " done")) {
        spdlog::info("job {}: queued {} child job(s) ({} in all)", parent_id, next.size(), new_total);
        control_.notify_work();
    }
}

}  // namespace demcal::server
