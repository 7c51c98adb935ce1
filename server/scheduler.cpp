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

namespace {

// Why the parent fails, when one of its children failed or was dismissed.
std::optional<std::string> broken_child(const std::vector<ChildResult>& kids) {
    for (const auto& k : kids) {
        const std::string which = "child " + std::to_string(k.child_index) + " (" + k.id + ")";
        if (k.status == JobStatus::failed) return which + " failed: " + k.message;
        if (k.status == JobStatus::dismissed) return which + " was dismissed";
    }
    return std::nullopt;
}

int percent_done(int done, int total) { return total > 0 ? std::min(99, done * 100 / total) : 0; }

std::string children_message(int done, int total) {
    return "children " + std::to_string(done) + "/" + std::to_string(total) + " done";
}

}  // namespace

// The stages: check the parent and its children, collect the finished prefix, plan, then store
// a partial result, finish the parent, or queue the next children.
void Scheduler::advance(const std::string& parent_id) {
    std::lock_guard lock(mutex_);
    const auto parent = store_.get(parent_id);
    Round round;
    round.parent_id = parent_id;
    round.kids = store_.children(parent_id);
    if (!parent || parent->status != JobStatus::running || !parent->composite) return forget(round);  // dismissed
    if (auto why = broken_child(round.kids)) {
        forget(round);
        return fail(parent_id, *why);
    }
    collect_finished(round);
    if (!make_plan(*parent, round)) return;
    json child_jobs = json::array();  // row k of a sweep (entry k of a history) is child k
    for (const auto& k : round.kids) child_jobs.push_back(k.id);
    if (round.plan.partial.is_object()) round.plan.partial["child_jobs"] = child_jobs;
    if (round.mid_batch) return store_partial(round);
    if (round.plan.result) return succeed(*parent, round, std::move(child_jobs));
    queue_next(round);
}

void Scheduler::forget(const Round& round) {
    for (const auto& k : round.kids) cache_.erase(k.id);
}

// The results of the consecutive finished children from index 0 (the order plan() asked for).
void Scheduler::collect_finished(Round& round) {
    std::size_t outstanding = 0;
    for (const auto& k : round.kids) outstanding += is_final(k.status) ? 0 : 1;
    for (const auto& k : round.kids) {
        if (k.status != JobStatus::successful) break;
        auto r = child_result(k.id);
        if (!r) break;
        round.results.push_back(*r);
    }
    round.total = static_cast<int>(round.kids.size());
    round.done = static_cast<int>(round.kids.size() - outstanding);
    round.mid_batch = outstanding > 0 || round.results.size() < round.kids.size();
}

// io::plan() over the finished prefix. False when the round ends here: a plan() that refuses a
// mid-batch prefix (it answers only at batch boundaries) only refreshes the progress; at a
// boundary the parent fails.
bool Scheduler::make_plan(const JobRecord& parent, Round& round) {
    try {
        round.params = json::parse(parent.inputs);
        round.plan = io::plan(parent.process_id, round.params, round.results);
        return true;
    } catch (const std::exception& e) {
        if (round.mid_batch) {
            spdlog::debug("job {}: no partial result for {} of {} children: {}", round.parent_id,
                          round.results.size(), round.kids.size(), e.what());
            store_.composite_step(round.parent_id, {}, std::nullopt, percent_done(round.done, round.total),
                                  children_message(round.done, round.total));
            return false;
        }
        forget(round);
        fail(round.parent_id, std::string("planning failed: ") + e.what());
        return false;
    }
}

std::optional<std::string> Scheduler::Round::partial_text() const {
    return plan.partial.is_null() ? std::nullopt : std::optional<std::string>(plan.partial.dump());
}

void Scheduler::store_partial(const Round& round) {
    store_.composite_step(round.parent_id, {}, round.partial_text(), percent_done(round.done, round.total),
                          children_message(round.done, round.total));
}

// The final result, with the same provenance a demcal-run result carries (so a sweep run on the
// server can be reproduced from its result alone); its cost is spread over children on the
// pool, so it states the children, the job and its start and end instead of threads and one
// wall time.
void Scheduler::succeed(const JobRecord& parent, Round& round, json child_jobs) {
    forget(round);
    json result = *round.plan.result;
    result["child_jobs"] = std::move(child_jobs);
    io::add_unusual_warnings(parent.process_id, round.params, result);
    json prov = io::provenance(parent.process_id, io::resolved_params(parent.process_id, round.params), 0, 0.0);
    prov.erase("threads");
    prov.erase("wall_time_s");
    prov["children"] = round.total;
    prov["started"] = parent.started ? json(*parent.started) : json();
    prov["finished"] = io::utc_now();
    prov["job_id"] = parent.id;
    result["provenance"] = std::move(prov);
    if (store_.composite_success(parent.id, result.dump()))
        spdlog::info("job {} successful ({} children)", parent.id, round.total);
}

// plan.next as new children (child_index continuing), in the transaction that stores the
// partial result; a child that is not a valid leaf job fails the parent.
void Scheduler::queue_next(Round& round) {
    if (round.plan.next.empty()) {
        forget(round);
        return fail(round.parent_id, "planning failed: the plan named neither children nor a result");
    }
    std::vector<NewJob> next;
    for (std::size_t i = 0; i < round.plan.next.size(); ++i) {
        const int index = round.total + static_cast<int>(i);
        try {
            io::Job job = io::job_from_json(round.plan.next[i]);
            if (io::find_scene(job.scene)->composite)
                throw InputError("/scene", "a composite cannot be the child of a composite");
            auto errors = io::validate(job.scene, job.params);
            if (!errors.empty()) throw InputError(errors.front().pointer, errors.front().message);
            next.push_back({job.scene, job.params.dump(), false, io::estimate_cost(job.scene, job.params),
                            round.parent_id, index});
        } catch (const std::exception& e) {
            forget(round);
            return fail(round.parent_id, "planning failed: child " + std::to_string(index) +
                                             " is not a valid job: " + e.what());
        }
    }
    const int new_total = round.total + static_cast<int>(next.size());
    if (store_.composite_step(round.parent_id, next, round.partial_text(), percent_done(round.done, new_total),
                              children_message(round.done, new_total))) {
        spdlog::info("job {}: queued {} child job(s) ({} in all)", round.parent_id, next.size(), new_total);
        control_.notify_work();
    }
}

}  // namespace demcal::server
