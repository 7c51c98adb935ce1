#pragma once
// Scheduler: drives composite jobs (sweep, calibrate) through io::plan().
//
// A composite parent never holds a worker slot. When a worker claims it, or when one of its
// children finishes, the worker calls advance(parent), which:
//   - fails the parent if a child failed or was dismissed (with the child's message) and
//     dismisses the remaining children;
//   - otherwise calls io::plan(scene, params, results) with the results of the *consecutive*
//     finished children from index 0 (the order plan() asked for them) and
//       * while children are still outstanding: stores plan.partial only (plan.next is ignored:
//         the children it would name for this prefix are already queued; a plan() that throws
//         for a mid-batch prefix -- io's sweep does -- just leaves the last partial in place);
//       * when none is outstanding: stores plan.result and succeeds the parent, or queues
//         plan.next as new children (child_index continuing) in the same transaction that stores
//         the partial result.
// So plan() is only ever asked for new children with the results of *all* children it asked for
// so far -- the same calls demcal-run makes when it drives plan() in-process -- and an advance
// repeated after a crash (resume_all at startup) is harmless: the database decides.
//
// Rejected: holding a worker thread per parent (deadlocks a pool of K with K sweeps), and calling
// plan() once per finished child with out-of-order results (plan() cannot tell which is which).
//
// Thread-safe: advance() calls are serialised by a mutex (one server process per database).

#include <nlohmann/json.hpp>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "io/scene_registry.h"
#include "server/job_control.h"
#include "server/job_store.h"

namespace demcal::server {

class Scheduler {
public:
    Scheduler(JobStore& store, JobControl& control) : store_(store), control_(control) {}

    void advance(const std::string& parent_id);
    // Startup: advance every composite left running by the previous server process.
    void resume_all();

private:
    // One advance(): the parent's children and what planning made of them.
    struct Round {
        std::string parent_id;
        std::vector<ChildResult> kids;         // in child_index order
        std::vector<nlohmann::json> results;   // the finished prefix's results
        int total = 0, done = 0;               // children created / final
        bool mid_batch = false;                // children outstanding, or a gap in the prefix
        nlohmann::json params;                 // the parent's inputs
        io::Plan plan;
        std::optional<std::string> partial_text() const;
    };
    void forget(const Round& round);  // drops the children's cached results
    void collect_finished(Round& round);
    bool make_plan(const JobRecord& parent, Round& round);
    void store_partial(const Round& round);
    void succeed(const JobRecord& parent, Round& round, nlohmann::json child_jobs);
    void queue_next(Round& round);
    void fail(const std::string& parent_id, const std::string& message);
    std::shared_ptr<const nlohmann::json> child_result(const std::string& child_id);

    JobStore& store_;
    JobControl& control_;
    std::mutex mutex_;
    // Parsed child results, so a 100-point sweep does not re-parse every result on each advance.
    std::unordered_map<std::string, std::shared_ptr<const nlohmann::json>> cache_;
};

}  // namespace demcal::server
