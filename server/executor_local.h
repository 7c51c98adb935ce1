#pragma once
// LocalExecutor: K threads, each running at most one demcal-run child process at a time.
//
// A worker claims the next accepted job (JobStore::claim_next). A composite parent is handed to
// the Scheduler (plan, queue children) and the worker moves on: parents never hold a slot. A leaf
// job is written to <data>/jobs/<id>.json, run as `demcal-run <file> --progress --threads T
// --cache-dir <data>/cache` with stdout to <data>/jobs/<id>.out, and its stderr parsed for
// {"progress": f, "message": m} lines (written to the DB at most twice a second). The outcome:
//   exit 0 + valid JSON on stdout -> successful (result stored in the DB);
//   exit 2 / exit 1 / a signal    -> failed with the runner's "invalid input: ..." or
//                                    "run failed: ..." line, or the signal's name (a crash, abort
//                                    or OOM kill fails only that job: the server keeps serving);
//   dismissed while running       -> SIGTERM to the process group, SIGKILL after kill_grace;
//   server shutting down          -> the same signals, then the job is requeued for the next start.
// Cancellation is pushed (cancel() signals the child at once) and also pulled (each worker
// re-reads its job's status every 300 ms), so a dismiss racing the spawn is never lost.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/executor.h"
#include "server/job_store.h"
#include "server/scheduler.h"

namespace demcal::server {

class ChildProcess;
struct ExitStatus;

struct LocalExecutorConfig {
    std::string runner;     // path to demcal-run
    std::string data_dir;   // job files, result files, specimen cache
    int workers = 1;
    int threads_per_run = 1;  // --threads for each demcal-run
    std::chrono::milliseconds kill_grace{1000};  // SIGTERM -> SIGKILL
    std::string owner = "local";  // lease owner prefix stored with claimed jobs
};

class LocalExecutor final : public Executor {
public:
    LocalExecutor(LocalExecutorConfig config, JobStore& store);
    ~LocalExecutor() override;

    // Resumes composites left running, then starts the worker threads.
    void start() override;
    // Stops claiming, signals running children and requeues their jobs; joins the threads.
    void stop() override;

    void notify_work() override;
    void cancel(const std::vector<std::string>& job_ids) override;

    int busy_workers();

private:
    struct Slot {
        std::string job_id;
        ChildProcess* child = nullptr;
        bool cancel = false;
    };
    // What watching a run found.
    struct Watch {
        bool dismissed = false;  // the job was dismissed (or its attempt superseded) meanwhile
        bool shutdown = false;   // the server is stopping
        std::deque<std::string> log_tail;  // the runner's last stderr lines (progress lines aside)
    };
    void loop(int index);
    // The stages of a leaf run (run_leaf lists them).
    void run_leaf(const ClaimedJob& job, int index);
    std::unique_ptr<ChildProcess> start_runner(const ClaimedJob& job, const std::string& job_file,
                                               const std::string& out_file);
    void attach(int index, const std::string& job_id, ChildProcess* child);
    void detach(int index);
    Watch watch_run(const ClaimedJob& job, int index, ChildProcess& child);
    void record_outcome(const ClaimedJob& job, const Watch& watch, const ExitStatus& status,
                        const std::string& out_file, double secs);
    void record_result(const ClaimedJob& job, const std::string& text, double secs);

    LocalExecutorConfig config_;
    JobStore& store_;
    Scheduler scheduler_;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::uint64_t work_seq_ = 0;
    bool stopping_ = false;
    std::vector<Slot> slots_;
    std::vector<std::thread> threads_;
};

}  // namespace demcal::server
